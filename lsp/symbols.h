// Names and their places in one analysis: which declared or built-in thing sits at a position,
// where it is declared, where it is used, and the source text and comments that document it.
// All of it read from the semantic model (scope and references), never by a second resolver.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/compile.h"
#include "lsp/position.h"

namespace huddle::lsp {

struct Symbol {
  sema::SymbolKind kind = sema::SymbolKind::Predicate;
  std::int32_t index = -1;  // as in sema::Reference

  bool operator==(const Symbol&) const = default;
};

struct Occurrence {
  Symbol symbol;
  diag::SourceRange range;   // the name at the position
  bool declaration = false;  // the name of the declaration itself, not a use
};

// The name at `place` of `file` (the playbook or the prelude of `analysis`), if any. A position
// right after a name still counts as on it, as editors place the cursor there.
std::optional<Occurrence> symbol_at(const compiler::Analysis& analysis, diag::FileId file,
                                    Place place);

// The declaration of a predicate, role or play; nullptr for features and behaviours (built in).
const ast::Name* declaration_name(const compiler::Analysis& analysis, Symbol symbol);
diag::SourceRange declaration_range(const compiler::Analysis& analysis, Symbol symbol);

// Every use of `symbol` in both files, and its declaration first when asked.
std::vector<diag::SourceRange> occurrences(const compiler::Analysis& analysis, Symbol symbol,
                                           bool include_declaration);

// The symbol's name as written: `Goalkeeper`, `ball.x`, `defend`.
std::string_view symbol_name(const compiler::Analysis& analysis, Symbol symbol);

// The first line of `range`'s text (a declaration's head), trimmed of trailing blanks.
std::string first_line(const diag::SourceManager& sources, const diag::SourceRange& range);
// Every line `range` spans, whole.
std::string source_lines(const diag::SourceManager& sources, const diag::SourceRange& range);
// The `#` or `//` comment lines right above `line` (no blank line between), without the
// comment markers: how the prelude and the playbooks document a declaration.
std::string comment_above(const diag::SourceManager& sources, diag::FileId file,
                          std::uint32_t line);

}  // namespace huddle::lsp
