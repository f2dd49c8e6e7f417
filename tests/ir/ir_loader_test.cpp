#include "ir/ir_loader.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ir/eval.h"
#include "ir/ir_json.h"
#include "tests/ir/sample_ir.h"

namespace huddle::ir {
namespace {

using testing::sample_playbook;
using testing::Tape;

std::string errors_text(const std::vector<IrError>& errors) {
  std::string text;
  for (const IrError& error : errors) text += "  " + error.to_string() + "\n";
  return text;
}

bool has_error(const std::vector<IrError>& errors, const std::string& pointer,
               const std::string& message) {
  for (const IrError& error : errors) {
    if (error.pointer == pointer && error.message.find(message) != std::string::npos) return true;
  }
  return false;
}

const std::string& sample_text() {
  static const std::string text = to_json_text(sample_playbook());
  return text;
}

TEST(IrLoaderTest, LoadsTheSample) {
  const LoadResult result = load_ir(sample_text());
  ASSERT_TRUE(result.ok()) << errors_text(result.errors);
  EXPECT_TRUE(result.errors.empty());
  EXPECT_EQ(result.playbook->plays.size(), 3u);
}

TEST(IrLoaderTest, ErrorsReadAsPointerThenMessage) {
  EXPECT_EQ((IrError{"/plays/2/roles_for_count/1/0", "role index 17 out of range (12 roles)"})
                .to_string(),
            "/plays/2/roles_for_count/1/0: role index 17 out of range (12 roles)");
  EXPECT_EQ((IrError{"", "invalid JSON at line 1, column 1: x"}).to_string(),
            "invalid JSON at line 1, column 1: x");
  EXPECT_EQ(escape_pointer_token("a/b~c"), "a~1b~0c");
}

// --- Bad JSON text: each case edits the canonical text of the sample in one place.

struct TextCase {
  const char* name;
  const char* find;  // replaced at its first occurrence
  const char* replace;
  const char* pointer;  // where the error must be
  const char* message;  // a part of its message
};

class BadTextTest : public ::testing::TestWithParam<TextCase> {};

TEST_P(BadTextTest, IsRejectedWithItsPlace) {
  const TextCase& c = GetParam();
  std::string text = sample_text();
  const std::size_t at = text.find(c.find);
  ASSERT_NE(at, std::string::npos) << "the sample no longer contains: " << c.find;
  text.replace(at, std::string(c.find).size(), c.replace);
  const LoadResult result = load_ir(text);
  EXPECT_FALSE(result.ok());
  EXPECT_TRUE(has_error(result.errors, c.pointer, c.message))
      << "expected " << c.pointer << ": …" << c.message << "…\ngot:\n"
      << errors_text(result.errors);
}

const TextCase kTextCases[] = {
    {"OtherVersion", "\"ir_version\": 3", "\"ir_version\": 7", "/ir_version",
     "ir_version 7 is not supported (this build reads 3)"},
    {"FormerVersion", "\"ir_version\": 3", "\"ir_version\": 2", "/ir_version",
     "ir_version 2 is not supported (this build reads 3)"},
    {"NoVersion", "\"ir_version\": 3,\n", "", "/ir_version", "required, but missing"},
    {"VersionAsString", "\"ir_version\": 3", "\"ir_version\": \"3\"", "/ir_version",
     "expected an integer, found a string"},
    {"TeamSizeAsString", "\"team_size\": 4", "\"team_size\": \"four\"", "/team_size",
     "expected an integer, found a string"},
    {"TeamSizeFractional", "\"team_size\": 4", "\"team_size\": 4.5", "/team_size",
     "expected an integer, found the number 4.5"},
    {"TeamSizeHuge", "\"team_size\": 4", "\"team_size\": 99999999999", "/team_size",
     "integer 99999999999 out of range"},
    {"TeamSizeTooLarge", "\"team_size\": 4", "\"team_size\": 12", "/team_size",
     "team_size 12 out of range 1..11"},
    {"UnknownScheme", "\"scheme\": \"plays\"", "\"scheme\": \"play_based\"", "/scheme",
     "unknown coordination scheme `play_based` (expected one of plays, utility, greedy)"},
    {"TimeoutNull", "\"comm_timeout\": 1.5", "\"comm_timeout\": null", "/comm_timeout",
     "expected a number, found null"},
    {"NoFixedLeader", "\"fixed_leader\": 3,\n", "", "/fixed_leader", "required, but missing"},
    {"FixedLeaderAsName", "\"fixed_leader\": 3", "\"fixed_leader\": \"lowest\"", "/fixed_leader",
     "expected an integer, found a string"},
    {"TimeoutOverflow", "\"comm_timeout\": 1.5", "\"comm_timeout\": 1e400", "",
     "invalid JSON: number overflow"},
    {"NotANumber", "\"weight\": 3.0", "\"weight\": NaN", "", "invalid JSON at line"},
    {"Infinity", "\"weight\": 3.0", "\"weight\": Infinity", "", "invalid JSON at line"},
    {"UnknownKey", "\"source\": \"sample.play\",", "\"source\": \"sample.play\", \"extra\": 1,",
     "/extra", "unknown key `extra`"},
    {"DuplicateKey", "\"team_size\": 4,", "\"team_size\": 4, \"team_size\": 5,", "/team_size",
     "key `team_size` given twice"},
    {"DuplicateKeyInNode", "{\"op\": \"lt\", \"type\": \"boolean\", \"a\": 0, \"b\": 1}",
     "{\"op\": \"lt\", \"type\": \"boolean\", \"a\": 0, \"b\": 1, \"b\": 0}",
     "/predicates/0/expr/nodes/2/b", "given twice"},
    {"MissingKey", "\"weight\": 2.5,\n", "", "/plays/1/weight", "required, but missing"},
    {"ForbiddenNotArray", "\"forbidden\": [\n    {\"from\": 0, \"to\": 1}\n  ]",
     "\"forbidden\": {}", "/forbidden", "expected an array, found an object"},
    {"FixedEntryNotObject", "{\"robot\": 1, \"role\": 0}", "[1, 0]", "/fixed/0",
     "expected an object, found an array"},
    {"UnknownOp", "\"op\": \"lt\"", "\"op\": \"less\"", "/predicates/0/expr/nodes/2/op",
     "unknown op `less`"},
    {"OpNotString", "\"op\": \"lt\"", "\"op\": 11", "/predicates/0/expr/nodes/2/op",
     "expected an op name, found the number 11"},
    {"NodeWithoutOp", "{\"op\": \"lt\", ", "{", "/predicates/0/expr/nodes/2/op",
     "required, but missing"},
    {"NodeNotObject", "{\"op\": \"feature\", \"type\": \"number\", \"feature\": \"ourActive\"}",
     "17", "/predicates/0/expr/nodes/0", "expected a node object, found the number 17"},
    {"FieldTheOpDoesNotUse",
     "{\"op\": \"feature\", \"type\": \"number\", \"feature\": \"ourActive\"}",
     "{\"op\": \"feature\", \"type\": \"number\", \"feature\": \"ourActive\", \"a\": -1}",
     "/predicates/0/expr/nodes/0/a", "key `a` is not used by a `feature` node"},
    {"MissingOperand", "{\"op\": \"lt\", \"type\": \"boolean\", \"a\": 0, \"b\": 1}",
     "{\"op\": \"lt\", \"type\": \"boolean\", \"a\": 0}", "/predicates/0/expr/nodes/2/b",
     "required, but missing"},
    {"OperandAsString", "{\"op\": \"lt\", \"type\": \"boolean\", \"a\": 0, \"b\": 1}",
     "{\"op\": \"lt\", \"type\": \"boolean\", \"a\": \"0\", \"b\": 1}",
     "/predicates/0/expr/nodes/2/a", "expected an integer"},
    {"UnknownFeature", "\"feature\": \"ourActive\"", "\"feature\": \"ourPlayers\"",
     "/predicates/0/expr/nodes/0/feature", "unknown feature `ourPlayers` (expected one of half,"},
    {"UnknownValueType", "\"type\": \"possession\"", "\"type\": \"team\"",
     "/predicates/3/expr/nodes/0/type", "unknown value type `team`"},
    {"UnknownBehavior", "\"behavior\": \"keep_goal\"", "\"behavior\": \"goalie\"",
     "/roles/0/behavior", "unknown behavior `goalie` (expected one of keep_goal,"},
    {"BooleanConstantAsNumber", "\"value\": false", "\"value\": 0",
     "/predicates/7/expr/nodes/5/value", "expected true or false, found the number 0"},
    {"UnknownPossession", "\"value\": \"ours\"", "\"value\": \"mine\"",
     "/predicates/3/expr/nodes/1/value", "unknown possession `mine` (expected one of none, ours,"},
    {"NumberConstantAsString", "\"value\": 2.0", "\"value\": \"2\"",
     "/predicates/1/expr/nodes/1/value", "expected a number, found a string"},
    {"BandWithoutSlot", "\"band\": 0.2, \"slot\": 0}", "\"band\": 0.2}",
     "/predicates/4/expr/nodes/2/slot", "`band` and `slot` come together"},
    {"ZeroBand", "\"band\": 0.2, \"slot\": 0}", "\"band\": 0, \"slot\": 0}",
     "/predicates/4/expr/nodes/2/band", "a band is > 0"},
    {"BandOnAddition", "{\"op\": \"sub\", \"type\": \"number\", \"a\": 0, \"b\": 2}",
     "{\"op\": \"sub\", \"type\": \"number\", \"a\": 0, \"b\": 2, \"band\": 1}",
     "/roles/5/utility/nodes/3/band", "key `band` is not used by a `sub` node"},
    {"NegatedNotBoolean", "{\"predicate\": 4, \"negated\": true}",
     "{\"predicate\": 4, \"negated\": \"yes\"}", "/plays/1/applicable/0/1/negated",
     "expected true or false, found a string"},
    {"UnknownForm", "\"form\": \"order\"", "\"form\": \"sequence\"", "/plays/1/form",
     "unknown role form `sequence` (expected one of roles, order)"},
    {"RoleIndexAsString", "[1, 2, 4]", "[1, 2, \"4\"]", "/plays/0/roles_for_count/2/2",
     "expected an integer, found a string"},
    {"RegionMissingCorner", "{\"x0\": -1.0, \"y0\": -0.5, \"x1\": -0.7, \"y1\": 0.5}",
     "{\"x0\": -1.0, \"y0\": -0.5, \"x1\": -0.7}", "/roles/0/region/y1", "required, but missing"},
    {"StateSlotsNegative", "\"state_slots\": 1", "\"state_slots\": -1",
     "/predicates/4/expr/state_slots", "state_slots -1 out of range 0..3"},
    {"RootNotObject", "{\n  \"ir_version\"", "[\n  \"ir_version\"", "", "invalid JSON at line"},
    {"TrailingGarbage", "\"plays\": [", "\"plays\": [[[", "", "invalid JSON at line"},
    {"InvalidUtf8", "sample.play", "sample\xff.play", "", "invalid JSON at line"},
    {"UnknownSelection", "\"selection\": \"weighted\"", "\"selection\": \"random\"", "/selection",
     "unknown selection `random` (expected one of best, weighted)"},
    {"NoAdaptation", "\"adaptation\": {", "\"adaptation_\": {", "/adaptation",
     "required, but missing"},
    {"UnknownUpdateRule", "\"rule\": \"exp3\"", "\"rule\": \"exp4\"", "/adaptation/rule",
     "unknown update rule `exp4` (expected one of hedge, exp3, gradient)"},
    {"EnabledAsNumber", "\"enabled\": false", "\"enabled\": 0", "/adaptation/enabled",
     "expected true or false, found the number 0"},
    {"UnknownAdaptationKey", "\"rate\": 0.25,", "\"rate\": 0.25, \"decay\": 1,",
     "/adaptation/decay", "unknown key `decay`"},
    {"UnknownOutcomeKind", "\"kind\": \"goal_for\"", "\"kind\": \"goalFor\"",
     "/adaptation/outcomes/0/kind", "unknown outcome kind `goalFor` (expected one of goal_for,"},
    {"OutcomePredicateByName", "\"predicate\": 7, \"reward\"",
     "\"predicate\": \"ballNearOurGoal\", \"reward\"", "/adaptation/outcomes/6/predicate",
     "expected a predicate index or null, found a string"},
    {"OutcomeWithoutReward", ", \"reward\": 0.5}", "}", "/adaptation/outcomes/6/reward",
     "required, but missing"},
    {"DurationAsString", "\"duration\": 12.5", "\"duration\": \"12.5\"", "/plays/1/duration",
     "expected a number, found a string"},
    {"NoDuration", "\"duration\": 12.5,\n", "", "/plays/1/duration", "required, but missing"},
    {"KeyWithSlash", "\"source\": \"sample.play\",", "\"source\": \"sample.play\", \"a/b~\": 1,",
     "/a~1b~0", "unknown key `a/b~`"},
};

INSTANTIATE_TEST_SUITE_P(Cases, BadTextTest, ::testing::ValuesIn(kTextCases),
                         [](const auto& test) { return std::string(test.param.name); });

// --- Bad IR structure: each case breaks one rule of the in-memory sample. validate() must name
// the place, and the loader must reject the JSON the writer makes of it.

struct StructCase {
  const char* name;
  std::function<void(Playbook&)> mutate;
  const char* pointer;
  const char* message;
  // False for a fault the JSON form cannot carry: a field the node's op does not use (the writer
  // leaves it out), or a boolean constant other than 0 and 1 (written as true).
  bool survives_writing = true;
};

class BadStructureTest : public ::testing::TestWithParam<StructCase> {};

TEST_P(BadStructureTest, IsRejectedWithItsPlace) {
  const StructCase& c = GetParam();
  Playbook playbook = sample_playbook();
  c.mutate(playbook);
  const std::vector<IrError> errors = validate(playbook);
  EXPECT_TRUE(has_error(errors, c.pointer, c.message))
      << "expected " << c.pointer << ": …" << c.message << "…\ngot:\n"
      << errors_text(errors);
  const LoadResult loaded = load_ir(to_json_text(playbook));
  if (c.survives_writing) {
    EXPECT_FALSE(loaded.ok());
    EXPECT_FALSE(loaded.errors.empty());
  } else {
    EXPECT_TRUE(loaded.ok()) << errors_text(loaded.errors);  // the writer dropped the fault
  }
}

// A role whose utility is `if(self.x < 0 HYSTERESIS 1, 1, 0)`: hysteresis outside a predicate.
void add_hysteretic_utility(Playbook& playbook) {
  Tape t;
  const auto x = t.feature(Feature::SelfX);
  const auto zero = t.number(0);
  const auto behind = t.compare(Op::Lt, x, zero, 1);
  const auto one = t.number(1);
  t.op(Op::If, behind, one, zero);
  playbook.roles.push_back(Role{"Hesitant", Behavior::Roam, {}, t.done()});
}

Node& node(Playbook& playbook, std::size_t predicate, std::size_t index) {
  return playbook.predicates[predicate].expr.nodes[index];
}

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

const StructCase kStructCases[] = {
    {"OtherVersion", [](Playbook& p) { p.ir_version = 2; }, "/ir_version",
     "ir_version 2 is not supported (this build reads 3)"},
    {"UnknownSelectionValue", [](Playbook& p) { p.selection = static_cast<Selection>(5); },
     "/selection", "unknown selection"},
    {"WeightedUnderUtility", [](Playbook& p) { p.scheme = Scheme::UtilityBased; }, "/selection",
     "weighted selection needs the play-based scheme (`plays`), found `utility`"},
    {"AdaptationUnderGreedy",
     [](Playbook& p) {
       p.scheme = Scheme::Greedy;
       p.selection = Selection::Best;
       p.adaptation.enabled = true;
       p.plays[2].weight = 1;
     },
     "/adaptation/enabled", "adaptation needs the play-based scheme (`plays`), found `greedy`"},
    {"UnknownUpdateRuleValue", [](Playbook& p) { p.adaptation.rule = static_cast<UpdateRule>(9); },
     "/adaptation/rule", "unknown update rule"},
    {"RateZero", [](Playbook& p) { p.adaptation.rate = 0; }, "/adaptation/rate",
     "rate must be a number > 0 and <= 1, found 0"},
    {"RateAboveOne", [](Playbook& p) { p.adaptation.rate = 1.5; }, "/adaptation/rate",
     "rate must be a number > 0 and <= 1, found 1.5"},
    {"RateNaN", [](Playbook& p) { p.adaptation.rate = kNaN; }, "/adaptation/rate",
     "rate must be a number > 0 and <= 1"},
    {"MinWeightZero", [](Playbook& p) { p.adaptation.min_weight = 0; }, "/adaptation/min_weight",
     "bounds need 0 < min_weight < max_weight (finite), found 0 and 8"},
    {"BoundsReversed", [](Playbook& p) { p.adaptation.max_weight = 0.5; }, "/adaptation/min_weight",
     "found 0.5 and 0.5"},
    {"MaxWeightInfinite", [](Playbook& p) { p.adaptation.max_weight = kInf; },
     "/adaptation/min_weight", "bounds need 0 < min_weight < max_weight (finite)"},
    {"WeightOutsideBounds", [](Playbook& p) { p.adaptation.enabled = true; }, "/plays/2/weight",
     "weight 0 outside the adaptation's bounds 0.5..8"},
    {"TooManyAdaptivePlays",
     [](Playbook& p) {
       p.adaptation.enabled = true;
       p.plays[2].weight = 1;
       for (int i = 0; i < kMaxAdaptivePlays; ++i) {
         Play copy = p.plays[2];
         copy.name = "Copy" + std::to_string(i);
         p.plays.push_back(copy);
       }
     },
     "/plays", "19 plays; adaptation allows at most 16"},
    {"UnknownOutcomeKindValue",
     [](Playbook& p) { p.adaptation.outcomes[0].kind = static_cast<OutcomeKind>(40); },
     "/adaptation/outcomes/0/kind", "unknown outcome kind"},
    {"OutcomePredicateOutOfRange", [](Playbook& p) { p.adaptation.outcomes[6].predicate = 8; },
     "/adaptation/outcomes/6/predicate", "predicate index 8 out of range (8 predicates)"},
    {"OutcomePredicateMissing", [](Playbook& p) { p.adaptation.outcomes[6].predicate = -1; },
     "/adaptation/outcomes/6/predicate", "predicate index -1 out of range"},
    {"BuiltinOutcomeWithPredicate", [](Playbook& p) { p.adaptation.outcomes[0].predicate = 2; },
     "/adaptation/outcomes/0/predicate", "only a `predicate` outcome names a predicate",
     false},  // written as null
    {"RewardInfinite", [](Playbook& p) { p.adaptation.outcomes[1].reward = kInf; },
     "/adaptation/outcomes/1/reward", "reward must be a finite number"},
    {"OutcomeTwice", [](Playbook& p) { p.adaptation.outcomes.push_back(p.adaptation.outcomes[6]); },
     "/adaptation/outcomes/7", "outcome `predicate` of predicate 7 listed twice"},
    {"DurationNegative", [](Playbook& p) { p.plays[1].duration = -1; }, "/plays/1/duration",
     "duration must be a finite number >= 0, found -1"},
    {"DurationInfinite", [](Playbook& p) { p.plays[0].duration = kInf; }, "/plays/0/duration",
     "duration must be a finite number >= 0"},
    {"TeamSizeZero", [](Playbook& p) { p.team_size = 0; }, "/team_size",
     "team_size 0 out of range 1..11"},
    {"TeamSizeTwelve", [](Playbook& p) { p.team_size = 12; }, "/team_size",
     "team_size 12 out of range 1..11"},
    {"SourceWithFolder", [](Playbook& p) { p.source = "plays/sample.play"; }, "/source",
     "must be a file name without folders"},
    {"CommTimeoutZero", [](Playbook& p) { p.comm_timeout = 0; }, "/comm_timeout",
     "must be a finite number of seconds > 0, found 0"},
    {"CommTimeoutNaN", [](Playbook& p) { p.comm_timeout = kNaN; }, "/comm_timeout",
     "must be a finite number of seconds > 0"},
    {"FixedLeaderNegative", [](Playbook& p) { p.fixed_leader = -1; }, "/fixed_leader",
     "fixed_leader -1 out of range 0..team_size (4)"},
    {"FixedLeaderOutsideTheTeam", [](Playbook& p) { p.fixed_leader = 5; }, "/fixed_leader",
     "fixed_leader 5 out of range 0..team_size (4)"},
    {"GreedyHysteresisNegative", [](Playbook& p) { p.greedy_hysteresis = -1; },
     "/greedy_hysteresis", "must be a finite number >= 0, found -1"},
    {"UnknownScheme", [](Playbook& p) { p.scheme = static_cast<Scheme>(7); }, "/scheme",
     "unknown coordination scheme"},
    {"DefaultPlayOutOfRange", [](Playbook& p) { p.default_play = 3; }, "/default_play",
     "play index 3 out of range (3 plays)"},
    {"DefaultPlayNegative", [](Playbook& p) { p.default_play = -1; }, "/default_play",
     "play index -1 out of range (3 plays)"},
    {"NoPlays", [](Playbook& p) { p.plays.clear(); }, "/plays",
     "a playbook needs at least one play"},
    {"FixedRobotOutOfRange", [](Playbook& p) { p.fixed[0].robot = 5; }, "/fixed/0/robot",
     "robot 5 out of range 1..4 (team_size)"},
    {"FixedRobotZero", [](Playbook& p) { p.fixed[0].robot = 0; }, "/fixed/0/robot",
     "robot 0 out of range 1..4"},
    {"FixedRoleOutOfRange", [](Playbook& p) { p.fixed[0].role = 9; }, "/fixed/0/role",
     "role index 9 out of range (9 roles)"},
    {"FixedUnsorted",
     [](Playbook& p) {
       p.fixed = {Fixed{3, 0}, Fixed{2, 1}};
     },
     "/fixed/1/robot", "robot 2 listed after robot 3 (fixed is sorted by robot, each robot once)"},
    {"FixedTwice",
     [](Playbook& p) {
       p.fixed = {Fixed{2, 0}, Fixed{2, 1}};
     },
     "/fixed/1/robot", "robot 2 listed after robot 2"},
    {"ForbidFromOutOfRange", [](Playbook& p) { p.forbidden[0].from = 3; }, "/forbidden/0/from",
     "play index 3 out of range (3 plays)"},
    {"ForbidToNegative", [](Playbook& p) { p.forbidden[0].to = -2; }, "/forbidden/0/to",
     "play index -2 out of range (3 plays)"},
    {"ForbidUnsorted",
     [](Playbook& p) {
       p.forbidden = {Forbid{1, 2}, Forbid{0, 1}};
     },
     "/forbidden/1", "forbidden is sorted by (from, to), each pair once"},
    {"ForbidTwice",
     [](Playbook& p) {
       p.forbidden = {Forbid{0, 1}, Forbid{0, 1}};
     },
     "/forbidden/1", "each pair once"},
    {"DuplicatePredicateName", [](Playbook& p) { p.predicates[1].name = "fewerPlayers"; },
     "/predicates/1/name", "`fewerPlayers` already names predicate 0"},
    {"EmptyRoleName", [](Playbook& p) { p.roles[2].name.clear(); }, "/roles/2/name",
     "role name must not be empty"},
    {"DuplicatePlayName", [](Playbook& p) { p.plays[2].name = "Attack"; }, "/plays/2/name",
     "`Attack` already names play 1"},
    {"HoldNegative", [](Playbook& p) { p.predicates[3].hold = -0.5; }, "/predicates/3/hold",
     "hold must be a finite number >= 0, found -0.5"},
    {"HysteresisInfinite", [](Playbook& p) { p.predicates[4].hysteresis = kInf; },
     "/predicates/4/hysteresis", "hysteresis must be a finite number >= 0"},
    {"UnknownBehavior", [](Playbook& p) { p.roles[0].behavior = static_cast<Behavior>(99); },
     "/roles/0/behavior", "unknown behavior"},
    {"RegionEmpty", [](Playbook& p) { p.roles[1].region.x1 = -1; }, "/roles/1/region",
     "region needs x0 < x1, found x0 -1 and x1 -1"},
    {"RegionUpsideDown",
     [](Playbook& p) {
       p.roles[1].region = {-1, 0.5, 1, 0.5};
     },
     "/roles/1/region", "region needs y0 < y1"},
    {"RegionOffTheField", [](Playbook& p) { p.roles[1].region.x0 = -1.5; }, "/roles/1/region",
     "region coordinates must be finite numbers in -1..1, found -1.5"},
    {"WeightNaN", [](Playbook& p) { p.plays[0].weight = kNaN; }, "/plays/0/weight",
     "weight must be a finite number"},
    {"EmptyConjunction", [](Playbook& p) { p.plays[0].applicable[1].clear(); },
     "/plays/0/applicable/1", "an applicability conjunction needs at least one literal"},
    {"LiteralOutOfRange", [](Playbook& p) { p.plays[0].applicable[0][0].predicate = 8; },
     "/plays/0/applicable/0/0/predicate", "predicate index 8 out of range (8 predicates)"},
    {"UnknownForm", [](Playbook& p) { p.plays[0].form = static_cast<RoleForm>(5); },
     "/plays/0/form", "unknown role form"},
    {"RolesFormWithOrder",
     [](Playbook& p) {
       p.plays[0].order = {1, 2};
     },
     "/plays/0/order", "a play of form `roles` has no order"},
    {"OrderFormWithoutOrder", [](Playbook& p) { p.plays[1].order.clear(); }, "/plays/1/order",
     "a play of form `order` needs an order"},
    {"OrderRoleOutOfRange", [](Playbook& p) { p.plays[1].order[3] = 40; }, "/plays/1/order/3",
     "role index 40 out of range (9 roles)"},
    {"RoleIndexOutOfRange", [](Playbook& p) { p.plays[0].roles_for_count[1][0] = 17; },
     "/plays/0/roles_for_count/1/0", "role index 17 out of range (9 roles)"},
    {"RoleIndexNegative", [](Playbook& p) { p.plays[2].roles_for_count[2][1] = -1; },
     "/plays/2/roles_for_count/2/1", "role index -1 out of range (9 roles)"},
    {"RolesForCountTooShort", [](Playbook& p) { p.plays[2].roles_for_count.pop_back(); },
     "/plays/2/roles_for_count", "2 entries, expected 3 (team_size 4 minus 1 fixed robots)"},
    {"RolesForCountTooLong",
     [](Playbook& p) {
       p.plays[2].roles_for_count.push_back({1, 2, 3, 4});
     },
     "/plays/2/roles_for_count", "4 entries, expected 3"},
    {"RolesForCountWrongSize", [](Playbook& p) { p.plays[0].roles_for_count[1] = {1}; },
     "/plays/0/roles_for_count/1", "1 roles, expected 2 (entry k-1 lists the roles for k robots)"},
    {"RolesForCountNotOrderPrefix",
     [](Playbook& p) {
       p.plays[1].roles_for_count[2] = {7, 8, 4};
     },
     "/plays/1/roles_for_count/2", "must be the first 3 roles of the play's order (4 roles)"},
    {"OrderShorterThanTeam",
     [](Playbook& p) {
       p.plays[1].order = {7, 8};
     },
     "/plays/1/roles_for_count/2", "must be the first 3 roles of the play's order (2 roles)"},
    {"EmptyExpression", [](Playbook& p) { p.predicates[0].expr.nodes.clear(); },
     "/predicates/0/expr/nodes", "an expression needs at least one node"},
    {"EmptyUtility", [](Playbook& p) { p.roles[3].utility = Expr{}; }, "/roles/3/utility/nodes",
     "an expression needs at least one node"},
    {"OperandIsItself", [](Playbook& p) { node(p, 0, 2).a = 2; }, "/predicates/0/expr/nodes/2/a",
     "operand 2 must refer to an earlier node (this is node 2)"},
    {"OperandIsLater", [](Playbook& p) { node(p, 5, 2).b = 9; }, "/predicates/5/expr/nodes/2/b",
     "operand 9 must refer to an earlier node (this is node 2)"},
    {"OperandUnset", [](Playbook& p) { node(p, 0, 2).b = -1; }, "/predicates/0/expr/nodes/2/b",
     "operand -1 must refer to an earlier node"},
    {"OperandTheOpLacks", [](Playbook& p) { p.roles[5].utility.nodes[3].c = 0; },
     "/roles/5/utility/nodes/3/c", "`sub` has no operand `c` (it must be -1)", false},
    {"UnknownOp", [](Playbook& p) { node(p, 0, 2).op = static_cast<Op>(77); },
     "/predicates/0/expr/nodes/2/op", "unknown op"},
    {"UnknownValueType", [](Playbook& p) { node(p, 0, 2).type = static_cast<ValueType>(9); },
     "/predicates/0/expr/nodes/2/type", "unknown value type"},
    {"ValueOnAFeatureNode", [](Playbook& p) { node(p, 0, 0).constant = 3; },
     "/predicates/0/expr/nodes/0/value", "only a `constant` node has a value", false},
    {"FeatureOnAnOpNode", [](Playbook& p) { node(p, 0, 2).feature = Feature::BallX; },
     "/predicates/0/expr/nodes/2/feature", "only a `feature` node has a feature", false},
    {"IndexOnAnOpNode", [](Playbook& p) { node(p, 0, 2).index = 0; },
     "/predicates/0/expr/nodes/2/index", "only a `predicate` node has an index", false},
    {"OperandOfWrongType", [](Playbook& p) { p.roles[5].utility.nodes[3].op = Op::And; },
     "/roles/5/utility/nodes/3", "`and` needs a boolean as operand `a`, node 0 gives number"},
    {"ResultOfWrongType", [](Playbook& p) { node(p, 0, 2).type = ValueType::Number; },
     "/predicates/0/expr/nodes/2/type", "`lt` gives a boolean, not a number"},
    {"ExpressionTypeDisagrees", [](Playbook& p) { p.roles[4].utility.type = ValueType::Boolean; },
     "/roles/4/utility/type", "the expression's type is boolean but its last node gives number"},
    {"PredicateOfTypeNumber",
     [](Playbook& p) {
       Tape t;
       t.number(1);
       p.predicates[0].expr = t.done();
     },
     "/predicates/0/expr/type", "must be boolean, found number"},
    {"UtilityOfTypeBoolean",
     [](Playbook& p) {
       Tape t;
       t.boolean(true);
       p.roles[0].utility = t.done();
     },
     "/roles/0/utility/type", "must be number, found boolean"},
    {"ComparingPoints",
     [](Playbook& p) {
       Tape t;
       const auto ball = t.feature(Feature::Ball);
       const auto goal = t.feature(Feature::OurGoal);
       t.op(Op::Eq, ball, goal);
       p.predicates[7].expr = t.done();
     },
     "/predicates/7/expr/nodes/2", "`eq` compares numbers, booleans or possessions, not points"},
    {"ComparingPossessionWithNumber", [](Playbook& p) { node(p, 3, 1).type = ValueType::Number; },
     "/predicates/3/expr/nodes/2", "`eq` needs a possession as operand `b`, node 1 gives number"},
    {"IfBranchesDisagree",
     [](Playbook& p) {
       p.roles[8].utility.nodes[2].feature = Feature::BallX;
       p.roles[8].utility.nodes[2].type = ValueType::Number;
     },
     "/roles/8/utility/nodes/3", "`if` needs a point as operand `c`, node 2 gives number"},
    {"DistanceOfNumbers",
     [](Playbook& p) {
       p.roles[0].utility.nodes[1] = p.roles[0].utility.nodes[0];
       p.roles[0].utility.nodes[0].feature = Feature::BallX;
       p.roles[0].utility.nodes[0].type = ValueType::Number;
     },
     "/roles/0/utility/nodes/2", "`distance` needs a point as operand `a`, node 0 gives number"},
    {"PointConstant", [](Playbook& p) { node(p, 1, 1).type = ValueType::Point; },
     "/predicates/1/expr/nodes/1/type", "a constant cannot be a point"},
    {"NumberConstantInfinite", [](Playbook& p) { node(p, 1, 1).constant = kInf; },
     "/predicates/1/expr/nodes/1/value", "a number constant must be finite"},
    {"BooleanConstantTwo", [](Playbook& p) { node(p, 7, 5).constant = 2; },
     "/predicates/7/expr/nodes/5/value", "a boolean constant is 0 or 1, found 2", false},
    {"PossessionConstantThree", [](Playbook& p) { node(p, 3, 1).constant = 3; },
     "/predicates/3/expr/nodes/1/value", "a possession constant is 0 (none), 1 (ours) or 2"},
    {"UnknownFeature", [](Playbook& p) { node(p, 0, 0).feature = static_cast<Feature>(60); },
     "/predicates/0/expr/nodes/0/feature", "unknown feature"},
    {"FeatureOfWrongType", [](Playbook& p) { node(p, 3, 0).type = ValueType::Number; },
     "/predicates/3/expr/nodes/0/type", "`possession` is a possession, not a number"},
    {"RobotFeatureInPredicate", [](Playbook& p) { node(p, 4, 0).feature = Feature::SelfX; },
     "/predicates/4/expr/nodes/0/feature",
     "`self.x` describes a robot and is only allowed in a role's utility"},
    {"PredicateReadsItself", [](Playbook& p) { node(p, 6, 0).index = 6; },
     "/predicates/6/expr/nodes/0/index",
     "predicate index 6 must refer to an earlier predicate (this is predicate 6)"},
    {"PredicateReadsLaterOne", [](Playbook& p) { node(p, 6, 0).index = 7; },
     "/predicates/6/expr/nodes/0/index",
     "must refer to an earlier predicate (this is predicate 6)"},
    {"PredicateIndexNegative", [](Playbook& p) { node(p, 6, 0).index = -1; },
     "/predicates/6/expr/nodes/0/index", "predicate index -1 must refer to an earlier predicate"},
    {"UtilityPredicateOutOfRange", [](Playbook& p) { p.roles[8].utility.nodes[0].index = 8; },
     "/roles/8/utility/nodes/0/index", "predicate index 8 out of range (8 predicates)"},
    {"PredicateNodeNotBoolean", [](Playbook& p) { node(p, 6, 0).type = ValueType::Number; },
     "/predicates/6/expr/nodes/0/type", "`predicate` gives a boolean, not a number"},
    {"HysteresisInUtility", add_hysteretic_utility, "/roles/9/utility/nodes/2/band",
     "hysteresis is only allowed in a predicate's expression"},
    {"StateSlotsInUtility", add_hysteretic_utility, "/roles/9/utility/state_slots",
     "must be 0: hysteresis is only allowed in a predicate's expression"},
    {"BandNegative", [](Playbook& p) { node(p, 4, 2).band = -0.2; },
     "/predicates/4/expr/nodes/2/band", "band must be a finite number >= 0, found -0.2"},
    {"BandNaN", [](Playbook& p) { node(p, 4, 2).band = kNaN; }, "/predicates/4/expr/nodes/2/band",
     "band must be a finite number >= 0"},
    {"BandOnEquality", [](Playbook& p) { node(p, 1, 2).band = 0.5; },
     "/predicates/1/expr/nodes/2/band", "only lt, le, gt and ge take a band", false},
    {"SlotWithoutBand", [](Playbook& p) { node(p, 0, 2).slot = 0; },
     "/predicates/0/expr/nodes/2/slot", "a comparison without a band takes no slot", false},
    {"SlotOutOfRange", [](Playbook& p) { node(p, 4, 2).slot = 1; },
     "/predicates/4/expr/nodes/2/slot", "slot 1 out of range (1 state slots)"},
    {"SlotShared", [](Playbook& p) { node(p, 6, 12).slot = 0; }, "/predicates/6/expr/nodes/12/slot",
     "slot 0 is already used by an earlier node"},
    {"StateSlotsHuge", [](Playbook& p) { p.predicates[4].expr.state_slots = 1000000000; },
     "/predicates/4/expr/state_slots", "state_slots 1000000000 out of range 0..3"},
    {"StateSlotUnused", [](Playbook& p) { p.predicates[4].expr.state_slots = 2; },
     "/predicates/4/expr/state_slots", "slot 1 is used by no node (state_slots is 2)"},
};

INSTANTIATE_TEST_SUITE_P(Cases, BadStructureTest, ::testing::ValuesIn(kStructCases),
                         [](const auto& test) { return std::string(test.param.name); });

TEST(IrLoaderTest, ReportsManyErrorsAtOnce) {
  Playbook playbook = sample_playbook();
  playbook.team_size = 0;
  playbook.roles[0].region.x0 = 2;
  playbook.plays[1].weight = kNaN;
  const std::vector<IrError> errors = validate(playbook);
  EXPECT_TRUE(has_error(errors, "/team_size", "out of range"));
  EXPECT_TRUE(has_error(errors, "/roles/0/region", "region coordinates"));
  EXPECT_TRUE(has_error(errors, "/plays/1/weight", "finite"));
}

TEST(IrLoaderTest, StopsAfterTheErrorLimit) {
  Playbook playbook = sample_playbook();
  for (int i = 0; i < 500; ++i) {
    Role role = playbook.roles[0];
    role.name = "";  // one error each
    playbook.roles.push_back(role);
  }
  const std::vector<IrError> errors = validate(playbook);
  ASSERT_EQ(errors.size(), kMaxIrErrors + 1);
  EXPECT_EQ(errors.back().message, "too many errors; stopped after 100");

  std::string text = "{\"ir_version\": 3";
  for (int i = 0; i < 500; ++i) text += ", \"unknown" + std::to_string(i) + "\": 0";
  text += "}";
  const LoadResult result = load_ir(text);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(result.errors.size(), kMaxIrErrors + 1);
}

// --- Nothing crashes the loader, and whatever it accepts the evaluator can run.

// Runs everything the simulator would on a loaded playbook, with features in odd places.
void exercise(const Playbook& playbook) {
  PredicateEvaluator predicates(playbook);
  TeamFeatures team;
  team.field_length = 6;
  team.field_width = 4;
  RobotFeatures robot;
  for (int tick = 0; tick < 5; ++tick) {
    team.ball = {tick * 1.5 - 3, 2.0 - tick};
    team.our_active = tick;
    team.their_active = 4 - tick;
    team.possession = static_cast<PossessionValue>(tick % 3);
    predicates.update(team, tick * 0.4);
    for (const Play& play : playbook.plays) (void)predicates.applicable(play);
    for (const Role& role : playbook.roles) (void)predicates.utility(role, team, robot);
  }
}

TEST(IrLoaderTest, SurvivesGarbage) {
  const std::string nested_arrays = std::string(100000, '[') + std::string(100000, ']');
  std::string nested_objects;
  for (int i = 0; i < 20000; ++i) nested_objects += "{\"a\":";
  nested_objects += "1" + std::string(20000, '}');
  const std::string inputs[] = {"",
                                " ",
                                "{",
                                "}",
                                "[]",
                                "null",
                                "0",
                                "\"ir\"",
                                "{}",
                                "{\"ir_version\": 3}",
                                "{\"ir_version\": -1}",
                                "{\"ir_version\": 1.0}",
                                "{\"ir_version\": null}",
                                "{\"ir_version\": 1e999}",
                                "{\"ir_version\": 18446744073709551616}",
                                std::string("{\"ir_version\"\0: 1}", 17),
                                "\xef\xbb\xbf{}",
                                "{\"ir_version\": 3, \"plays\": [[[[[[[[[[[[[[[]]]]]]]]]]]]]]]}",
                                nested_arrays,
                                nested_objects,
                                sample_text() + "x",
                                sample_text() + sample_text()};
  for (const std::string& input : inputs) {
    const LoadResult result = load_ir(input);
    EXPECT_FALSE(result.ok()) << input.substr(0, 60);
    EXPECT_FALSE(result.errors.empty());
    EXPECT_LE(result.errors.size(), kMaxIrErrors + 1);
  }
}

TEST(IrLoaderTest, RejectsEveryTruncation) {
  const std::string& text = sample_text();
  // Without its final newline the text is still the whole document; any shorter prefix is not.
  // Every prefix of the header, then a spread over the rest (each load parses the whole prefix).
  for (std::size_t length = 0; length + 1 < text.size(); length += length < 200 ? 1 : 97) {
    EXPECT_FALSE(load_ir(std::string_view(text).substr(0, length)).ok()) << length;
  }
  EXPECT_TRUE(load_ir(std::string_view(text).substr(0, text.size() - 1)).ok());
}

TEST(IrLoaderTest, HugeArraysAreRejectedByCount) {
  Playbook playbook = sample_playbook();
  playbook.plays[0].roles_for_count[0].assign(200000, 1);
  const LoadResult result = load_ir(to_json_text(playbook));
  EXPECT_FALSE(result.ok());
  EXPECT_TRUE(has_error(result.errors, "/plays/0/roles_for_count/0", "200000 roles, expected 1"));
}

// Random edits of the sample's text, each replacing a few bytes by JSON's own characters: the
// loader must answer every one without crashing, and any playbook it accepts must run.
TEST(IrLoaderTest, SurvivesRandomEdits) {
  const std::string& original = sample_text();
  const std::string alphabet = "0123456789-+.eE,:[]{}\" ntruefalsx";
  std::mt19937 random(20240601);  // mt19937's sequence is fixed by the standard
  int accepted = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::string text = original;
    const int edits = 1 + static_cast<int>(random() % 3);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = random() % text.size();
      text[at] = alphabet[random() % alphabet.size()];
    }
    const LoadResult result = load_ir(text);
    ASSERT_EQ(result.ok(), result.errors.empty());
    if (!result.ok()) continue;
    ++accepted;
    exercise(*result.playbook);
    // Whatever loads writes back in the canonical form, which loads to the same.
    const std::string canonical = to_json_text(*result.playbook);
    const LoadResult again = load_ir(canonical);
    ASSERT_TRUE(again.ok()) << errors_text(again.errors);
    EXPECT_EQ(to_json_text(*again.playbook), canonical);
  }
  EXPECT_GT(accepted, 0);  // some edits (inside numbers, names) keep the playbook valid
}

TEST(IrLoaderTest, LoadsAFile) {
  const std::filesystem::path path =
      std::filesystem::path(HUDDLE_BINARY_DIR) / "ir_loader_test_sample.ir.json";
  std::ofstream(path, std::ios::binary) << sample_text();
  const LoadResult result = load_ir_file(path);
  ASSERT_TRUE(result.ok()) << errors_text(result.errors);
  EXPECT_EQ(to_json_text(*result.playbook), sample_text());
  std::filesystem::remove(path);
}

TEST(IrLoaderTest, NamesAFileItCannotRead) {
  const LoadResult missing = load_ir_file("no-such-folder/none.ir.json");
  ASSERT_EQ(missing.errors.size(), 1u);
  EXPECT_NE(missing.errors[0].message.find("cannot open `no-such-folder/none.ir.json`"),
            std::string::npos)
      << missing.errors[0].message;
  const LoadResult folder = load_ir_file(HUDDLE_SOURCE_DIR);
  ASSERT_EQ(folder.errors.size(), 1u);
  EXPECT_NE(folder.errors[0].message.find("is a folder"), std::string::npos);
}

}  // namespace
}  // namespace huddle::ir
