// The syntax phase: checks the bytes, runs the ANTLR-generated lexer and parser, reports syntax
// errors in our own words, and turns the parse tree into the AST at once.
#include "compiler/syntax/parse.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>

#include "PlaybookLexer.h"
#include "PlaybookParser.h"
#include "antlr4-runtime.h"
#include "compiler/syntax/scanner.h"

namespace huddle::syntax {
namespace {

using diag::DiagKind;
using diag::SourceRange;
using gen::PlaybookLexer;
using gen::PlaybookParser;

// ---------------------------------------------------------------------------------------------
// Positions

bool is_real_token(const antlr4::Token* token) {
  // Tokens conjured by error recovery ("missing NAME") have no place in the input.
  return token != nullptr && token->getTokenIndex() != INVALID_INDEX &&
         token->getStartIndex() != INVALID_INDEX;
}

SourceRange token_range(diag::FileId file, const antlr4::Token* token) {
  if (token == nullptr) return {};
  const auto line = static_cast<std::uint32_t>(token->getLine());
  const auto column = static_cast<std::uint32_t>(token->getCharPositionInLine() + 1);
  std::uint32_t length = 1;
  if (is_real_token(token) && token->getStopIndex() >= token->getStartIndex() &&
      token->getType() != antlr4::Token::EOF) {
    length = static_cast<std::uint32_t>(token->getStopIndex() - token->getStartIndex() + 1);
  }
  return SourceRange{file, line, column, line, column + length};
}

// ---------------------------------------------------------------------------------------------
// Syntax errors, in our words: "expected a name, found `ROLES`".

std::string token_display(const antlr4::dfa::Vocabulary& vocabulary, std::size_t type) {
  if (type == antlr4::Token::EOF) return "end of file";
  if (type == PlaybookLexer::NAME) return "a name";
  if (type == PlaybookLexer::NUMBER) return "a number";
  std::string literal = vocabulary.getLiteralName(type);  // 'PLAY', with the quotes
  if (literal.size() >= 2) return "`" + literal.substr(1, literal.size() - 2) + "`";
  return vocabulary.getSymbolicName(type);
}

std::string expected_display(const antlr4::dfa::Vocabulary& vocabulary,
                             const antlr4::misc::IntervalSet& expected) {
  // Where any operand may start, "an expression" says it better than six token names.
  const bool operand = expected.contains(static_cast<std::size_t>(PlaybookLexer::NAME)) &&
                       expected.contains(static_cast<std::size_t>(PlaybookLexer::NUMBER)) &&
                       expected.contains(static_cast<std::size_t>(PlaybookLexer::LPAREN));
  std::vector<std::string> names;
  if (operand) names.emplace_back("an expression");
  for (const ssize_t type : expected.toList()) {
    if (type < 0) continue;  // EPSILON and other pseudo tokens
    const auto token = static_cast<std::size_t>(type);
    if (operand && (token == PlaybookLexer::NAME || token == PlaybookLexer::NUMBER ||
                    token == PlaybookLexer::LPAREN || token == PlaybookLexer::MINUS ||
                    token == PlaybookLexer::TRUE || token == PlaybookLexer::FALSE ||
                    token == PlaybookLexer::NOT)) {
      continue;
    }
    names.push_back(token_display(vocabulary, token));
  }
  if (names.empty()) return "something else";
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

std::string found_display(const antlr4::Token* token) {
  if (token == nullptr || token->getType() == antlr4::Token::EOF) return "end of file";
  std::string text = token->getText();
  if (text.size() > 40) text = text.substr(0, 40) + "…";
  return "`" + text + "`";
}

class SyntaxErrorCollector : public antlr4::BaseErrorListener {
 public:
  SyntaxErrorCollector(diag::FileId file, diag::Diagnostics& diagnostics)
      : file_(file), diagnostics_(diagnostics) {}

  void syntaxError(antlr4::Recognizer* recognizer, antlr4::Token* offending, size_t line,
                   size_t position, const std::string& /*antlr_message*/,
                   std::exception_ptr /*error*/) override {
    SourceRange range = token_range(file_, offending);
    if (!range.valid()) {
      range = SourceRange{
          file_, static_cast<std::uint32_t>(line), static_cast<std::uint32_t>(position + 1),
          static_cast<std::uint32_t>(line), static_cast<std::uint32_t>(position + 2)};
    }
    // Recovery can report twice at one place; once is enough.
    if (range.line == last_line_ && range.column == last_column_) return;
    last_line_ = range.line;
    last_column_ = range.column;
    if (!count_one(range)) throw antlr4::ParseCancellationException("too many syntax errors");
    auto* parser = dynamic_cast<antlr4::Parser*>(recognizer);
    std::string expected = "something else";
    if (parser != nullptr) {
      try {
        expected = expected_display(parser->getVocabulary(), parser->getExpectedTokens());
      } catch (const std::exception&) {
        // The parser's state has no expectation to offer; the position still says enough.
      }
    }
    diagnostics_.report(DiagKind::SyntaxError, range,
                        {"expected " + expected + ", found " + found_display(offending)});
  }

  // A character the lexer could not use. Returns false once there are too many errors.
  bool report_unexpected(const antlr4::Token* token) {
    const SourceRange range = token_range(file_, token);
    if (!count_one(range)) return false;
    diagnostics_.report(DiagKind::UnexpectedCharacter, range, {token->getText()});
    return true;
  }

 private:
  // Counts an error; past the limit, says so once and returns false.
  bool count_one(const SourceRange& range) {
    if (++count_ <= kMaxSyntaxErrors) return true;
    if (count_ == kMaxSyntaxErrors + 1) diagnostics_.report(DiagKind::TooManyErrors, range);
    return false;
  }

  diag::FileId file_;
  diag::Diagnostics& diagnostics_;
  int count_ = 0;
  std::uint32_t last_line_ = 0;
  std::uint32_t last_column_ = 0;
};

// The upper-case keywords start every declaration and directive, so they are where recovery
// resumes. ANTLR's single-token deletion would otherwise drop one to finish a broken
// expression (`PREDICATE p = timeLeft <` then `FORBID A -> B` would read `timeLeft < A`),
// losing the next declaration and its diagnostics. Never delete a keyword.
class KeywordAnchoredRecovery : public antlr4::DefaultErrorStrategy {
 protected:
  antlr4::Token* singleTokenDeletion(antlr4::Parser* recognizer) override {
    const std::size_t type = recognizer->getCurrentToken()->getType();
    if (type >= PlaybookLexer::PLAY && type <= PlaybookLexer::DURATION) return nullptr;
    return DefaultErrorStrategy::singleTokenDeletion(recognizer);
  }
};

// Before parsing: reports every character the lexer could not use, and refuses nesting that
// would make the generated parser recurse too deep (parentheses and runs of prefix operators),
// so that no input can exhaust the stack. Returns whether the file is worth parsing.
bool check_tokens(antlr4::CommonTokenStream& tokens, diag::FileId file,
                  SyntaxErrorCollector& collector, diag::Diagnostics& diagnostics) {
  int parens = 0;
  int prefix_run = 0;
  for (antlr4::Token* token : tokens.getTokens()) {
    switch (token->getType()) {
      case PlaybookLexer::UNEXPECTED_CHAR:
        if (!collector.report_unexpected(token)) return false;
        continue;
      case PlaybookLexer::LPAREN:
        ++parens;
        prefix_run = 0;
        break;
      case PlaybookLexer::RPAREN:
        parens = std::max(0, parens - 1);
        prefix_run = 0;
        break;
      case PlaybookLexer::NOT:
      case PlaybookLexer::MINUS:
      case PlaybookLexer::BANG:
        ++prefix_run;
        break;
      default:
        prefix_run = 0;
        break;
    }
    if (parens + prefix_run > kMaxNesting) {
      diagnostics.report(DiagKind::NestingTooDeep, token_range(file, token),
                         {std::to_string(kMaxNesting)});
      return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------------------------
// Parse tree -> AST. Under error recovery any child may be missing: every accessor is checked.

class AstBuilder {
 public:
  // `recovered`: the tree comes from error recovery, so it may hold error nodes and conjured
  // tokens; a tree from the bail-out fast path holds neither, and the checks are skipped.
  AstBuilder(diag::FileId file, diag::Diagnostics& diagnostics, bool recovered)
      : file_(file), diagnostics_(diagnostics), recovered_(recovered) {}

  // playbook : declaration* EOF
  ast::Playbook build(PlaybookParser::PlaybookContext* ctx) {
    ast::Playbook book;
    book.file = file_;
    if (ctx == nullptr) return book;
    for (auto* declaration : ctx->declaration()) add_declaration(book, declaration);
    return book;
  }

 private:
  SourceRange range(const antlr4::Token* token) const { return token_range(file_, token); }

  SourceRange range(antlr4::ParserRuleContext* ctx) const {
    if (ctx == nullptr) return {};
    const SourceRange start = range(ctx->getStart());
    const antlr4::Token* stop = ctx->getStop();
    if (stop == nullptr || stop->getTokenIndex() < ctx->getStart()->getTokenIndex() ||
        stop->getType() == antlr4::Token::EOF) {
      return start;
    }
    return diag::join(start, range(stop));
  }

  bool usable(antlr4::tree::TerminalNode* node) const {
    if (node == nullptr) return false;
    if (!recovered_) return true;
    return dynamic_cast<antlr4::tree::ErrorNode*>(node) == nullptr &&
           is_real_token(node->getSymbol());
  }

  std::optional<ast::Name> name(antlr4::tree::TerminalNode* node) const {
    if (!usable(node)) return std::nullopt;
    return ast::Name{node->getText(), range(node->getSymbol())};
  }

  // NUMBER, as written; a value that does not fit a double is reported and read as 0.
  std::optional<ast::Number> number(antlr4::tree::TerminalNode* node) {
    if (!usable(node)) return std::nullopt;
    ast::Number n{node->getText(), 0, range(node->getSymbol())};
    const char* first = n.text.data();
    const char* last = first + n.text.size();
    const auto [end, error] = std::from_chars(first, last, n.value);
    if (error != std::errc() || end != last || !std::isfinite(n.value)) {
      diagnostics_.report(DiagKind::NumberOutOfRange, n.range, {n.text});
      n.value = 0;
    }
    return n;
  }

  // signedNumber : MINUS? NUMBER
  std::optional<ast::Number> signed_number(PlaybookParser::SignedNumberContext* ctx) {
    if (ctx == nullptr) return std::nullopt;
    std::optional<ast::Number> n = number(ctx->NUMBER());
    if (!n) return std::nullopt;
    if (usable(ctx->MINUS())) {
      n->value = -n->value;
      n->text = "-" + n->text;
      n->range = diag::join(range(ctx->MINUS()->getSymbol()), n->range);
    }
    return n;
  }

  // declaration : playDecl | teamDecl | defaultDecl | commTimeoutDecl | leaderDecl | forbidDecl
  //             | fixedDecl | coordinationDecl | selectionDecl | adaptDecl | outcomeDecl
  //             | predicateDecl | roleDecl
  void add_declaration(ast::Playbook& book, PlaybookParser::DeclarationContext* ctx) {
    if (ctx == nullptr) return;
    if (auto* play = ctx->playDecl()) {
      add_play(book, play);
    } else if (auto* team = ctx->teamDecl()) {
      if (auto n = number(team->NUMBER())) book.teams.push_back({*n, range(team)});
    } else if (auto* default_decl = ctx->defaultDecl()) {
      if (auto n = name(default_decl->NAME())) book.defaults.push_back({*n, range(default_decl)});
    } else if (auto* timeout = ctx->commTimeoutDecl()) {
      if (auto n = number(timeout->NUMBER())) book.comm_timeouts.push_back({*n, range(timeout)});
    } else if (auto* leader = ctx->leaderDecl()) {
      // leaderDecl : LEADER (NAME | NUMBER)
      ast::LeaderSetting setting{name(leader->NAME()), number(leader->NUMBER()), range(leader)};
      if (setting.rule || setting.robot) book.leaders.push_back(std::move(setting));
    } else if (auto* forbid = ctx->forbidDecl()) {
      // forbidDecl : FORBID NAME ARROW NAME
      auto names = forbid->NAME();
      if (names.size() == 2) {
        auto from = name(names[0]);
        auto to = name(names[1]);
        if (from && to) book.forbids.push_back({*from, *to, range(forbid)});
      }
    } else if (auto* fixed = ctx->fixedDecl()) {
      // fixedDecl : FIXED NUMBER NAME
      auto robot = number(fixed->NUMBER());
      auto role = name(fixed->NAME());
      if (robot && role) book.fixeds.push_back({*robot, *role, range(fixed)});
    } else if (auto* coordination = ctx->coordinationDecl()) {
      // coordinationDecl : COORDINATION NAME (HYSTERESIS NUMBER)?
      if (auto scheme = name(coordination->NAME())) {
        ast::CoordinationSetting setting{*scheme, std::nullopt, range(coordination)};
        if (coordination->HYSTERESIS() != nullptr)
          setting.hysteresis = number(coordination->NUMBER());
        book.coordinations.push_back(std::move(setting));
      }
    } else if (auto* selection = ctx->selectionDecl()) {
      // selectionDecl : SELECTION NAME
      if (auto n = name(selection->NAME())) book.selections.push_back({*n, range(selection)});
    } else if (auto* adapt = ctx->adaptDecl()) {
      add_adapt(book, adapt);
    } else if (auto* outcome = ctx->outcomeDecl()) {
      // outcomeDecl : OUTCOME NAME signedNumber
      auto outcome_name = name(outcome->NAME());
      auto reward = signed_number(outcome->signedNumber());
      if (outcome_name && reward) book.outcomes.push_back({*outcome_name, *reward, range(outcome)});
    } else if (auto* predicate = ctx->predicateDecl()) {
      add_predicate(book, predicate);
    } else if (auto* role = ctx->roleDecl()) {
      add_role(book, role);
    }
  }

  // playDecl : PLAY NAME playDirective*
  void add_play(ast::Playbook& book, PlaybookParser::PlayDeclContext* ctx) {
    auto play_name = name(ctx->NAME());
    if (!play_name) return;
    ast::Play play;
    play.name = *play_name;
    play.range = range(ctx);
    for (auto* directive : ctx->playDirective()) {
      if (auto* applicable = dynamic_cast<PlaybookParser::ApplicableDirectiveContext*>(directive)) {
        // APPLICABLE literal+ ;  literal : BANG? NAME
        ast::Applicable line{{}, range(applicable)};
        for (auto* literal : applicable->literal()) {
          if (auto predicate = name(literal->NAME())) {
            line.literals.push_back({usable(literal->BANG()), *predicate, range(literal)});
          }
        }
        if (!line.literals.empty()) play.applicable.push_back(std::move(line));
      } else if (auto* roles = dynamic_cast<PlaybookParser::RolesDirectiveContext*>(directive)) {
        // ROLES NUMBER NAME*
        auto count = number(roles->NUMBER());
        if (!count) continue;
        ast::RolesDirective d{*count, {}, range(roles)};
        for (auto* role : roles->NAME()) {
          if (auto n = name(role)) d.roles.push_back(*n);
        }
        play.roles.push_back(std::move(d));
      } else if (auto* order = dynamic_cast<PlaybookParser::OrderDirectiveContext*>(directive)) {
        // ORDER NAME+
        ast::OrderDirective d{{}, range(order)};
        for (auto* role : order->NAME()) {
          if (auto n = name(role)) d.roles.push_back(*n);
        }
        play.orders.push_back(std::move(d));
      } else if (auto* weight = dynamic_cast<PlaybookParser::WeightDirectiveContext*>(directive)) {
        // WEIGHT signedNumber
        if (auto w = signed_number(weight->signedNumber())) {
          play.weights.push_back({*w, range(weight)});
        }
      } else if (auto* duration =
                     dynamic_cast<PlaybookParser::DurationDirectiveContext*>(directive)) {
        // DURATION NUMBER
        if (auto seconds = number(duration->NUMBER())) {
          play.durations.push_back({*seconds, range(duration)});
        }
      }
    }
    book.plays.push_back(std::move(play));
  }

  // adaptDecl : ADAPT NAME adaptOption*
  void add_adapt(ast::Playbook& book, PlaybookParser::AdaptDeclContext* ctx) {
    auto rule = name(ctx->NAME());
    if (!rule) return;
    ast::AdaptSetting setting;
    setting.rule = *rule;
    setting.range = range(ctx);
    for (auto* option : ctx->adaptOption()) {
      if (auto* rate = dynamic_cast<PlaybookParser::RateOptionContext*>(option)) {
        // adaptOption : RATE NUMBER
        if (auto n = number(rate->NUMBER())) setting.rates.push_back({*n, range(rate)});
      } else if (auto* bounds = dynamic_cast<PlaybookParser::BoundsOptionContext*>(option)) {
        // adaptOption : BOUNDS NUMBER NUMBER
        auto numbers = bounds->NUMBER();
        if (numbers.size() != 2) continue;
        auto low = number(numbers[0]);
        auto high = number(numbers[1]);
        if (low && high) setting.bounds.push_back({*low, *high, range(bounds)});
      }
    }
    book.adapts.push_back(std::move(setting));
  }

  // predicateDecl : PREDICATE NAME ASSIGN expr predicateOption*
  void add_predicate(ast::Playbook& book, PlaybookParser::PredicateDeclContext* ctx) {
    auto predicate_name = name(ctx->NAME());
    if (!predicate_name) return;
    ast::Predicate predicate;
    predicate.name = *predicate_name;
    predicate.expr = expression(ctx->expr());
    predicate.range = range(ctx);
    for (auto* option : ctx->predicateOption()) {
      if (auto* hysteresis = dynamic_cast<PlaybookParser::HysteresisOptionContext*>(option)) {
        if (auto n = number(hysteresis->NUMBER())) {
          if (predicate.hysteresis.empty()) predicate.hysteresis_range = range(hysteresis);
          predicate.hysteresis.push_back(*n);
        }
      } else if (auto* hold = dynamic_cast<PlaybookParser::HoldOptionContext*>(option)) {
        if (auto n = number(hold->NUMBER())) {
          if (predicate.hold.empty()) predicate.hold_range = range(hold);
          predicate.hold.push_back(*n);
        }
      }
    }
    book.predicates.push_back(std::move(predicate));
  }

  // roleDecl : ROLE NAME roleClause*
  void add_role(ast::Playbook& book, PlaybookParser::RoleDeclContext* ctx) {
    auto role_name = name(ctx->NAME());
    if (!role_name) return;
    ast::Role role;
    role.name = *role_name;
    role.range = range(ctx);
    for (auto* clause : ctx->roleClause()) {
      if (auto* behavior = dynamic_cast<PlaybookParser::BehaviorClauseContext*>(clause)) {
        // BEHAVIOR NAME
        if (auto n = name(behavior->NAME())) {
          role.behaviors.push_back(*n);
          role.behavior_ranges.push_back(range(behavior));
        }
      } else if (auto* region = dynamic_cast<PlaybookParser::RegionClauseContext*>(clause)) {
        // REGION signedNumber signedNumber signedNumber signedNumber
        auto numbers = region->signedNumber();
        if (numbers.size() != 4) continue;
        auto x0 = signed_number(numbers[0]);
        auto y0 = signed_number(numbers[1]);
        auto x1 = signed_number(numbers[2]);
        auto y1 = signed_number(numbers[3]);
        if (x0 && y0 && x1 && y1) role.regions.push_back({*x0, *y0, *x1, *y1, range(region)});
      } else if (auto* utility = dynamic_cast<PlaybookParser::UtilityClauseContext*>(clause)) {
        // UTILITY expr
        role.utilities.push_back(expression(utility->expr()));
        role.utility_ranges.push_back(range(utility));
      }
    }
    book.roles.push_back(std::move(role));
  }

  // --- expressions -------------------------------------------------------------------------

  ast::Expr error_expr(antlr4::ParserRuleContext* ctx) const {
    ast::Expr e;
    e.kind = ast::Expr::Kind::Error;
    e.range = range(ctx);
    return e;
  }

  // Folds `first (op next)*` to the left. Stops deepening past kMaxExprDepth: a chain of
  // thousands of operators is reported once instead of building a tree no phase could walk.
  template <class Operand, class Build>
  ast::Expr fold(antlr4::ParserRuleContext* ctx, Build&& build_operand) {
    ast::Expr result;
    bool have_left = false;
    std::string pending_op;
    for (antlr4::tree::ParseTree* child : ctx->children) {
      if (auto* operand = dynamic_cast<Operand*>(child)) {
        ast::Expr right = build_operand(operand);
        if (!have_left) {
          result = std::move(right);
          have_left = true;
          continue;
        }
        if (pending_op.empty()) continue;
        if (depth_of(result) >= kMaxExprDepth) {
          if (!depth_reported_) {
            diagnostics_.report(DiagKind::NestingTooDeep, right.range,
                                {std::to_string(kMaxExprDepth)});
            depth_reported_ = true;
          }
          return error_expr(ctx);
        }
        ast::Expr binary;
        binary.kind = ast::Expr::Kind::Binary;
        binary.op = pending_op;
        binary.range = diag::join(result.range, right.range);
        binary.args.push_back(std::move(result));
        binary.args.push_back(std::move(right));
        result = std::move(binary);
        pending_op.clear();
      } else if (auto* op_ctx = dynamic_cast<antlr4::ParserRuleContext*>(child)) {
        pending_op = op_ctx->getText();  // addOp, mulOp, compareOp
      } else if (auto* terminal = dynamic_cast<antlr4::tree::TerminalNode*>(child)) {
        if (usable(terminal)) pending_op = terminal->getText();  // `and`, `or`
      }
    }
    if (!have_left) return error_expr(ctx);
    return result;  // moved, not copied: a conditional expression would copy the whole tree
  }

  // The depth of a left-folded chain: its left spine is as deep as the chain is long.
  static int depth_of(const ast::Expr& e) {
    int depth = 0;
    const ast::Expr* node = &e;
    while (node->kind == ast::Expr::Kind::Binary && !node->args.empty()) {
      ++depth;
      node = &node->args.front();
    }
    return depth;
  }

  // expr : andExpr (OR andExpr)*
  ast::Expr expression(PlaybookParser::ExprContext* ctx) {
    if (ctx == nullptr) return error_expr(ctx);
    return fold<PlaybookParser::AndExprContext>(ctx, [this](auto* c) { return and_expr(c); });
  }

  // andExpr : notExpr (AND notExpr)*
  ast::Expr and_expr(PlaybookParser::AndExprContext* ctx) {
    return fold<PlaybookParser::NotExprContext>(ctx, [this](auto* c) { return not_expr(c); });
  }

  // notExpr : NOT notExpr | comparison
  ast::Expr not_expr(PlaybookParser::NotExprContext* ctx) {
    if (usable(ctx->NOT())) {
      if (ctx->notExpr() == nullptr) return error_expr(ctx);
      return unary_node("not", range(ctx), not_expr(ctx->notExpr()));
    }
    if (ctx->comparison() == nullptr) return error_expr(ctx);
    return comparison(ctx->comparison());
  }

  // comparison : additive (compareOp additive)?
  ast::Expr comparison(PlaybookParser::ComparisonContext* ctx) {
    return fold<PlaybookParser::AdditiveContext>(ctx, [this](auto* c) { return additive(c); });
  }

  // additive : multiplicative (addOp multiplicative)*
  ast::Expr additive(PlaybookParser::AdditiveContext* ctx) {
    return fold<PlaybookParser::MultiplicativeContext>(
        ctx, [this](auto* c) { return multiplicative(c); });
  }

  // multiplicative : unary (mulOp unary)*
  ast::Expr multiplicative(PlaybookParser::MultiplicativeContext* ctx) {
    return fold<PlaybookParser::UnaryContext>(ctx, [this](auto* c) { return unary(c); });
  }

  static ast::Expr unary_node(std::string op, SourceRange whole, ast::Expr operand) {
    ast::Expr e;
    e.kind = ast::Expr::Kind::Unary;
    e.op = std::move(op);
    e.range = whole;
    e.args.push_back(std::move(operand));
    return e;
  }

  // unary : MINUS unary | primary
  ast::Expr unary(PlaybookParser::UnaryContext* ctx) {
    if (usable(ctx->MINUS())) {
      if (ctx->unary() == nullptr) return error_expr(ctx);
      return unary_node("-", range(ctx), unary(ctx->unary()));
    }
    if (ctx->primary() == nullptr) return error_expr(ctx);
    return primary(ctx->primary());
  }

  // primary : NUMBER | (TRUE | FALSE) | NAME LPAREN (expr (COMMA expr)*)? RPAREN
  //         | NAME (DOT NAME)? | LPAREN expr RPAREN
  ast::Expr primary(PlaybookParser::PrimaryContext* ctx) {
    ast::Expr e;
    e.range = range(ctx);
    if (auto* n = dynamic_cast<PlaybookParser::NumberPrimaryContext*>(ctx)) {
      auto value = number(n->NUMBER());
      if (!value) return error_expr(ctx);
      e.kind = ast::Expr::Kind::Number;
      e.number = value->value;
      return e;
    }
    if (auto* b = dynamic_cast<PlaybookParser::BoolPrimaryContext*>(ctx)) {
      e.kind = ast::Expr::Kind::Bool;
      e.boolean = usable(b->TRUE());
      return e;
    }
    if (auto* call = dynamic_cast<PlaybookParser::CallPrimaryContext*>(ctx)) {
      auto function = name(call->NAME());
      if (!function) return error_expr(ctx);
      e.kind = ast::Expr::Kind::Call;
      e.name = function->text;
      e.name_range = function->range;
      for (auto* arg : call->expr()) e.args.push_back(expression(arg));
      return e;
    }
    if (auto* named = dynamic_cast<PlaybookParser::NamePrimaryContext*>(ctx)) {
      auto names = named->NAME();
      if (names.empty()) return error_expr(ctx);
      auto object = name(names[0]);
      if (!object) return error_expr(ctx);
      e.name = object->text;
      e.name_range = object->range;
      e.kind = ast::Expr::Kind::Name;
      if (named->DOT() != nullptr) {
        auto member = names.size() > 1 ? name(names[1]) : std::nullopt;
        if (!member) return error_expr(ctx);
        e.kind = ast::Expr::Kind::Member;
        e.member = member->text;
        e.name_range = member->range;
      }
      return e;
    }
    if (auto* paren = dynamic_cast<PlaybookParser::ParenPrimaryContext*>(ctx)) {
      if (paren->expr() == nullptr) return error_expr(ctx);
      ast::Expr inner = expression(paren->expr());
      inner.range = e.range;  // include the parentheses
      return inner;
    }
    return error_expr(ctx);
  }

  diag::FileId file_;
  diag::Diagnostics& diagnostics_;
  bool recovered_;
  bool depth_reported_ = false;
};

SourceRange offset_range(std::string_view text, diag::FileId file, std::size_t offset) {
  std::uint32_t line = 1;
  std::uint32_t column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;
    }
  }
  return SourceRange{file, line, column, line, column + 1};
}

}  // namespace

std::size_t find_invalid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x80) {
      ++i;
      continue;
    }
    std::size_t length = 0;
    std::uint32_t code_point = 0;
    if ((byte & 0xE0) == 0xC0) {
      length = 2;
      code_point = byte & 0x1F;
    } else if ((byte & 0xF0) == 0xE0) {
      length = 3;
      code_point = byte & 0x0F;
    } else if ((byte & 0xF8) == 0xF0) {
      length = 4;
      code_point = byte & 0x07;
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return i;
      code_point = (code_point << 6) | (next & 0x3F);
    }
    const bool overlong = (length == 2 && code_point < 0x80) ||
                          (length == 3 && code_point < 0x800) ||
                          (length == 4 && code_point < 0x10000);
    const bool surrogate = code_point >= 0xD800 && code_point <= 0xDFFF;
    if (overlong || surrogate || code_point > 0x10FFFF) return i;
    i += length;
  }
  return std::string_view::npos;
}

