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
