// Completion in context (lsp/completion.h): what the tokens before a position allow.
#include "lsp/completion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace huddle::lsp {
namespace {

using Kind = CompletionContext::Kind;
using Within = CompletionContext::Within;

// The context at the end of `text` (its last line, past its last character).
CompletionContext at_end(std::string_view text) {
  const auto newline = text.rfind('\n');
  const std::string_view last = newline == std::string_view::npos ? text : text.substr(newline + 1);
  const auto line = static_cast<std::uint32_t>(std::count(text.begin(), text.end(), '\n') + 1);
  return completion_context(text, Place{line, static_cast<std::uint32_t>(last.size() + 1)});
}

TEST(CompletionContextTest, RolesOnlyAfterRolesAndItsCount) {
  EXPECT_EQ(at_end("PLAY P\nROLES 2 ").kind, Kind::Roles);
  EXPECT_EQ(at_end("PLAY P\nROLES 2 Goalkeeper ").kind, Kind::Roles);
  EXPECT_EQ(at_end("PLAY P\nROLES ").kind, Kind::Nothing);   // the count comes first
  EXPECT_EQ(at_end("PLAY P\nROLES 2").kind, Kind::Nothing);  // typing the count
  EXPECT_EQ(at_end("PLAY P\nORDER ").kind, Kind::Roles);
  EXPECT_EQ(at_end("FIXED 1 ").kind, Kind::Roles);
}

TEST(CompletionContextTest, ThePartOfAWordTypedIsThePrefix) {
  const CompletionContext c = at_end("PLAY P\nROLES 2 Goal");
  EXPECT_EQ(c.kind, Kind::Roles);
  EXPECT_EQ(c.prefix, "Goal");
}

TEST(CompletionContextTest, PlaysAfterForbidOnEitherSideOfTheArrowAndAfterDefault) {
  EXPECT_EQ(at_end("FORBID ").kind, Kind::Plays);
  EXPECT_EQ(at_end("FORBID A ").kind, Kind::Nothing);  // `->` comes next
  EXPECT_EQ(at_end("FORBID A -> ").kind, Kind::Plays);
  EXPECT_EQ(at_end("FORBID A -> B ").kind, Kind::Keywords);
  EXPECT_EQ(at_end("DEFAULT ").kind, Kind::Plays);
}

TEST(CompletionContextTest, PredicatesBehavioursAndSchemesWhereTheyGo) {
  EXPECT_EQ(at_end("PLAY P\nAPPLICABLE fewerPlayers !").kind, Kind::Predicates);
  EXPECT_EQ(at_end("ROLE R\n  BEHAVIOR ").kind, Kind::Behaviors);
  EXPECT_EQ(at_end("COORDINATION ").kind, Kind::Schemes);
}

TEST(CompletionContextTest, ExpressionsOperandsAndMembers) {
  EXPECT_EQ(at_end("PREDICATE p = ").kind, Kind::Expression);
  EXPECT_EQ(at_end("PREDICATE p = ball.x < ").kind, Kind::Expression);
  EXPECT_EQ(at_end("ROLE R UTILITY -distance(self, ").kind, Kind::Expression);
  const CompletionContext member = at_end("PREDICATE p = ball.");
  EXPECT_EQ(member.kind, Kind::Member);
  EXPECT_EQ(member.object, "ball");
  EXPECT_EQ(at_end("PREDICATE ").kind, Kind::Nothing);  // a new name
  EXPECT_EQ(at_end("PREDICATE p = half == 1 ").kind, Kind::Keywords);
  EXPECT_EQ(at_end("PREDICATE p = half == 1 ").within, Within::Predicate);
}

TEST(CompletionContextTest, KeywordsOfTheEnclosingDeclaration) {
  EXPECT_EQ(at_end("").kind, Kind::Keywords);
  EXPECT_EQ(at_end("").within, Within::Top);
  EXPECT_EQ(at_end("PLAY P\nWEIGHT 3\n").within, Within::Play);
  EXPECT_EQ(at_end("ROLE R\n  BEHAVIOR defend\n").within, Within::Role);
  EXPECT_EQ(at_end("TEAM 4\n").kind, Kind::Keywords);
  // Comments are not tokens: a `ROLES` in one does not count.
  EXPECT_EQ(at_end("PLAY P\n# ROLES 2 \n").kind, Kind::Keywords);
}

TEST(CompletionTest, RolesAfterRolesAreTheScopesRolesOnly) {
  const auto analysis =
      compiler::analyze_text("p.play", "ROLE Mine BEHAVIOR roam\nPLAY P\nROLES 1 \n");
  const std::vector<CompletionItem> items = complete(*analysis, at_end("PLAY P\nROLES 1 "));
  ASSERT_FALSE(items.empty());
  for (const CompletionItem& item : items)
    EXPECT_EQ(item.kind, CompletionItem::Kind::Role) << item.label;
  const auto has = [&](std::string_view label) {
    return std::any_of(items.begin(), items.end(),
                       [&](const CompletionItem& i) { return i.label == label; });
  };
  EXPECT_TRUE(has("Mine"));
  EXPECT_TRUE(has("Goalkeeper"));  // the prelude's
  EXPECT_FALSE(has("fewerPlayers"));
}

TEST(CompletionContextTest, SelectionAdaptationAndOutcomeWords) {
  EXPECT_EQ(at_end("SELECTION ").kind, Kind::Selections);
  EXPECT_EQ(at_end("SELECTION weighted ").kind, Kind::Keywords);
  EXPECT_EQ(at_end("ADAPT ").kind, Kind::UpdateRules);
  EXPECT_EQ(at_end("ADAPT exp3 ").kind, Kind::Keywords);
  EXPECT_EQ(at_end("ADAPT exp3 ").within, Within::Adapt);
  EXPECT_EQ(at_end("ADAPT exp3 RATE ").kind, Kind::Nothing);  // a number
  EXPECT_EQ(at_end("ADAPT exp3 RATE 0.2 BOUNDS 1 ").kind, Kind::Nothing);
  EXPECT_EQ(at_end("ADAPT exp3 RATE 0.2 BOUNDS 1 5 ").kind, Kind::Keywords);
  EXPECT_EQ(at_end("ADAPT exp3 RATE 0.2 BOUNDS 1 5 ").within, Within::Adapt);
  EXPECT_EQ(at_end("OUTCOME ").kind, Kind::Outcomes);
  EXPECT_EQ(at_end("OUTCOME goalFor ").kind, Kind::Nothing);  // the reward
  EXPECT_EQ(at_end("OUTCOME goalAgainst -1 ").kind, Kind::Keywords);
  EXPECT_EQ(at_end("PLAY P\nDURATION ").kind, Kind::Nothing);
  EXPECT_EQ(at_end("PLAY P\nDURATION 30 ").within, Within::Play);
}

std::vector<std::string> labels_of(const std::vector<CompletionItem>& items) {
  std::vector<std::string> labels;
  for (const CompletionItem& item : items) labels.push_back(item.label);
  return labels;
}

bool contains(const std::vector<std::string>& labels, std::string_view label) {
  return std::find(labels.begin(), labels.end(), label) != labels.end();
}

TEST(CompletionTest, TheNewKeywordsAreOfferedWhereTheyStart) {
  const auto analysis = compiler::analyze_text("p.play", "PLAY P\nROLES 1 Independent\n");
  const auto top = labels_of(complete(*analysis, at_end("")));
  for (std::string_view word : {"SELECTION", "ADAPT", "OUTCOME"}) EXPECT_TRUE(contains(top, word));
  EXPECT_FALSE(contains(top, "DURATION"));
  EXPECT_FALSE(contains(top, "RATE"));
  const auto in_play = labels_of(complete(*analysis, at_end("PLAY P\nWEIGHT 2 ")));
  EXPECT_TRUE(contains(in_play, "DURATION"));
  EXPECT_FALSE(contains(in_play, "RATE"));
  const auto in_adapt = labels_of(complete(*analysis, at_end("ADAPT hedge ")));
  EXPECT_TRUE(contains(in_adapt, "RATE"));
  EXPECT_TRUE(contains(in_adapt, "BOUNDS"));
  EXPECT_FALSE(contains(in_adapt, "HOLD"));
  const auto in_predicate = labels_of(complete(*analysis, at_end("PREDICATE p = winning ")));
  EXPECT_TRUE(contains(in_predicate, "HOLD"));
  EXPECT_FALSE(contains(in_predicate, "BOUNDS"));
}

TEST(CompletionTest, WordsOfSelectionAdaptAndOutcome) {
  const auto analysis = compiler::analyze_text("p.play", "PREDICATE deep = ball.x > 2 HOLD 1\n");
  EXPECT_EQ(labels_of(complete(*analysis, at_end("SELECTION "))),
            (std::vector<std::string>{"best", "weighted"}));
  EXPECT_EQ(labels_of(complete(*analysis, at_end("ADAPT "))),
            (std::vector<std::string>{"hedge", "exp3", "gradient"}));
  const auto outcomes = labels_of(complete(*analysis, at_end("OUTCOME ")));
  for (std::string_view word : {"goalFor", "goalAgainst", "theirHalf", "possessionWon",
                                "possessionLost", "timeout", "deep", "winning"}) {
    EXPECT_TRUE(contains(outcomes, word)) << word;
  }
  EXPECT_FALSE(contains(outcomes, "predicate"));  // the JSON's kind, not a word of the language
  EXPECT_EQ(labels_of(complete(*analysis, at_end("OUTCOME goal"))),
            (std::vector<std::string>{"goalFor", "goalAgainst"}));
}

TEST(CompletionTest, MembersOfAnObject) {
  const auto analysis = compiler::analyze_text("p.play", "");
  CompletionContext context;
  context.kind = Kind::Member;
  context.object = "self";
  std::vector<std::string> labels;
  for (const CompletionItem& item : complete(*analysis, context)) labels.push_back(item.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"x", "y", "number", "hasBall", "holdsRole"}));
}

}  // namespace
}  // namespace huddle::lsp