std::vector<Token> tokenize(std::string_view text, Comments comments) {
  std::vector<Token> out;
  if (text.size() > kMaxFileBytes || find_invalid_utf8(text) != std::string_view::npos) return out;
  try {
    ScannedTokenSource source(text, comments == Comments::Keep);
    for (std::unique_ptr<antlr4::Token> token = source.nextToken();
         token->getType() != antlr4::Token::EOF; token = source.nextToken()) {
      const std::size_t type = token->getType();
      if (type == PlaybookLexer::UNEXPECTED_CHAR) continue;
      Token& t = out.emplace_back();
      t.text = token->getText();
      // Not token_range: a token straight from the source has no index in a stream yet.
      const auto line = static_cast<std::uint32_t>(token->getLine());
      const auto column = static_cast<std::uint32_t>(token->getCharPositionInLine() + 1);
      const auto length =
          static_cast<std::uint32_t>(token->getStopIndex() - token->getStartIndex() + 1);
      t.range = SourceRange{0, line, column, line, column + length};
      t.kind = type == PlaybookLexer::COMMENT  ? Token::Kind::Comment
               : type == PlaybookLexer::NAME   ? Token::Kind::Name
               : type == PlaybookLexer::NUMBER ? Token::Kind::Number
               : std::isalpha(static_cast<unsigned char>(t.text.front())) != 0
                   ? Token::Kind::Keyword
                   : Token::Kind::Symbol;
    }
  } catch (const std::exception&) {
    out.clear();  // as in parse: a failure inside the ANTLR runtime is our bug, not the user's
  }
  return out;
}

