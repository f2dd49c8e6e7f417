// Declarations and scopes (compiler/sema/scope.*): the playbook's declarations replace the
// prelude's in place, silently; a name declared twice in one file is an error.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/compiler/sema/sema_test_util.h"

namespace huddle {
namespace {

using testing_util::compile;
using testing_util::Compiled;

const std::string kPlay =
    "DEFAULT Solo\n"
    "PLAY Solo\n"
    "ROLES 1 Independent\n"
    "ROLES 2 Goalkeeper Independent\n"
    "ROLES 3 Goalkeeper Defender Independent\n"
    "ROLES 4 Goalkeeper Defender Midfielder Independent\n";

template <class List>
std::ptrdiff_t index_of(const List& list, const std::string& name) {
  const auto found =
      std::find_if(list.begin(), list.end(), [&](const auto& d) { return d.name == name; });
  return found == list.end() ? -1 : found - list.begin();
}

TEST(ScopeTest, PlaybookPredicateReplacesThePreludesInPlace) {
  const Compiled prelude_only = compile(kPlay);
  ASSERT_TRUE(prelude_only.output.playbook) << prelude_only.dump();
  const Compiled replaced =
      compile("PREDICATE fewerPlayers = ourActive < theirActive HOLD 2\n" + kPlay);
  ASSERT_TRUE(replaced.output.playbook) << replaced.dump();
  EXPECT_TRUE(replaced.diagnostics().empty()) << replaced.dump();

  const auto& before = prelude_only.ir().predicates;
  const auto& after = replaced.ir().predicates;
  ASSERT_EQ(after.size(), before.size());
  const std::ptrdiff_t at = index_of(after, "fewerPlayers");
  EXPECT_EQ(at, index_of(before, "fewerPlayers"));
  ASSERT_GE(at, 0);
  EXPECT_EQ(after[static_cast<std::size_t>(at)].hold, 2.0);
  EXPECT_EQ(before[static_cast<std::size_t>(at)].hold, 0.0);
}

TEST(ScopeTest, PlaybookRoleReplacesThePreludesInPlace) {
  const Compiled c =
      compile("ROLE Goalkeeper\n  BEHAVIOR guard\n  REGION -1 -0.3 -0.8 0.3\n" + kPlay);
  ASSERT_TRUE(c.output.playbook) << c.dump();
  EXPECT_TRUE(c.diagnostics().empty()) << c.dump();
  const auto& roles = c.ir().roles;
  EXPECT_EQ(std::count_if(roles.begin(), roles.end(),
                          [](const ir::Role& r) { return r.name == "Goalkeeper"; }),
            1);
  ASSERT_EQ(roles.front().name, "Goalkeeper");  // still the prelude's first role
  EXPECT_EQ(roles.front().behavior, ir::Behavior::Guard);
  EXPECT_EQ(roles.front().region.y1, 0.3);
  // No UTILITY: the default, not the prelude's.
  ASSERT_EQ(roles.front().utility.nodes.size(), 2u);
  EXPECT_EQ(roles.front().utility.nodes[0].feature, ir::Feature::TimeToBall);
}

TEST(ScopeTest, NewDeclarationsFollowThePreludeInSourceOrder) {
  const Compiled c = compile(
      "ROLE Sweeper BEHAVIOR guard\n"
      "ROLE Libero BEHAVIOR roam\n"
      "PREDICATE late = timeLeft < 300\n"
      "PREDICATE early = timeLeft > 900\n" +
      kPlay);
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const auto& roles = c.ir().roles;
  ASSERT_GE(roles.size(), 2u);
  EXPECT_EQ(roles[roles.size() - 2].name, "Sweeper");
  EXPECT_EQ(roles.back().name, "Libero");
  const auto& predicates = c.ir().predicates;
  EXPECT_EQ(predicates[predicates.size() - 2].name, "late");
  EXPECT_EQ(predicates.back().name, "early");
}

TEST(ScopeTest, ANameDeclaredTwiceIsReportedAtTheSecond) {
  const Compiled c = compile(
      "PREDICATE late = timeLeft < 300\n"
      "PREDICATE late = timeLeft < 200\n" +
      kPlay + "PLAY Solo\nROLES 1 Striker\n");
  EXPECT_FALSE(c.output.playbook);
  const auto duplicates = c.with_code("PB207");
  ASSERT_EQ(duplicates.size(), 2u) << c.dump();
  EXPECT_EQ(duplicates[0]->message, "predicate `late` is declared twice");
  EXPECT_EQ(duplicates[0]->range.line, 2u);
  ASSERT_EQ(duplicates[0]->notes.size(), 1u);
  EXPECT_EQ(duplicates[0]->notes[0].code, "PB901");
  EXPECT_EQ(duplicates[0]->notes[0].range.line, 1u);
  EXPECT_EQ(duplicates[1]->message, "play `Solo` is declared twice");
}

TEST(ScopeTest, ReplacingThePreludeTwiceIsStillADuplicate) {
  const Compiled c = compile(
      "PREDICATE winning = goalDiff > 1\n"
      "PREDICATE winning = goalDiff > 2\n" +
      kPlay);
  ASSERT_EQ(c.with_code("PB207").size(), 1u) << c.dump();
}

TEST(ScopeTest, SameNameInTwoNamespacesIsFine) {
  const Compiled c = compile(
      "PREDICATE Solo = secondHalf\n"
      "ROLE Solo BEHAVIOR roam\n" +
      kPlay +
      "PLAY Other\nAPPLICABLE Solo\nROLES 1 Solo\nROLES 2 Solo Solo\n"
      "ROLES 3 Solo Solo Solo\nROLES 4 Solo Solo Solo Solo\nWEIGHT 2\n");
  EXPECT_TRUE(c.diagnostics().empty()) << c.dump();
}

TEST(ScopeTest, PredicatesCannotTakeBuiltinNames) {
  for (const char* name :
       {"half", "ball", "self", "timeToBall", "ours", "none", "distance", "if", "field"}) {
    const Compiled c = compile(std::string("PREDICATE ") + name + " = secondHalf\n" + kPlay);
    const auto errors = c.with_code("PB213");
    ASSERT_EQ(errors.size(), 1u) << name << "\n" << c.dump();
    EXPECT_EQ(errors[0]->message,
              std::string("`") + name + "` is a built-in name and cannot name a predicate");
  }
}

TEST(ScopeTest, UnknownNameOfAnotherKindInThePreludeGetsANote) {
  const Compiled c = compile(kPlay +
                             "PLAY Other\nAPPLICABLE Goalkeeper\nROLES 1 fewerPlayers\n"
                             "ROLES 2 Goalkeeper Defender\nROLES 3 Goalkeeper Defender "
                             "Striker\nROLES 4 Goalkeeper Defender Striker Midfielder\n"
                             "WEIGHT 2\n");
  const auto predicate = c.with_code("PB201");
  ASSERT_EQ(predicate.size(), 1u) << c.dump();
  ASSERT_EQ(predicate[0]->notes.size(), 1u);
  EXPECT_EQ(predicate[0]->notes[0].code, "PB903");
  EXPECT_EQ(predicate[0]->notes[0].message, "`Goalkeeper` is declared in the prelude");
  EXPECT_EQ(c.sources.file(predicate[0]->notes[0].range.file).path, "<prelude>");
  const auto role = c.with_code("PB202");
  ASSERT_EQ(role.size(), 1u);
  ASSERT_EQ(role[0]->notes.size(), 1u);
  EXPECT_EQ(role[0]->notes[0].message, "`fewerPlayers` is declared in the prelude");
}

}  // namespace
}  // namespace huddle
