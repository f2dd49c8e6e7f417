#include "lsp/workspace.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <optional>
#include <string_view>
#include <tuple>

#include "compiler/prelude.h"
#include "compiler/sema/scope.h"
#include "compiler/syntax/format.h"
#include "compiler/syntax/parse.h"
#include "ir/features.h"
#include "ir/names.h"

namespace huddle::lsp {
namespace {

using sema::SymbolKind;

int severity(diag::Severity s) {
  switch (s) {
    case diag::Severity::Error:
      return 1;
    case diag::Severity::Warning:
      return 2;
    case diag::Severity::Note:
      return 3;
  }
  return 1;
}

// %XX decoded, so that two spellings of one file URI compare equal.
std::string percent_decoded(std::string_view uri) {
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out += static_cast<char>(std::stoi(std::string(uri.substr(i + 1, 2)), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// APPLICABLE lines as a reader says them: `a and not b`, or `c`.
std::string applicability(const ast::Play& play) {
  if (play.applicable.empty()) return "always";
  std::string out;
  for (const ast::Applicable& line : play.applicable) {
    if (!out.empty()) out += ", or ";
    std::string conjunction;
    for (const ast::Literal& literal : line.literals) {
      if (!conjunction.empty()) conjunction += " and ";
      conjunction += literal.negated ? "not " : "";
      conjunction += literal.predicate.text;
    }
    out += "`" + conjunction + "`";
  }
  return out;
}

std::string number_text(double value) {
  std::string text = std::to_string(value);
  text.erase(text.find_last_not_of('0') + 1);
  if (text.back() == '.') text.pop_back();
  return text;
}

// A playbook name as the grammar's NAME token has it, and not a keyword.
bool is_name(const std::string& text) {
  const std::vector<syntax::Token> tokens = syntax::tokenize(text);
  return tokens.size() == 1 && tokens[0].kind == syntax::Token::Kind::Name &&
         tokens[0].text == text;
}

}  // namespace

std::string file_uri(std::string_view path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out = "file://";
  for (const char c : path) {
    const auto byte = static_cast<unsigned char>(c);
    if (std::isalnum(byte) != 0 || std::string_view("-._~/").find(c) != std::string_view::npos) {
      out += c;
    } else {
      out += '%';
      out += kHex[byte >> 4];
      out += kHex[byte & 0xF];
    }
  }
  return out;
}

Workspace::Workspace(std::string prelude_uri, diag::WarningPolicy warnings)
    : prelude_uri_(std::move(prelude_uri)), warnings_(std::move(warnings)) {}

bool Workspace::is_prelude(std::string_view uri) const {
  return uri == prelude_uri_ || percent_decoded(uri) == percent_decoded(prelude_uri_);
}

void Workspace::open(const std::string& uri, std::string text) {
  documents_[uri] = Document{std::move(text), nullptr};
}

void Workspace::change(const std::string& uri, std::string text) { open(uri, std::move(text)); }

void Workspace::close(const std::string& uri) { documents_.erase(uri); }

Answer<Workspace::Target> Workspace::target(const std::string& uri) {
  if (is_prelude(uri)) {
    if (!prelude_analysis_) prelude_analysis_ = compiler::analyze_text(uri, "");
    return Target{prelude_analysis_.get(), prelude_analysis_->prelude_file,
                  compiler::prelude_text()};
  }
  const auto found = documents_.find(uri);
  if (found == documents_.end()) {
    return Failure{ErrorCode::InvalidParams, "`" + uri + "` is not an open document"};
  }
  Document& document = found->second;
  if (!document.analysis) document.analysis = compiler::analyze_text(uri, document.text, warnings_);
  return Target{document.analysis.get(), document.analysis->file, document.text};
}

Answer<Workspace::Pointed> Workspace::pointed(const std::string& uri, Position position) {
  Answer<Target> t = target(uri);
  if (auto* failure = std::get_if<Failure>(&t)) return *failure;
  const Target& at = std::get<Target>(t);
  const std::optional<Place> place = from_lsp(at.analysis->sources, at.file, position);
  if (!place) {
    return Failure{ErrorCode::InvalidParams,
                   "line " + std::to_string(position.line) + " is past the end of the document (" +
                       std::to_string(at.analysis->sources.file(at.file).line_starts.size()) +
                       " lines)"};
  }
  return Pointed{at, *place};
}

std::string Workspace::uri_of(const compiler::Analysis& analysis, diag::FileId file,
                              const std::string& document_uri) const {
  return file == analysis.prelude_file ? prelude_uri_ : document_uri;
}

Location Workspace::location(const Target& target, const std::string& uri,
                             const diag::SourceRange& range) const {
  return Location{uri_of(*target.analysis, range.file, uri),
                  to_lsp(target.analysis->sources, range)};
}

std::vector<Diagnostic> Workspace::diagnostics(const std::string& uri) {
  std::vector<Diagnostic> out;
  if (is_prelude(uri)) return out;
  Answer<Target> t = target(uri);
  const Target* at = std::get_if<Target>(&t);
  if (at == nullptr) return out;
  for (const diag::Diagnostic& d : at->analysis->diagnostics.all()) {
    if (d.range.valid() && d.range.file != at->file) continue;  // the prelude's: none there are
    Diagnostic& lsp = out.emplace_back();
    lsp.range = to_lsp(at->analysis->sources, d.range);
    lsp.severity = severity(d.severity);
    lsp.code = d.code;
    lsp.message = d.message;
    for (const diag::Diagnostic& note : d.notes) {
      if (note.range.valid()) {
        lsp.related.push_back({location(*at, uri, note.range), note.message});
      } else {
        lsp.message += "\nnote: " + note.message;
      }
    }
  }
  return out;
}

std::string Workspace::hover_text(const compiler::Analysis& analysis, Symbol symbol) const {
  const sema::SemanticModel& model = analysis.model;
  const auto index = static_cast<std::size_t>(symbol.index);
  if (symbol.kind == SymbolKind::Feature) {
    const ir::FeatureInfo& feature = ir::info(static_cast<ir::Feature>(symbol.index));
    std::string text = "**feature** `" + std::string(feature.name) +
                       "`: " + std::string(ir::name(feature.type)) + ", " +
                       std::string(ir::name(feature.variation));
    if (feature.robot_only) text += ", the robot's own (in a UTILITY only)";
    return text + "\n\n" + std::string(feature.meaning);
  }
  if (symbol.kind == SymbolKind::Behavior) {
    const auto behavior = static_cast<ir::Behavior>(symbol.index);
    return "**behaviour** `" + std::string(ir::name(behavior)) + "`: a robot in the role " +
           std::string(ir::describe(behavior));
  }
  const diag::SourceRange range = declaration_range(analysis, symbol);
  const bool in_prelude = range.file == analysis.prelude_file;
  std::string text = "```huddle-playbook\n" + source_lines(analysis.sources, range) + "\n```\n";
  if (const std::string comment = comment_above(analysis.sources, range.file, range.line);
      !comment.empty()) {
    text += "\n" + comment + "\n";
  }
  if (symbol.kind == SymbolKind::Role) {
    const ir::Behavior behavior = model.roles[index].behavior;
    text += "\n`" + std::string(ir::name(behavior)) + "`: " + std::string(ir::describe(behavior)) +
            "\n";
  }
  if (symbol.kind == SymbolKind::Play) {
    const ast::Play& play = *model.scope.plays[index];
    const sema::PlayInfo& info = model.plays[index];
    text += "\n**play** `" + play.name.text + "`: weight " + number_text(info.weight);
    if (model.settings.default_play == symbol.index) text += ", the default play";
    text += "\n\napplicable: " + applicability(play) + "\n\nroles per team size:\n";
    for (std::size_t k = 1; k < info.roles_by_count.size(); ++k) {
      const ast::RolesDirective* roles = info.roles_by_count[k];
      if (roles == nullptr) continue;
      text += "- " + std::to_string(k) + ":";
      for (const ast::Name& role : roles->roles) text += " " + role.text;
      text += "\n";
    }
  }
  text += in_prelude ? "\n*declared in the prelude*" : "";
  return text;
}

Answer<std::optional<Hover>> Workspace::hover(const std::string& uri, Position position) {
  Answer<Pointed> p = pointed(uri, position);
  if (auto* failure = std::get_if<Failure>(&p)) return *failure;
  const Pointed& at = std::get<Pointed>(p);
  const std::optional<Occurrence> occurrence =
      symbol_at(*at.target.analysis, at.target.file, at.place);
  if (!occurrence) return std::optional<Hover>{};
  return std::optional<Hover>{Hover{hover_text(*at.target.analysis, occurrence->symbol),
                                    to_lsp(at.target.analysis->sources, occurrence->range)}};
}

Answer<std::vector<Location>> Workspace::definition(const std::string& uri, Position position) {
  Answer<Pointed> p = pointed(uri, position);
  if (auto* failure = std::get_if<Failure>(&p)) return *failure;
  const Pointed& at = std::get<Pointed>(p);
  std::vector<Location> out;
  const std::optional<Occurrence> occurrence =
      symbol_at(*at.target.analysis, at.target.file, at.place);
  if (!occurrence) return out;
  if (const ast::Name* name = declaration_name(*at.target.analysis, occurrence->symbol)) {
    out.push_back(location(at.target, uri, name->range));
  }
  return out;
}

Answer<std::vector<Location>> Workspace::references(const std::string& uri, Position position,
                                                    bool include_declaration) {
  Answer<Pointed> p = pointed(uri, position);
  if (auto* failure = std::get_if<Failure>(&p)) return *failure;
  const Pointed& at = std::get<Pointed>(p);
  std::vector<Location> out;
  const std::optional<Occurrence> occurrence =
      symbol_at(*at.target.analysis, at.target.file, at.place);
  if (!occurrence) return out;
  for (const diag::SourceRange& range :
       occurrences(*at.target.analysis, occurrence->symbol, include_declaration)) {
    out.push_back(location(at.target, uri, range));
  }
  return out;
}

Answer<std::vector<CompletionItem>> Workspace::completion(const std::string& uri,
                                                          Position position) {
  Answer<Pointed> p = pointed(uri, position);
  if (auto* failure = std::get_if<Failure>(&p)) return *failure;
  const Pointed& at = std::get<Pointed>(p);
  return complete(*at.target.analysis, completion_context(at.target.text, at.place));
}

Answer<std::vector<DocumentSymbol>> Workspace::symbols(const std::string& uri) {
  Answer<Target> t = target(uri);
  if (auto* failure = std::get_if<Failure>(&t)) return *failure;
  const Target& at = std::get<Target>(t);
  const compiler::Analysis& analysis = *at.analysis;
  const ast::Playbook& file =
      at.file == analysis.prelude_file ? analysis.prelude : analysis.playbook;
  std::vector<DocumentSymbol> out;
  const auto add = [&](const auto& decls, int kind) {
    for (const auto& decl : decls) {
      out.push_back(DocumentSymbol{decl.name.text, first_line(analysis.sources, decl.range), kind,
                                   to_lsp(analysis.sources, decl.range),
                                   to_lsp(analysis.sources, decl.name.range)});
    }
  };
  add(file.plays, 5);
  add(file.roles, 11);
  add(file.predicates, 12);
  std::sort(out.begin(), out.end(), [](const DocumentSymbol& a, const DocumentSymbol& b) {
    return std::tie(a.range.start.line, a.range.start.character) <
           std::tie(b.range.start.line, b.range.start.character);
  });
  return out;
}

// The playbook's own predicate, role or play at `at`; a Failure that says why not otherwise.
Answer<Symbol> Workspace::renamable(const Pointed& at, const std::string& uri,
                                    Occurrence& occurrence) {
  const compiler::Analysis& analysis = *at.target.analysis;
  const std::optional<Occurrence> found = symbol_at(analysis, at.target.file, at.place);
  if (!found) return Failure{ErrorCode::RequestFailed, "there is no name to rename here"};
  occurrence = *found;
  const ast::Name* name = declaration_name(analysis, found->symbol);
  if (name == nullptr) {
    return Failure{ErrorCode::RequestFailed,
                   "`" + std::string(symbol_name(analysis, found->symbol)) +
                       "` is built into the language and cannot be renamed"};
  }
  if (is_prelude(uri) || name->range.file != analysis.file) {
    return Failure{ErrorCode::RequestFailed,
                   "`" + name->text + "` is declared in the prelude, which is read-only"};
  }
  return found->symbol;
}

Answer<std::optional<RenameTarget>> Workspace::prepare_rename(const std::string& uri,
                                                              Position position) {
  Answer<Pointed> p = pointed(uri, position);
  if (auto* failure = std::get_if<Failure>(&p)) return *failure;
  const Pointed& at = std::get<Pointed>(p);
  if (!symbol_at(*at.target.analysis, at.target.file, at.place))
    return std::optional<RenameTarget>{};
  Occurrence occurrence;
  Answer<Symbol> symbol = renamable(at, uri, occurrence);
  if (auto* failure = std::get_if<Failure>(&symbol)) return *failure;
  return std::optional<RenameTarget>{
      RenameTarget{to_lsp(at.target.analysis->sources, occurrence.range),
                   std::string(symbol_name(*at.target.analysis, std::get<Symbol>(symbol)))}};
}

Answer<std::vector<TextEdit>> Workspace::rename(const std::string& uri, Position position,
                                                const std::string& new_name) {
  Answer<Pointed> p = pointed(uri, position);
  if (auto* failure = std::get_if<Failure>(&p)) return *failure;
  const Pointed& at = std::get<Pointed>(p);
  Occurrence occurrence;
  Answer<Symbol> s = renamable(at, uri, occurrence);
  if (auto* failure = std::get_if<Failure>(&s)) return *failure;
  const Symbol symbol = std::get<Symbol>(s);
  const compiler::Analysis& analysis = *at.target.analysis;
  if (!is_name(new_name)) {
    return Failure{ErrorCode::InvalidParams,
                   "`" + new_name +
                       "` is not a name: a letter or `_`, then letters, digits or `_`, "
                       "and not a keyword"};
  }
  const sema::Scope& scope = analysis.model.scope;
  const std::int32_t taken = symbol.kind == SymbolKind::Predicate ? scope.find_predicate(new_name)
                             : symbol.kind == SymbolKind::Role    ? scope.find_role(new_name)
                                                                  : scope.find_play(new_name);
  if (taken >= 0 && taken != symbol.index) {
    return Failure{ErrorCode::RequestFailed, "`" + new_name + "` is already declared"};
  }
  if (symbol.kind == SymbolKind::Predicate && sema::is_builtin_name(new_name)) {
    return Failure{ErrorCode::RequestFailed, "`" + new_name + "` is a built-in name"};
  }
  std::vector<TextEdit> edits;
  for (const diag::SourceRange& range : occurrences(analysis, symbol, true)) {
    // Uses in the prelude (of a prelude name this playbook replaces) stay as they are.
    if (range.file == analysis.file) edits.push_back({to_lsp(analysis.sources, range), new_name});
  }
  return edits;
}

Answer<std::vector<TextEdit>> Workspace::formatting(const std::string& uri) {
  if (is_prelude(uri)) return std::vector<TextEdit>{};  // read-only
  const auto found = documents_.find(uri);
  if (found == documents_.end()) {
    return Failure{ErrorCode::InvalidParams, "`" + uri + "` is not an open document"};
  }
  diag::SourceManager sources;
  const diag::FileId file = sources.add(uri, found->second.text);
  diag::Diagnostics diagnostics;
  std::optional<std::string> formatted = syntax::format(sources, file, diagnostics);
  if (!formatted) {
    return Failure{ErrorCode::RequestFailed, "not formatted: the playbook has syntax errors"};
  }
  if (*formatted == found->second.text) return std::vector<TextEdit>{};
  // From the first position to past the last character: the whole text, whatever it holds.
  const auto lines = static_cast<std::uint32_t>(sources.file(file).line_starts.size());
  const diag::SourceRange whole{file, 1, 1, lines, std::numeric_limits<std::uint32_t>::max()};
  return std::vector<TextEdit>{TextEdit{to_lsp(sources, whole), std::move(*formatted)}};
}

}  // namespace huddle::lsp
