// Positions as the Language Server Protocol counts them, and the conversions from and to the
// compiler's. LSP lines and characters are 0-based and characters are UTF-16 code units; the
// compiler's lines and columns are 1-based and columns are code points (compiler/diag/source.h).
// A name after `é` or `⚽` sits at different columns in the two, and after `𝄞` (two UTF-16
// units) even more so.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "compiler/diag/source.h"

namespace huddle::lsp {

struct Position {
  std::uint32_t line = 0;       // 0-based
  std::uint32_t character = 0;  // 0-based, UTF-16 code units
};

struct Range {
  Position start;
  Position end;
};

// The UTF-16 offset of 1-based code-point `column` on `line` (its UTF-8 text without the line
// break). A column past the end gives the line's length; a byte that is not UTF-8 counts as one.
std::uint32_t utf16_offset(std::string_view line, std::uint32_t column);

// The 1-based code-point column at UTF-16 `offset` on `line`: past the end it is one past the
// last character (the protocol says so), and inside a surrogate pair it is the pair's column.
std::uint32_t column_at(std::string_view line, std::uint32_t offset);

// `range` of `sources` in LSP terms. An invalid range (a diagnostic about the whole file) is
// the file's first position.
Range to_lsp(const diag::SourceManager& sources, const diag::SourceRange& range);

// A 1-based line and code-point column of `file`.
struct Place {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

// Where `position` falls in `file`, or nullopt when its line is past the file's last line.
std::optional<Place> from_lsp(const diag::SourceManager& sources, diag::FileId file,
                              Position position);

}  // namespace huddle::lsp
