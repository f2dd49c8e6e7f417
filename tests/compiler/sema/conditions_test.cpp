// PB502: APPLICABLE lines that can never hold (compiler/sema/conditions.*), case by case. Each
// test compiles a two-play playbook whose second play has the line under test, and looks at
// the PB502 warnings only.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/compiler/sema/sema_test_util.h"

namespace huddle {
namespace {

using testing_util::compile;
using testing_util::Compiled;

// `declarations` go before the plays; `line` is the APPLICABLE line of play Test.
Compiled compile_line(const std::string& line, const std::string& declarations = "") {
  return compile(declarations +
                 "\nTEAM 1\nDEFAULT Base\n"
                 "PLAY Base\nROLES 1 Independent\nWEIGHT 1\n"
                 "PLAY Test\nAPPLICABLE " +
                 line + "\nROLES 1 Striker\nWEIGHT 2\n");
}

std::vector<std::string> contradictions(const std::string& line,
                                        const std::string& declarations = "") {
  const Compiled c = compile_line(line, declarations);
  EXPECT_FALSE(c.output.diagnostics.has_errors()) << c.dump();
  std::vector<std::string> messages;
  for (const diag::Diagnostic* d : c.with_code("PB502")) messages.push_back(d->message);
  return messages;
}

std::string clash(const std::string& what) {
  return "this `APPLICABLE` line can never hold: " + what;
}

TEST(ConditionsTest, HalvesExcludeEachOther) {
  EXPECT_EQ(contradictions("firstHalf secondHalf"),
            std::vector{clash("`firstHalf` and `secondHalf` exclude each other")});
}

TEST(ConditionsTest, WinningAndLosingExcludeEachOther) {
  EXPECT_EQ(contradictions("winning losing"),
            std::vector{clash("`winning` and `losing` exclude each other")});
}

TEST(ConditionsTest, FewerAndMorePlayersExcludeEachOther) {
  EXPECT_EQ(contradictions("fewerPlayers morePlayers"),
            std::vector{clash("`fewerPlayers` and `morePlayers` exclude each other")});
}

TEST(ConditionsTest, PossessionValuesExcludeEachOther) {
  const std::string raw =
      "PREDICATE mine = possession == ours\nPREDICATE yours = possession == theirs\n"
      "PREDICATE loose = possession == none\n";
  EXPECT_EQ(contradictions("mine yours", raw),
            std::vector{clash("`mine` and `yours` exclude each other")});
  EXPECT_EQ(contradictions("!mine !yours !loose", raw),
            std::vector{clash("`!mine`, `!yours` and `!loose` exclude each other")});
  // The prelude's are held (HOLD): the analysis does not look into a held predicate.
  EXPECT_TRUE(contradictions("possessionOurs possessionTheirs").empty());
}

TEST(ConditionsTest, PredicateAndItsNegationExcludeEachOther) {
  EXPECT_EQ(contradictions("winning !winning"),
            std::vector{clash("`winning` and `!winning` exclude each other")});
  // Even one the analysis cannot see into.
  EXPECT_EQ(contradictions("ballUpfield secondHalf !ballUpfield",
                           "PREDICATE ballUpfield = ball.x > field.length / 6 HYSTERESIS 0.4"),
            std::vector{clash("`ballUpfield` and `!ballUpfield` exclude each other")});
}

TEST(ConditionsTest, CompatibleConditionsDoNotWarn) {
  for (const char* line : {
           "winning secondHalf",
           "winningBy2OrMoreGoals winning",
           "!winning !losing",                // tied
           "winning !winningBy2OrMoreGoals",  // exactly one goal up
           "lastMinute littleTimeLeft",
           "fewerPlayers losing",
           "possessionOurs !possessionTheirs",
           "firstHalf !secondHalf",
           "evenPlayers !fewerPlayers !morePlayers",
           "ballInOurHalf ballNearOurGoal",
           "tied evenPlayers possessionNone lastMinute secondHalf",
       }) {
    EXPECT_TRUE(contradictions(line).empty()) << line;
  }
}

TEST(ConditionsTest, NotesPointAtTheDefinitionsInvolved) {
  const Compiled c = compile_line("firstHalf secondHalf");
  const auto warnings = c.with_code("PB502");
  ASSERT_EQ(warnings.size(), 1u) << c.dump();
  const diag::Diagnostic& d = *warnings.front();
  EXPECT_EQ(d.severity, diag::Severity::Warning);
  EXPECT_EQ(d.range.line, 8u);  // the APPLICABLE line
  ASSERT_EQ(d.notes.size(), 2u);
  EXPECT_EQ(d.notes[0].code, "PB906");
  EXPECT_EQ(d.notes[0].message, "`firstHalf` is defined here");
  EXPECT_EQ(c.sources.file(d.notes[0].range.file).path, "<prelude>");
  EXPECT_EQ(d.notes[1].message, "`secondHalf` is defined here");
}

TEST(ConditionsTest, ThreeWayClashOnWholeNumbers) {
  // goalDiff <= 0, >= 0 and != 0: no whole number is left.
  EXPECT_EQ(contradictions("!winning !losing !tied"),
            std::vector{clash("`!winning`, `!losing` and `!tied` exclude each other")});
}

TEST(ConditionsTest, HalfIsOneOrTwo) {
  EXPECT_EQ(contradictions("!firstHalf !secondHalf"),
            std::vector{clash("`!firstHalf` and `!secondHalf` exclude each other")});
  EXPECT_EQ(contradictions("thirdHalf", "PREDICATE thirdHalf = half == 3"),
            std::vector{clash("`thirdHalf` can never hold")});
}

TEST(ConditionsTest, WholeNumberFeaturesRoundTheirBounds) {
  // goalDiff is whole: above 0.5 means at least 1, below 1 at most 0.
  EXPECT_EQ(
      contradictions("halfAGoalUp", "PREDICATE halfAGoalUp = goalDiff > 0.5 and goalDiff < 1"),
      std::vector{clash("`halfAGoalUp` can never hold")});
  // ball.x is not: there is room between 0.5 and 1.
  EXPECT_TRUE(
      contradictions("ballMid", "PREDICATE ballMid = ball.x > 0.5 and ball.x < 1 HYSTERESIS 0.1")
          .empty());
}

TEST(ConditionsTest, OwnPredicatesOnClocks) {
  const std::string declarations =
      "PREDICATE early = timeLeft > 900\n"
      "PREDICATE late = timeLeft < 300\n";
  EXPECT_EQ(contradictions("early late", declarations),
            std::vector{clash("`early` and `late` exclude each other")});
  EXPECT_TRUE(contradictions("early !late", declarations).empty());
  EXPECT_EQ(contradictions("overtime", "PREDICATE overtime = timeLeft < 0"),
            std::vector{clash("`overtime` can never hold")});
}

TEST(ConditionsTest, ComparisonsOfTwoFeaturesAreDifferences) {
  // ourScore < theirScore is goalDiff < 0, whichever side each feature is written on.
  EXPECT_EQ(contradictions("behind winning", "PREDICATE behind = ourScore < theirScore"),
            std::vector{clash("`behind` and `winning` exclude each other")});
  EXPECT_EQ(contradictions("outnumbering fewerPlayers",
                           "PREDICATE outnumbering = theirActive < ourActive"),
            std::vector{clash("`outnumbering` and `fewerPlayers` exclude each other")});
  EXPECT_EQ(contradictions("aheadByDifference losing",
                           "PREDICATE aheadByDifference = ourScore - theirScore >= 1"),
            std::vector{clash("`aheadByDifference` and `losing` exclude each other")});
  EXPECT_TRUE(contradictions("behind losing", "PREDICATE behind = ourScore < theirScore").empty());
}

TEST(ConditionsTest, ConstantsAreFoldedAndMayStandOnTheLeft) {
  EXPECT_EQ(contradictions("lastMinute plenty", "PREDICATE plenty = 2 * 60 < timeLeft"),
            std::vector{clash("`lastMinute` and `plenty` exclude each other")});
  EXPECT_EQ(contradictions("mirrored winning", "PREDICATE mirrored = -goalDiff > 0"),
            std::vector{clash("`mirrored` and `winning` exclude each other")});
}

TEST(ConditionsTest, ReferencedPredicatesAreInlined) {
  const std::string declarations = "PREDICATE closeLateGame = tied and secondHalf\n";
  EXPECT_EQ(contradictions("firstHalf closeLateGame", declarations),
            std::vector{clash("`firstHalf` and `closeLateGame` exclude each other")});
  // Through the predicate's own held value too.
  EXPECT_EQ(contradictions("closeLateGame !tied", declarations),
            std::vector{clash("`closeLateGame` and `!tied` exclude each other")});
  const Compiled c = compile_line("firstHalf closeLateGame", declarations);
  const auto warnings = c.with_code("PB502");
  ASSERT_EQ(warnings.size(), 1u);
  std::vector<std::string> notes;
  for (const diag::Diagnostic& note : warnings.front()->notes) notes.push_back(note.message);
  EXPECT_EQ(notes, (std::vector<std::string>{"`firstHalf` is defined here",
                                             "`closeLateGame` is defined here",
                                             "`secondHalf` is defined here"}));
}

TEST(ConditionsTest, NegatedDisjunctionIsAConjunction) {
  EXPECT_EQ(contradictions("neither", "PREDICATE neither = not (firstHalf or secondHalf)"),
            std::vector{clash("`neither` can never hold")});
  // A disjunction itself says nothing definite, and nothing is guessed.
  EXPECT_TRUE(
      contradictions("either !firstHalf", "PREDICATE either = firstHalf or secondHalf").empty());
  EXPECT_TRUE(contradictions("!both firstHalf", "PREDICATE both = firstHalf and tied").empty());
}

TEST(ConditionsTest, HeldPredicatesMayLag) {
  // With HOLD the held value can still be `true` after half time.
  const std::string declarations = "PREDICATE heldFirstHalf = half == 1 HOLD 5\n";
  EXPECT_TRUE(contradictions("heldFirstHalf secondHalf", declarations).empty());
  EXPECT_EQ(contradictions("heldFirstHalf !heldFirstHalf", declarations),
            std::vector{clash("`heldFirstHalf` and `!heldFirstHalf` exclude each other")});
}

TEST(ConditionsTest, HysteresisWidensByHalfTheBand) {
  const std::string declarations =
      "PREDICATE ballLeft = ball.x < -1 HYSTERESIS 0.4\n"
      "PREDICATE ballNearLeft = ball.x > -1 HYSTERESIS 0.4\n"
      "PREDICATE ballRight = ball.x > 1 HYSTERESIS 0.4\n";
  // Both can be held true while ball.x is within 0.2 m of -1.
  EXPECT_TRUE(contradictions("ballLeft ballNearLeft", declarations).empty());
  EXPECT_EQ(contradictions("ballLeft ballRight", declarations),
            std::vector{clash("`ballLeft` and `ballRight` exclude each other")});
  // The prelude's two halves overlap by their 0.2 m band.
  EXPECT_TRUE(contradictions("ballInOurHalf ballInTheirHalf").empty());
}

TEST(ConditionsTest, ArithmeticBeyondDifferencesIsNotGuessed) {
  EXPECT_TRUE(
      contradictions("bigLead losing", "PREDICATE bigLead = ourScore > theirScore + 2").empty());
  EXPECT_TRUE(
      contradictions("farBall firstHalf", "PREDICATE farBall = distance(ball, ourGoal) > 3 HOLD 1")
          .empty());
}

TEST(ConditionsTest, OneWarningPerLine) {
  const Compiled c = compile(
      "TEAM 1\nDEFAULT Base\nPLAY Base\nROLES 1 Independent\n"
      "PLAY Test\n"
      "APPLICABLE firstHalf secondHalf winning losing\n"
      "APPLICABLE fewerPlayers morePlayers\n"
      "APPLICABLE winning\n"
      "ROLES 1 Striker\nWEIGHT 2\n");
  const auto warnings = c.with_code("PB502");
  ASSERT_EQ(warnings.size(), 2u) << c.dump();
  EXPECT_EQ(warnings[0]->range.line, 6u);
  EXPECT_EQ(warnings[1]->range.line, 7u);
}

TEST(ConditionsTest, UnknownPredicatesAreLeftToTheirError) {
  const Compiled c = compile_line("firstHalf secondHalf nosuchThing");
  EXPECT_EQ(c.with_code("PB201").size(), 1u);
  EXPECT_TRUE(c.with_code("PB502").empty());
}

}  // namespace
}  // namespace huddle