ast::Playbook parse(const diag::SourceManager& sources, diag::FileId file,
                    diag::Diagnostics& diagnostics) {
  ast::Playbook empty;
  empty.file = file;
  const std::string& text = sources.file(file).text;
  if (text.size() > kMaxFileBytes) {
    diagnostics.report(DiagKind::FileTooLarge, diag::SourceRange{file},
                       {std::to_string(text.size()), std::to_string(kMaxFileBytes)});
    return empty;
  }
  // The scanner (like ANTLR's input stream) reads only valid UTF-8; say where it is not.
  if (const std::size_t bad = find_invalid_utf8(text); bad != std::string_view::npos) {
    diagnostics.report(DiagKind::InvalidUtf8, offset_range(text, file, bad), {std::to_string(bad)});
    return empty;
  }

  try {
    ScannedTokenSource source(text);
    antlr4::CommonTokenStream tokens(&source);
    tokens.fill();
    SyntaxErrorCollector collector(file, diagnostics);
    if (!check_tokens(tokens, file, collector, diagnostics)) return empty;

    PlaybookParser parser(&tokens);
    parser.removeErrorListeners();

    // Fast path: SLL prediction, giving up at the first error (almost every file is valid).
    // Only a file with an error is parsed again with full LL and error recovery.
    parser.getInterpreter<antlr4::atn::ParserATNSimulator>()->setPredictionMode(
        antlr4::atn::PredictionMode::SLL);
    parser.setErrorHandler(std::make_shared<antlr4::BailErrorStrategy>());
    PlaybookParser::PlaybookContext* tree = nullptr;
    try {
      tree = parser.playbook();
    } catch (const antlr4::ParseCancellationException&) {
      tree = nullptr;
    }
    const bool recovered = tree == nullptr;
    if (recovered) {
      tokens.seek(0);
      parser.reset();
      parser.getInterpreter<antlr4::atn::ParserATNSimulator>()->setPredictionMode(
          antlr4::atn::PredictionMode::LL);
      parser.setErrorHandler(std::make_shared<KeywordAnchoredRecovery>());
      parser.addErrorListener(&collector);
      try {
        tree = parser.playbook();
      } catch (const antlr4::ParseCancellationException&) {
        return empty;  // too many errors, already said so
      }
      parser.removeErrorListeners();
    }
    AstBuilder builder(file, diagnostics, recovered);
    return builder.build(tree);
  } catch (const std::exception& error) {
    // A failure inside the ANTLR runtime is our bug, never the user's; report it as an error at
    // the file rather than crash, so that a coach's upload still gets an answer.
    diagnostics.report(DiagKind::SyntaxError, diag::SourceRange{file},
                       {std::string("internal parser error: ") + error.what()});
    return empty;
  }
}

}  // namespace huddle::syntax
