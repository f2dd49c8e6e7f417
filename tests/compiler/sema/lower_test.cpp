// Lowering (compiler/lower/lower.*): the IR exactly as ir/ir.h documents it.
#include "compiler/lower/lower.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "ir/ir_json.h"
#include "ir/validate.h"
#include "tests/compiler/sema/sema_test_util.h"

namespace huddle {
namespace {

namespace fs = std::filesystem;
using testing_util::compile;
using testing_util::Compiled;

std::ptrdiff_t predicate_index(const ir::Playbook& ir, const std::string& name) {
  const auto found = std::find_if(ir.predicates.begin(), ir.predicates.end(),
                                  [&](const ir::Predicate& p) { return p.name == name; });
  return found == ir.predicates.end() ? -1 : found - ir.predicates.begin();
}

std::ptrdiff_t role_index(const ir::Playbook& ir, const std::string& name) {
  const auto found = std::find_if(ir.roles.begin(), ir.roles.end(),
                                  [&](const ir::Role& r) { return r.name == name; });
  return found == ir.roles.end() ? -1 : found - ir.roles.begin();
}

std::vector<fs::path> example_playbooks() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(testing_util::source_dir() / "plays")) {
    if (entry.path().extension() == ".play") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// An OUTCOME's predicate is the IR's index, after the reordering, and the built-in words win
// over a predicate of the same name; a play without DURATION has 0.
TEST(LowerTest, OutcomesNameTheirPredicateByItsIrIndex) {
  const Compiled c = compile(
      "PREDICATE pressing = late and winning\n"
      "PREDICATE late = timeLeft < 300\n"
      "PREDICATE goalFor = ourScore > 2\n"
      "SELECTION weighted\nADAPT hedge\n"
      "OUTCOME pressing 0.5\nOUTCOME goalFor 1\nOUTCOME late -0.25\n"
      "DEFAULT Solo\nTEAM 1\nPLAY Solo\nROLES 1 Independent\n"
      "PLAY Press\nAPPLICABLE pressing goalFor\nROLES 1 Striker\nWEIGHT 2\nDURATION 12.5\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Playbook& ir = c.ir();
  EXPECT_LT(predicate_index(ir, "late"), predicate_index(ir, "pressing"));
  EXPECT_EQ(ir.selection, ir::Selection::Weighted);
  EXPECT_TRUE(ir.adaptation.enabled);
  EXPECT_EQ(ir.adaptation.rule, ir::UpdateRule::Hedge);
  EXPECT_EQ(ir.adaptation.rate, 0.1);
  EXPECT_EQ(ir.adaptation.min_weight, 0.01);
  EXPECT_EQ(ir.adaptation.max_weight, 100);
  ASSERT_EQ(ir.adaptation.outcomes.size(), 3u);
  EXPECT_EQ(ir.adaptation.outcomes[0].kind, ir::OutcomeKind::Predicate);
  EXPECT_EQ(ir.adaptation.outcomes[0].predicate, predicate_index(ir, "pressing"));
  EXPECT_EQ(ir.adaptation.outcomes[0].reward, 0.5);
  EXPECT_EQ(ir.adaptation.outcomes[1].kind, ir::OutcomeKind::GoalFor);
  EXPECT_EQ(ir.adaptation.outcomes[1].predicate, -1);
  EXPECT_EQ(ir.adaptation.outcomes[2].predicate, predicate_index(ir, "late"));
  EXPECT_EQ(ir.adaptation.outcomes[2].reward, -0.25);
  EXPECT_EQ(ir.plays[0].duration, 0);
  EXPECT_EQ(ir.plays[1].duration, 12.5);
  EXPECT_TRUE(ir::validate(ir).empty());
}

// Without SELECTION or ADAPT nothing changes: Fig. 3 and no adaptation, yet OUTCOME lines are
// lowered all the same (with warning PB508).
TEST(LowerTest, WithoutSelectionOrAdaptTheDefaultsAreFigThree) {
  const Compiled c = compile(
      "OUTCOME goalAgainst -1\nDEFAULT Solo\nTEAM 1\nPLAY Solo\n"
      "ROLES 1 Independent\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  EXPECT_EQ(c.ir().selection, ir::Selection::Best);
  EXPECT_FALSE(c.ir().adaptation.enabled);
  ASSERT_EQ(c.ir().adaptation.outcomes.size(), 1u);
  EXPECT_EQ(c.ir().adaptation.outcomes[0].kind, ir::OutcomeKind::GoalAgainst);
  EXPECT_EQ(c.with_code("PB508").size(), 1u);
}

TEST(LowerTest, PredicatesComeAfterThePredicatesTheyRead) {
  // `secondHalf` is the prelude's slot, replaced by one that reads predicates declared later.
  const Compiled c = compile(
      "PREDICATE secondHalf = late or halftimeOver\n"
      "PREDICATE pressing = chasing and winning\n"
      "PREDICATE chasing = late and losing\n"
      "PREDICATE late = timeLeft < 300\n"
      "PREDICATE halftimeOver = half == 2\n"
      "DEFAULT Solo\nTEAM 1\nPLAY Solo\nROLES 1 Independent\n"
      "PLAY Press\nAPPLICABLE pressing\nAPPLICABLE secondHalf\nROLES 1 Striker\nWEIGHT 2\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Playbook& ir = c.ir();
  for (std::size_t i = 0; i < ir.predicates.size(); ++i) {
    for (const ir::Node& node : ir.predicates[i].expr.nodes) {
      if (node.op == ir::Op::Predicate) {
        EXPECT_LT(node.index, static_cast<std::int32_t>(i)) << ir.predicates[i].name;
      }
    }
  }
  EXPECT_LT(predicate_index(ir, "late"), predicate_index(ir, "secondHalf"));
  EXPECT_LT(predicate_index(ir, "halftimeOver"), predicate_index(ir, "secondHalf"));
  EXPECT_LT(predicate_index(ir, "chasing"), predicate_index(ir, "pressing"));
  EXPECT_LT(predicate_index(ir, "late"), predicate_index(ir, "chasing"));
  // Predicates that need no reordering keep the prelude's order.
  EXPECT_LT(predicate_index(ir, "fewerPlayers"), predicate_index(ir, "firstHalf"));
  // Literals point at the reordered list.
  const ir::Play& press = ir.plays[1];
  ASSERT_EQ(press.applicable.size(), 2u);
  EXPECT_EQ(press.applicable[0][0].predicate, predicate_index(ir, "pressing"));
  EXPECT_EQ(press.applicable[1][0].predicate, predicate_index(ir, "secondHalf"));
  EXPECT_TRUE(ir::validate(ir).empty());
}

TEST(LowerTest, CompilingTwiceGivesIdenticalIr) {
  for (const fs::path& path : example_playbooks()) {
    const std::string text = testing_util::read_file(path);
    const Compiled first = compile(text, path.string());
    const Compiled second = compile(text, path.string());
    ASSERT_TRUE(first.output.playbook && second.output.playbook) << path << first.dump();
    EXPECT_EQ(ir::to_json_text(first.ir()), ir::to_json_text(second.ir())) << path;
  }
}

TEST(LowerTest, ExamplePlaybooksLowerToValidIr) {
  for (const fs::path& path : example_playbooks()) {
    const Compiled c = compile(testing_util::read_file(path), path.string());
    ASSERT_TRUE(c.output.playbook) << path << c.dump();
    for (const ir::IrError& error : ir::validate(c.ir()))
      ADD_FAILURE() << path << ": " << error.to_string();
    EXPECT_EQ(c.ir().source, path.filename().string());
  }
}

TEST(LowerTest, SourceIsTheFileNameWithoutFolders) {
  EXPECT_EQ(lower::file_name("plays/sub/a.play"), "a.play");
  EXPECT_EQ(lower::file_name("a.play"), "a.play");
  EXPECT_EQ(lower::file_name("C:\\plays\\b.play"), "b.play");
  const Compiled c = compile("PLAY Solo ROLES 1 Independent TEAM 1", "some/folder/solo.play");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  EXPECT_EQ(c.ir().source, "solo.play");
}

TEST(LowerTest, SettingsAndDefaults) {
  const Compiled c = compile(
      "PLAY Solo ROLES 1 Independent ROLES 2 Independent Striker "
      "ROLES 3 Independent Striker Defender "
      "ROLES 4 Independent Striker Defender Goalkeeper");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Playbook& ir = c.ir();
  EXPECT_EQ(ir.ir_version, ir::kIrVersion);
  EXPECT_EQ(ir.team_size, 4);
  EXPECT_EQ(ir.default_play, 0);
  EXPECT_EQ(ir.comm_timeout, 1.0);
  EXPECT_EQ(ir.scheme, ir::Scheme::PlayBased);
  EXPECT_EQ(ir.greedy_hysteresis, 0.0);
  ASSERT_EQ(ir.plays.size(), 1u);
  EXPECT_EQ(ir.plays[0].weight, 1.0);
  EXPECT_TRUE(ir.plays[0].applicable.empty());
  EXPECT_EQ(ir.plays[0].form, ir::RoleForm::Roles);
  ASSERT_EQ(ir.plays[0].roles_for_count.size(), 4u);
  EXPECT_EQ(ir.plays[0].roles_for_count[1],
            (std::vector<std::int32_t>{static_cast<std::int32_t>(role_index(ir, "Independent")),
                                       static_cast<std::int32_t>(role_index(ir, "Striker"))}));
}

TEST(LowerTest, OrderFillsEveryCountWithItsPrefix) {
  const Compiled c = compile(
      "TEAM 4\nCOORDINATION utility\nCOMM_TIMEOUT 0.5\nFIXED 1 Goalkeeper\n"
      "PLAY Defend\nORDER ActiveDefend PassiveDefend InterceptBall AttackWithoutBall\nWEIGHT 2\n"
      "PLAY Intercept\nORDER InterceptBall PassiveDefend InterceptBall\n"
      "DEFAULT Intercept\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Playbook& ir = c.ir();
  EXPECT_EQ(ir.scheme, ir::Scheme::UtilityBased);
  EXPECT_EQ(ir.comm_timeout, 0.5);
  EXPECT_EQ(ir.default_play, 1);
  const ir::Play& defend = ir.plays[0];
  EXPECT_EQ(defend.form, ir::RoleForm::Order);
  ASSERT_EQ(defend.order.size(), 4u);  // all of it, even beyond the 3 assignable robots
  ASSERT_EQ(defend.roles_for_count.size(), 3u);
  for (std::size_t k = 1; k <= 3; ++k) {
    EXPECT_EQ(defend.roles_for_count[k - 1],
              std::vector<std::int32_t>(defend.order.begin(),
                                        defend.order.begin() + static_cast<std::ptrdiff_t>(k)));
  }
  EXPECT_TRUE(ir::validate(ir).empty());
}

TEST(LowerTest, FixedSortedByRobotAndForbiddenSortedAndDeduplicated) {
  const Compiled c = compile(
      "TEAM 5\nFIXED 4 Striker\nFIXED 1 Goalkeeper\n"
      "FORBID C -> A\nFORBID A -> B\nFORBID C -> A\nFORBID B -> A\n"
      "DEFAULT A\n"
      "PLAY A ROLES 1 Defender ROLES 2 Defender Midfielder ROLES 3 Defender Midfielder "
      "Independent\n"
      "PLAY B ROLES 1 Defender ROLES 2 Defender Midfielder ROLES 3 Defender Midfielder Independent "
      "WEIGHT 2\n"
      "PLAY C ROLES 1 Defender ROLES 2 Defender Midfielder ROLES 3 Defender Midfielder Independent "
      "WEIGHT 3\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Playbook& ir = c.ir();
  ASSERT_EQ(ir.fixed.size(), 2u);
  EXPECT_EQ(ir.fixed[0].robot, 1);
  EXPECT_EQ(ir.fixed[0].role, role_index(ir, "Goalkeeper"));
  EXPECT_EQ(ir.fixed[1].robot, 4);
  ASSERT_EQ(ir.forbidden.size(), 3u);
  EXPECT_EQ(std::pair(ir.forbidden[0].from, ir.forbidden[0].to), std::pair(0, 1));
  EXPECT_EQ(std::pair(ir.forbidden[1].from, ir.forbidden[1].to), std::pair(1, 0));
  EXPECT_EQ(std::pair(ir.forbidden[2].from, ir.forbidden[2].to), std::pair(2, 0));
  EXPECT_TRUE(ir::validate(ir).empty());
}

TEST(LowerTest, HysteresisBandsEachContinuousComparisonWithItsOwnSlot) {
  const Compiled c = compile(
      "PREDICATE attacking = ball.x > 1 and distance(ball, theirGoal) < 2 and half == 2 "
      "HYSTERESIS 0.3\n"
      "TEAM 1 PLAY Solo ROLES 1 Independent\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  EXPECT_TRUE(c.diagnostics().size() == 1 && c.diagnostics()[0].code == "PB902") << c.dump();
  const ir::Playbook& ir = c.ir();
  const ir::Predicate& p =
      ir.predicates[static_cast<std::size_t>(predicate_index(ir, "attacking"))];
  EXPECT_EQ(p.hysteresis, 0.3);
  EXPECT_EQ(p.expr.state_slots, 2);
  std::vector<std::int32_t> slots;
  for (const ir::Node& node : p.expr.nodes) {
    if (node.op == ir::Op::Gt || node.op == ir::Op::Lt) {
      EXPECT_EQ(node.band, 0.3);
      slots.push_back(node.slot);
    }
    if (node.op == ir::Op::Eq) {
      EXPECT_EQ(node.band, 0.0);  // half is discrete
      EXPECT_EQ(node.slot, -1);
    }
  }
  EXPECT_EQ(slots, (std::vector<std::int32_t>{0, 1}));
  EXPECT_EQ(p.expr.type, ir::ValueType::Boolean);
  EXPECT_EQ(p.expr.nodes.back().op, ir::Op::And);
  EXPECT_TRUE(ir::validate(ir).empty());
}

TEST(LowerTest, TapesListOperandsBeforeTheirNode) {
  const Compiled c = compile(
      "ROLE Sweeper BEHAVIOR guard UTILITY -distance(self, ourGoal) + if(self.holdsRole, 0.5, 0)\n"
      "TEAM 1 PLAY Solo ROLES 1 Sweeper\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Role& sweeper = c.ir().roles[static_cast<std::size_t>(role_index(c.ir(), "Sweeper"))];
  const std::vector<ir::Node>& nodes = sweeper.utility.nodes;
  // self, ourGoal, distance, neg, holdsRole, 0.5, 0, if, add
  ASSERT_EQ(nodes.size(), 9u);
  EXPECT_EQ(nodes[0].feature, ir::Feature::Self);
  EXPECT_EQ(nodes[1].feature, ir::Feature::OurGoal);
  EXPECT_EQ(nodes[2].op, ir::Op::Distance);
  EXPECT_EQ(nodes[2].a, 0);
  EXPECT_EQ(nodes[2].b, 1);
  EXPECT_EQ(nodes[3].op, ir::Op::Neg);
  EXPECT_EQ(nodes[3].a, 2);
  EXPECT_EQ(nodes[7].op, ir::Op::If);
  EXPECT_EQ(nodes[7].a, 4);
  EXPECT_EQ(nodes[7].b, 5);
  EXPECT_EQ(nodes[7].c, 6);
  EXPECT_EQ(nodes[8].op, ir::Op::Add);
  EXPECT_EQ(nodes[8].a, 3);
  EXPECT_EQ(nodes[8].b, 7);
  EXPECT_EQ(sweeper.utility.type, ir::ValueType::Number);
  EXPECT_EQ(sweeper.behavior, ir::Behavior::Guard);
  EXPECT_EQ(sweeper.region.x0, -1.0);  // the whole field by default
  EXPECT_EQ(sweeper.region.x1, 1.0);
}

TEST(LowerTest, PossessionConstantsAndPredicateReferences) {
  const Compiled c = compile(
      "PREDICATE theirBallLate = possession == theirs and lastMinute\n"
      "TEAM 1 PLAY Solo ROLES 1 Independent\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Playbook& ir = c.ir();
  const ir::Predicate& p =
      ir.predicates[static_cast<std::size_t>(predicate_index(ir, "theirBallLate"))];
  ASSERT_EQ(p.expr.nodes.size(), 5u);
  EXPECT_EQ(p.expr.nodes[1].op, ir::Op::Constant);
  EXPECT_EQ(p.expr.nodes[1].type, ir::ValueType::Possession);
  EXPECT_EQ(p.expr.nodes[1].constant, static_cast<double>(ir::PossessionValue::Theirs));
  EXPECT_EQ(p.expr.nodes[3].op, ir::Op::Predicate);
  EXPECT_EQ(p.expr.nodes[3].index, predicate_index(ir, "lastMinute"));
}

}  // namespace
}  // namespace huddle
