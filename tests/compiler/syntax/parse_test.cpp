// The syntax phase on its own: the AST it builds, and the limits golden files cannot show.
#include "compiler/syntax/parse.h"

#include <gtest/gtest.h>

namespace huddle::syntax {
namespace {

struct Parsed {
  diag::SourceManager sources;
  diag::Diagnostics diagnostics;
  ast::Playbook book;
};

std::unique_ptr<Parsed> parse_text(std::string text) {
  auto p = std::make_unique<Parsed>();
  const diag::FileId file = p->sources.add("test.play", std::move(text));
  p->book = parse(p->sources, file, p->diagnostics);
  return p;
}

TEST(ParseTest, FigureTwoBecomesOnePlayWithItsDirectives) {
  auto p = parse_text(
      "PLAY StrongDefense\n"
      "APPLICABLE fewerPlayers\n"
      "APPLICABLE secondHalf winningBy2OrMoreGoals\n"
      "ROLES 1 Goalkeeper\n"
      "ROLES 2 Goalkeeper Defender\n"
      "ROLES 3 Goalkeeper Defender Independent\n"
      "ROLES 4 Goalkeeper Defender Midfielder Independent\n"
      "WEIGHT 3\n");
  EXPECT_TRUE(p->diagnostics.all().empty());
  ASSERT_EQ(p->book.plays.size(), 1u);
  const ast::Play& play = p->book.plays[0];
  EXPECT_EQ(play.name.text, "StrongDefense");
  ASSERT_EQ(play.applicable.size(), 2u);
  EXPECT_EQ(play.applicable[1].literals.size(), 2u);
  EXPECT_EQ(play.applicable[1].literals[1].predicate.text, "winningBy2OrMoreGoals");
  ASSERT_EQ(play.roles.size(), 4u);
  EXPECT_EQ(play.roles[3].count.value, 4);
  EXPECT_EQ(play.roles[3].roles[2].text, "Midfielder");
  ASSERT_EQ(play.weights.size(), 1u);
  EXPECT_EQ(play.weights[0].weight.value, 3);
  // Positions are 1-based lines and code-point columns.
  EXPECT_EQ(play.roles[1].roles[1].range.line, 5u);
  EXPECT_EQ(play.roles[1].roles[1].range.column, 20u);
  EXPECT_EQ(play.roles[1].roles[1].range.end_column, 28u);
}

TEST(ParseTest, LineBreaksCarryNoMeaning) {
  auto p = parse_text("PLAY A ROLES 1 Goalkeeper WEIGHT -2 PLAY B\nROLES\n1\nDefender");
  EXPECT_TRUE(p->diagnostics.all().empty());
  ASSERT_EQ(p->book.plays.size(), 2u);
  EXPECT_EQ(p->book.plays[0].weights[0].weight.value, -2);
  EXPECT_EQ(p->book.plays[1].roles[0].roles[0].text, "Defender");
}

TEST(ParseTest, OperatorsBindAsDocumented) {
  // not > and > or; comparison above them; * above +; unary minus tightest.
  auto p = parse_text("PREDICATE p = not a or b and c < 1 + 2 * -x");
  ASSERT_TRUE(p->diagnostics.all().empty());
  const ast::Expr& e = p->book.predicates.at(0).expr;
  ASSERT_EQ(e.op, "or");
  EXPECT_EQ(e.args[0].op, "not");
  const ast::Expr& conj = e.args[1];
  ASSERT_EQ(conj.op, "and");
  const ast::Expr& cmp = conj.args[1];
  ASSERT_EQ(cmp.op, "<");
  const ast::Expr& sum = cmp.args[1];
  ASSERT_EQ(sum.op, "+");
  ASSERT_EQ(sum.args[1].op, "*");
  EXPECT_EQ(sum.args[1].args[1].op, "-");
  EXPECT_EQ(sum.args[1].args[1].args[0].name, "x");
}

TEST(ParseTest, ChainsFoldToTheLeft) {
  auto p = parse_text("PREDICATE p = 10 - 4 - 3 > 0");
  ASSERT_TRUE(p->diagnostics.all().empty());
  const ast::Expr& minus = p->book.predicates.at(0).expr.args[0];
  ASSERT_EQ(minus.op, "-");
  EXPECT_EQ(minus.args[0].op, "-");  // (10 - 4) - 3
  EXPECT_EQ(minus.args[1].number, 3);
}

TEST(ParseTest, MembersCallsAndComments) {
  auto p = parse_text(
      "# a comment\n"
      "ROLE Keeper BEHAVIOR keep_goal // another\n"
      "  REGION -1 -0.5 -0.7 0.5\n"
      "  UTILITY -distance(self, ourGoal) + if(self.holdsRole, 0.5, 0)\n");
  ASSERT_TRUE(p->diagnostics.all().empty());
  const ast::Role& role = p->book.roles.at(0);
  EXPECT_EQ(role.behaviors.at(0).text, "keep_goal");
  EXPECT_EQ(role.regions.at(0).y0.value, -0.5);
  EXPECT_EQ(role.regions.at(0).x1.text, "-0.7");
  const ast::Expr& utility = role.utilities.at(0);
  ASSERT_EQ(utility.op, "+");
  EXPECT_EQ(utility.args[0].args[0].kind, ast::Expr::Kind::Call);
  EXPECT_EQ(utility.args[0].args[0].args.size(), 2u);
  const ast::Expr& holds = utility.args[1].args[0];
  EXPECT_EQ(holds.kind, ast::Expr::Kind::Member);
  EXPECT_EQ(holds.name, "self");
  EXPECT_EQ(holds.member, "holdsRole");
}

TEST(ParseTest, ABrokenDeclarationDoesNotHideTheNextOne) {
  auto p = parse_text("PREDICATE late = timeLeft <\nPLAY Next ROLES 1 Goalkeeper\n");
  ASSERT_EQ(p->diagnostics.all().size(), 1u);
  EXPECT_EQ(p->diagnostics.all()[0].code, "PB103");
  ASSERT_EQ(p->book.plays.size(), 1u);
  EXPECT_EQ(p->book.plays[0].name.text, "Next");
}

TEST(ParseTest, SelectionAdaptOutcomeAndDuration) {
  auto p = parse_text(
      "SELECTION weighted ADAPT exp3 BOUNDS 0.05 20 RATE 0.2\n"
      "OUTCOME goalAgainst -1 OUTCOME ballDeep 0.5\n"
      "PLAY Attack ROLES 1 Striker DURATION 30 WEIGHT 2\n");
  EXPECT_TRUE(p->diagnostics.all().empty());
  ASSERT_EQ(p->book.selections.size(), 1u);
  EXPECT_EQ(p->book.selections[0].mode.text, "weighted");
  ASSERT_EQ(p->book.adapts.size(), 1u);
  const ast::AdaptSetting& adapt = p->book.adapts[0];
  EXPECT_EQ(adapt.rule.text, "exp3");
  ASSERT_EQ(adapt.rates.size(), 1u);
  EXPECT_EQ(adapt.rates[0].rate.value, 0.2);
  ASSERT_EQ(adapt.bounds.size(), 1u);  // the options in any order
  EXPECT_EQ(adapt.bounds[0].min.value, 0.05);
  EXPECT_EQ(adapt.bounds[0].max.value, 20);
  ASSERT_EQ(p->book.outcomes.size(), 2u);
  EXPECT_EQ(p->book.outcomes[0].outcome.text, "goalAgainst");
  EXPECT_EQ(p->book.outcomes[0].reward.value, -1);
  EXPECT_EQ(p->book.outcomes[0].reward.text, "-1");
  EXPECT_EQ(p->book.outcomes[1].outcome.text, "ballDeep");
  ASSERT_EQ(p->book.plays.size(), 1u);
  ASSERT_EQ(p->book.plays[0].durations.size(), 1u);
  EXPECT_EQ(p->book.plays[0].durations[0].seconds.value, 30);
  EXPECT_EQ(p->book.plays[0].weights[0].weight.value, 2);
}

// The new keywords are places recovery resumes at, as every upper-case keyword is.
TEST(ParseTest, ABrokenDeclarationDoesNotHideANewKeywordsDeclaration) {
  auto p = parse_text(
      "PREDICATE late = timeLeft <\nOUTCOME goalFor 1\nPLAY P DURATION\n"
      "ADAPT hedge\n");
  ASSERT_EQ(p->diagnostics.all().size(), 2u);
  EXPECT_EQ(p->diagnostics.all()[0].code, "PB103");
  EXPECT_EQ(p->diagnostics.all()[1].code, "PB103");  // DURATION without its number
  ASSERT_EQ(p->book.outcomes.size(), 1u);
  EXPECT_EQ(p->book.outcomes[0].outcome.text, "goalFor");
  ASSERT_EQ(p->book.adapts.size(), 1u);
  EXPECT_EQ(p->book.adapts[0].rule.text, "hedge");
}

TEST(ParseTest, AFileOverTheSizeLimitIsRefusedWithoutParsing) {
  auto p = parse_text(std::string(kMaxFileBytes + 1, ' '));
  ASSERT_EQ(p->diagnostics.all().size(), 1u);
  EXPECT_EQ(p->diagnostics.all()[0].code, "PB107");
  EXPECT_FALSE(p->diagnostics.all()[0].range.valid());
}

TEST(ParseTest, ALongChainIsReportedOnceNotWalked) {
  std::string text = "PREDICATE p = 1";
  for (int i = 0; i < 5000; ++i) text += " + 1";
  text += " > 0";
  auto p = parse_text(text);
  ASSERT_EQ(p->diagnostics.all().size(), 1u);
  EXPECT_EQ(p->diagnostics.all()[0].code, "PB104");
  // The chain becomes one Error operand of the comparison.
  EXPECT_EQ(p->book.predicates.at(0).expr.args.at(0).kind, ast::Expr::Kind::Error);
}

TEST(ParseTest, FindsInvalidUtf8) {
  EXPECT_EQ(find_invalid_utf8("plain"), std::string_view::npos);
  EXPECT_EQ(find_invalid_utf8("caf\xc3\xa9"), std::string_view::npos);
  EXPECT_EQ(find_invalid_utf8("a\x80"), 1u);             // lone continuation byte
  EXPECT_EQ(find_invalid_utf8("\xc0\xaf"), 0u);          // overlong
  EXPECT_EQ(find_invalid_utf8("\xed\xa0\x80"), 0u);      // surrogate
  EXPECT_EQ(find_invalid_utf8("ab\xe2\x82"), 2u);        // truncated
  EXPECT_EQ(find_invalid_utf8("\xf4\x90\x80\x80"), 0u);  // beyond U+10FFFF
}

}  // namespace
}  // namespace huddle::syntax
