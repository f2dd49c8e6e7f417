#include "lsp/symbols.h"

#include <vector>

#include "ir/features.h"
#include "ir/names.h"

namespace huddle::lsp {
namespace {

using sema::SymbolKind;

bool on(const diag::SourceRange& range, diag::FileId file, Place place) {
  return range.valid() && range.file == file && range.line == place.line &&
         range.column <= place.column && place.column <= range.end_column;
}

template <class Decl>
const ast::Name* name_in(const std::vector<const Decl*>& list, std::int32_t index) {
  if (index < 0 || static_cast<std::size_t>(index) >= list.size()) return nullptr;
  return &list[static_cast<std::size_t>(index)]->name;
}

std::string_view trim_right(std::string_view text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

}  // namespace

std::optional<Occurrence> symbol_at(const compiler::Analysis& analysis, diag::FileId file,
                                    Place place) {
  const sema::SemanticModel& model = analysis.model;
  for (const sema::Reference& reference : model.references) {
    if (on(reference.range, file, place)) {
      return Occurrence{{reference.kind, reference.index}, reference.range, false};
    }
  }
  const auto search = [&](const auto& list, SymbolKind kind) -> std::optional<Occurrence> {
    for (std::size_t i = 0; i < list.size(); ++i) {
      if (on(list[i]->name.range, file, place)) {
        return Occurrence{{kind, static_cast<std::int32_t>(i)}, list[i]->name.range, true};
      }
    }
    return std::nullopt;
  };
  if (auto found = search(model.scope.predicates, SymbolKind::Predicate)) return found;
  if (auto found = search(model.scope.roles, SymbolKind::Role)) return found;
  return search(model.scope.plays, SymbolKind::Play);
}

const ast::Name* declaration_name(const compiler::Analysis& analysis, Symbol symbol) {
  const sema::Scope& scope = analysis.model.scope;
  switch (symbol.kind) {
    case SymbolKind::Predicate:
      return name_in(scope.predicates, symbol.index);
    case SymbolKind::Role:
      return name_in(scope.roles, symbol.index);
    case SymbolKind::Play:
      return name_in(scope.plays, symbol.index);
    case SymbolKind::Feature:
    case SymbolKind::Behavior:
      return nullptr;
  }
  return nullptr;
}

diag::SourceRange declaration_range(const compiler::Analysis& analysis, Symbol symbol) {
  const sema::Scope& scope = analysis.model.scope;
  const auto at = [&](const auto& list) {
    return list[static_cast<std::size_t>(symbol.index)]->range;
  };
  if (declaration_name(analysis, symbol) == nullptr) return {};
  switch (symbol.kind) {
    case SymbolKind::Predicate:
      return at(scope.predicates);
    case SymbolKind::Role:
      return at(scope.roles);
    case SymbolKind::Play:
      return at(scope.plays);
    default:
      return {};
  }
}

std::vector<diag::SourceRange> occurrences(const compiler::Analysis& analysis, Symbol symbol,
                                           bool include_declaration) {
  std::vector<diag::SourceRange> out;
  if (include_declaration) {
    if (const ast::Name* name = declaration_name(analysis, symbol)) out.push_back(name->range);
  }
  for (const sema::Reference& reference : analysis.model.references) {
    if (Symbol{reference.kind, reference.index} == symbol) out.push_back(reference.range);
  }
  return out;
}

std::string_view symbol_name(const compiler::Analysis& analysis, Symbol symbol) {
  if (const ast::Name* name = declaration_name(analysis, symbol)) return name->text;
  if (symbol.kind == SymbolKind::Feature) {
    return ir::name(static_cast<ir::Feature>(symbol.index));
  }
  if (symbol.kind == SymbolKind::Behavior) {
    return ir::name(static_cast<ir::Behavior>(symbol.index));
  }
  return "?";
}

std::string first_line(const diag::SourceManager& sources, const diag::SourceRange& range) {
  if (!range.valid()) return {};
  return std::string(trim_right(sources.line_text(range.file, range.line)));
}

std::string source_lines(const diag::SourceManager& sources, const diag::SourceRange& range) {
  std::string out;
  if (!range.valid()) return out;
  for (std::uint32_t line = range.line; line <= range.end_line; ++line) {
    if (line != range.line) out += '\n';
    out += trim_right(sources.line_text(range.file, line));
  }
  return out;
}

std::string comment_above(const diag::SourceManager& sources, diag::FileId file,
                          std::uint32_t line) {
  std::vector<std::string_view> lines;
  for (std::uint32_t above = line; above-- > 1;) {
    std::string_view text = sources.line_text(file, above);
    while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
    if (text.starts_with('#')) {
      text.remove_prefix(1);
    } else if (text.starts_with("//")) {
      text.remove_prefix(2);
    } else {
      break;
    }
    if (text.starts_with(' ')) text.remove_prefix(1);
    lines.push_back(trim_right(text));
  }
  std::string out;
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    if (!out.empty()) out += '\n';
    out += *it;
  }
  return out;
}

}  // namespace huddle::lsp
