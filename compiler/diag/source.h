// Source files and positions shared by every phase of the compiler.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace huddle::diag {

// Index of a file in a SourceManager.
using FileId = std::uint32_t;

// A half-open span of one file. Lines and columns are 1-based; columns count Unicode code
// points (the same unit editors use to jump to a position). `end_column` is one past the last
// character, so a one-character token at column 5 is [5, 6).
struct SourceRange {
  FileId file = 0;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::uint32_t end_line = 0;
  std::uint32_t end_column = 0;

  bool valid() const { return line != 0; }
};

// Spans `first` through `last` (both in the same file).
SourceRange join(const SourceRange& first, const SourceRange& last);

struct SourceFile {
  std::string path;                      // as given by the user, used in every message
  std::string text;                      // exact bytes
  std::vector<std::size_t> line_starts;  // byte offset of each line, so quoting one is O(1)
};

// The whole file at `path`, byte for byte; nullopt with `error` set to a readable reason ("No such
// file or directory") when it cannot be read.
std::optional<std::string> read_file(const std::string& path, std::string& error);

// Writes `text` to `path` through a temporary file and a rename, so that a failed write never
// leaves half a file where a good one was. False with `error` set to a readable reason.
bool write_file_atomically(const std::string& path, std::string_view text, std::string& error);

// Owns the text of every file a compilation reads, so that diagnostics can quote lines.
class SourceManager {
 public:
  FileId add(std::string path, std::string text);
  const SourceFile& file(FileId id) const { return files_.at(id); }
  // The text of 1-based `line` without its line break; empty when out of range.
  std::string_view line_text(FileId id, std::uint32_t line) const;

 private:
  std::vector<SourceFile> files_;
};

}  // namespace huddle::diag
