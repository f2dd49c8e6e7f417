#include "lsp/completion.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <span>

#include "compiler/sema/types.h"
#include "compiler/syntax/keywords.h"
#include "compiler/syntax/parse.h"
#include "ir/features.h"
#include "ir/names.h"
#include "lsp/symbols.h"

namespace huddle::lsp {
namespace {

using Kind = CompletionContext::Kind;
using Within = CompletionContext::Within;
using syntax::Token;

// The keywords that start a declaration, and what each declaration may go on with.
constexpr const auto& kDeclarations = syntax::kDeclarationKeywords;
constexpr const auto& kPlayDirectives = syntax::kPlayDirectiveKeywords;
constexpr const auto& kRoleClauses = syntax::kRoleClauseKeywords;
// The options: HYSTERESIS and HOLD on a PREDICATE (HYSTERESIS alone on COORDINATION), RATE and
// BOUNDS on ADAPT (keywords.h lists them in that order).
constexpr auto kPredicateOptions = std::span(syntax::kOptionKeywords).first<2>();
constexpr auto kAdaptOptions = std::span(syntax::kOptionKeywords).subspan<2>();
static_assert(kPredicateOptions[1] == "HOLD" && kAdaptOptions[0] == "RATE");

bool is_declaration(std::string_view word) {
  return std::find(kDeclarations.begin(), kDeclarations.end(), word) != kDeclarations.end();
}

// A keyword of the playbook's structure, as opposed to the expression words (and, or, not,
// true, false), which are lower case.
bool is_structure_keyword(const Token& token) {
  return token.kind == Token::Kind::Keyword &&
         std::isupper(static_cast<unsigned char>(token.text[0]));
}

bool ends_operand(const Token& token) {
  return token.kind == Token::Kind::Name || token.kind == Token::Kind::Number ||
         token.text == ")" || token.text == "true" || token.text == "false";
}

bool before(const diag::SourceRange& range, Place place) {
  return range.end_line < place.line ||
         (range.end_line == place.line && range.end_column <= place.column);
}

// The context inside an expression whose tokens so far are `args`.
Kind expression_context(const std::vector<const Token*>& args, std::string& object) {
  if (args.empty()) return Kind::Expression;
  const Token& last = *args.back();
  if (last.text == "." && args.size() >= 2 && args[args.size() - 2]->kind == Token::Kind::Name) {
    object = args[args.size() - 2]->text;
    return Kind::Member;
  }
  return ends_operand(last) ? Kind::Keywords : Kind::Expression;
}

}  // namespace

CompletionContext completion_context(std::string_view text, Place place) {
  CompletionContext context;
  const std::vector<Token> tokens = syntax::tokenize(text);
  std::vector<const Token*> seen;  // the tokens that end before the position
  for (const Token& token : tokens) {
    if (!before(token.range, place)) break;
    seen.push_back(&token);
  }
  // A word that ends right at the position is the one being typed: its start is the prefix.
  if (!seen.empty() && seen.back()->range.end_line == place.line &&
      seen.back()->range.end_column == place.column) {
    const Token& word = *seen.back();
    if (word.kind == Token::Kind::Number) return {Kind::Nothing, Within::Top, {}, {}};
    if (word.kind == Token::Kind::Name || word.kind == Token::Kind::Keyword) {
      context.prefix = word.text;
      seen.pop_back();
    }
  }

  // The last keyword of the structure, the declaration it belongs to, and the tokens after it.
  std::size_t keyword = seen.size();
  for (std::size_t i = seen.size(); i-- > 0;) {
    if (is_structure_keyword(*seen[i])) {
      keyword = i;
      break;
    }
  }
  if (keyword == seen.size()) return context;  // nothing yet: a declaration
  for (std::size_t i = keyword + 1; i-- > 0;) {
    const std::string_view word = seen[i]->text;
    if (!is_structure_keyword(*seen[i]) || !is_declaration(word)) continue;
    context.within = word == "PLAY"           ? Within::Play
                     : word == "ROLE"         ? Within::Role
                     : word == "PREDICATE"    ? Within::Predicate
                     : word == "COORDINATION" ? Within::Coordination
                     : word == "ADAPT"        ? Within::Adapt
                                              : Within::Top;
    break;
  }
  const std::string_view k = seen[keyword]->text;
  const std::vector<const Token*> args(seen.begin() + static_cast<std::ptrdiff_t>(keyword) + 1,
                                       seen.end());
  const std::size_t n = args.size();
  const auto kind = [&]() -> Kind {
    if (k == "PLAY" || k == "ROLE") return n == 0 ? Kind::Nothing : Kind::Keywords;
    if (k == "PREDICATE") {
      if (n < 2) return Kind::Nothing;  // the new name, then `=`
      return expression_context({args.begin() + 2, args.end()}, context.object);
    }
    if (k == "UTILITY") return expression_context(args, context.object);
    if (k == "ROLES") return n == 0 ? Kind::Nothing : Kind::Roles;
    if (k == "ORDER") return Kind::Roles;
    if (k == "FIXED") return n == 0 ? Kind::Nothing : n == 1 ? Kind::Roles : Kind::Keywords;
    if (k == "APPLICABLE") return Kind::Predicates;
    if (k == "DEFAULT") return n == 0 ? Kind::Plays : Kind::Keywords;
    if (k == "FORBID") {
      if (n == 0 || (n == 2 && args[1]->text == "->")) return Kind::Plays;
      return n < 3 ? Kind::Nothing : Kind::Keywords;
    }
    if (k == "BEHAVIOR") return n == 0 ? Kind::Behaviors : Kind::Keywords;
    if (k == "COORDINATION") return n == 0 ? Kind::Schemes : Kind::Keywords;
    if (k == "LEADER") return n == 0 ? Kind::Nothing : Kind::Keywords;  // `lowest` or a number
    if (k == "SELECTION") return n == 0 ? Kind::Selections : Kind::Keywords;
    if (k == "ADAPT") return n == 0 ? Kind::UpdateRules : Kind::Keywords;
    const auto numbers = std::count_if(
        args.begin(), args.end(), [](const Token* t) { return t->kind == Token::Kind::Number; });
    if (k == "REGION") return numbers < 4 ? Kind::Nothing : Kind::Keywords;
    if (k == "BOUNDS") return numbers < 2 ? Kind::Nothing : Kind::Keywords;
    if (k == "OUTCOME" && n == 0) return Kind::Outcomes;
    // TEAM, COMM_TIMEOUT, WEIGHT, DURATION, HYSTERESIS, HOLD, RATE, and OUTCOME after its name:
    // one number (WEIGHT's and OUTCOME's may have a sign).
    return numbers > 0 ? Kind::Keywords : Kind::Nothing;
  };
  context.kind = kind();
  return context;
}

std::vector<CompletionItem> complete(const compiler::Analysis& analysis,
                                     const CompletionContext& context) {
  std::vector<CompletionItem> items;
  const auto add = [&](std::string_view label, CompletionItem::Kind kind, std::string detail) {
    if (!label.starts_with(context.prefix)) return;
    items.push_back(CompletionItem{std::string(label), kind, std::move(detail)});
  };
  const sema::Scope& scope = analysis.model.scope;
  const diag::SourceManager& sources = analysis.sources;
  const auto predicates = [&] {
    for (const ast::Predicate* p : scope.predicates) {
      add(p->name.text, CompletionItem::Kind::Predicate, first_line(sources, p->range));
    }
  };
  const auto keywords = [&](auto list) {
    for (std::string_view word : list) add(word, CompletionItem::Kind::Keyword, {});
  };

  switch (context.kind) {
    case Kind::Nothing:
      break;
    case Kind::Keywords:
      if (context.within == Within::Play) keywords(kPlayDirectives);
      if (context.within == Within::Role) keywords(kRoleClauses);
      if (context.within == Within::Predicate) keywords(kPredicateOptions);
      if (context.within == Within::Coordination) keywords(std::array{kPredicateOptions[0]});
      if (context.within == Within::Adapt) keywords(kAdaptOptions);
      keywords(kDeclarations);
      break;
    case Kind::Roles:
      for (const ast::Role* r : scope.roles) {
        add(r->name.text, CompletionItem::Kind::Role, first_line(sources, r->range));
      }
      break;
    case Kind::Plays:
      for (const ast::Play* p : scope.plays) {
        add(p->name.text, CompletionItem::Kind::Play, first_line(sources, p->range));
      }
      break;
    case Kind::Predicates:
      predicates();
      break;
    case Kind::Behaviors:
      for (const auto& behavior : ir::all_behaviors()) {
        add(behavior.name, CompletionItem::Kind::Behavior,
            std::string(ir::describe(behavior.value)));
      }
      break;
    case Kind::Schemes:
      for (const auto& scheme : ir::all_schemes())
        add(scheme.name, CompletionItem::Kind::Scheme, {});
      break;
    case Kind::Selections:
      for (const auto& selection : ir::all_selections()) {
        add(selection.name, CompletionItem::Kind::Scheme, {});
      }
      break;
    case Kind::UpdateRules:
      for (const auto& rule : ir::all_update_rules()) {
        add(rule.name, CompletionItem::Kind::Scheme, {});
      }
      break;
    case Kind::Outcomes:
      for (const ir::OutcomeInfo& outcome : ir::all_outcomes()) {
        if (outcome.word.empty()) continue;  // a predicate outcome: the predicates follow
        add(outcome.word, CompletionItem::Kind::Constant, std::string(outcome.meaning));
      }
      predicates();
      break;
    case Kind::Expression: {
      predicates();
      std::vector<std::string_view> objects;  // `ball` of `ball.x`, once each
      for (const ir::FeatureInfo& feature : ir::all_features()) {
        const std::size_t dot = feature.name.find('.');
        if (dot == std::string_view::npos) {
          add(feature.name, CompletionItem::Kind::Feature, std::string(feature.meaning));
        } else if (std::find(objects.begin(), objects.end(), feature.name.substr(0, dot)) ==
                   objects.end()) {
          objects.push_back(feature.name.substr(0, dot));
        }
      }
      for (std::string_view object : objects) {
        if (ir::find_feature(object) == nullptr) add(object, CompletionItem::Kind::Feature, {});
      }
      for (const sema::FunctionInfo& function : sema::all_functions()) {
        add(function.name, CompletionItem::Kind::Function, {});
      }
      for (const ir::PossessionInfo& possession : ir::all_possession_values()) {
        add(possession.name, CompletionItem::Kind::Constant, "a possession");
      }
      for (std::string_view word : {"true", "false", "not"}) {
        add(word, CompletionItem::Kind::Keyword, {});
      }
      break;
    }
    case Kind::Member:
      for (const ir::FeatureInfo& feature : ir::all_features()) {
        if (feature.name.size() > context.object.size() + 1 &&
            feature.name.starts_with(context.object) &&
            feature.name[context.object.size()] == '.') {
          add(feature.name.substr(context.object.size() + 1), CompletionItem::Kind::Feature,
              std::string(feature.meaning));
        }
      }
      break;
  }
  return items;
}

}  // namespace huddle::lsp
