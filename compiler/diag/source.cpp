#include "compiler/diag/source.h"

namespace huddle::diag {

SourceRange join(const SourceRange& first, const SourceRange& last) {
  if (!first.valid()) return last;
  if (!last.valid()) return first;
  return SourceRange{first.file, first.line, first.column, last.end_line, last.end_column};
}

FileId SourceManager::add(std::string path, std::string text) {
  files_.push_back(SourceFile{std::move(path), std::move(text)});
  return static_cast<FileId>(files_.size() - 1);
}

std::string_view SourceManager::line_text(FileId id, std::uint32_t line) const {
  if (id >= files_.size() || line == 0) return {};
  std::string_view text = files_[id].text;
  std::size_t start = 0;
  for (std::uint32_t current = 1; current < line; ++current) {
    const std::size_t newline = text.find('\n', start);
    if (newline == std::string_view::npos) return {};
    start = newline + 1;
  }
  std::size_t end = text.find('\n', start);
  if (end == std::string_view::npos) end = text.size();
  if (end > start && text[end - 1] == '\r') --end;
  return text.substr(start, end - start);
}

}  // namespace huddle::diag
