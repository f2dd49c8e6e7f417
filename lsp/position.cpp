#include "lsp/position.h"

namespace huddle::lsp {
namespace {

// The length in bytes of the UTF-8 sequence that `lead` starts, and how many UTF-16 units the
// code point takes (1, or 2 for a four-byte sequence: a surrogate pair). The text comes from
// JSON strings, so it is valid UTF-8; a stray byte still advances by one.
struct Step {
  std::size_t bytes;
  std::uint32_t units;
};

Step step(std::string_view text, std::size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  std::size_t bytes = 1;
  if ((lead & 0xE0) == 0xC0)
    bytes = 2;
  else if ((lead & 0xF0) == 0xE0)
    bytes = 3;
  else if ((lead & 0xF8) == 0xF0)
    bytes = 4;
  if (at + bytes > text.size()) bytes = 1;
  for (std::size_t k = 1; k < bytes; ++k) {
    if ((static_cast<unsigned char>(text[at + k]) & 0xC0) != 0x80) return {1, 1};
  }
  return {bytes, bytes == 4 ? 2u : 1u};
}

}  // namespace

std::uint32_t utf16_offset(std::string_view line, std::uint32_t column) {
  std::uint32_t units = 0;
  std::size_t at = 0;
  for (std::uint32_t c = 1; c < column && at < line.size(); ++c) {
    const Step s = step(line, at);
    at += s.bytes;
    units += s.units;
  }
  return units;
}

std::uint32_t column_at(std::string_view line, std::uint32_t offset) {
  std::uint32_t column = 1;
  std::uint32_t units = 0;
  std::size_t at = 0;
  while (at < line.size()) {
    const Step s = step(line, at);
    if (units + s.units > offset) break;
    units += s.units;
    at += s.bytes;
    ++column;
  }
  return column;
}

Range to_lsp(const diag::SourceManager& sources, const diag::SourceRange& range) {
  if (!range.valid()) return {};
  const auto position = [&](std::uint32_t line, std::uint32_t column) {
    return Position{line - 1, utf16_offset(sources.line_text(range.file, line), column)};
  };
  const std::uint32_t end_line = range.end_line != 0 ? range.end_line : range.line;
  return Range{position(range.line, range.column), position(end_line, range.end_column)};
}

std::optional<Place> from_lsp(const diag::SourceManager& sources, diag::FileId file,
                              Position position) {
  // Every file has at least one line, and a final line break starts one more (as in editors).
  if (position.line >= sources.file(file).line_starts.size()) return std::nullopt;
  const std::uint32_t line = position.line + 1;
  return Place{line, column_at(sources.line_text(file, line), position.character)};
}

}  // namespace huddle::lsp
