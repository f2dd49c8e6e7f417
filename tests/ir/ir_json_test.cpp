#include "ir/ir_json.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <string>

#include "ir/features.h"
#include "ir/ir_loader.h"
#include "ir/names.h"
#include "tests/golden_file.h"
#include "tests/ir/sample_ir.h"

namespace huddle::ir {
namespace {

using testing::sample_playbook;
using testing::Tape;

std::string errors_text(const LoadResult& result) {
  std::string text;
  for (const IrError& error : result.errors) text += error.to_string() + "\n";
  return text;
}

Playbook load_ok(const std::string& text) {
  LoadResult result = load_ir(text);
  EXPECT_TRUE(result.ok()) << errors_text(result);
  return result.ok() ? *result.playbook : Playbook{};
}

class RoundTripTest : public ::testing::TestWithParam<Scheme> {};

TEST_P(RoundTripTest, WriteLoadWriteIsByteIdentical) {
  const Playbook original = sample_playbook(GetParam());
  ASSERT_TRUE(validate(original).empty());
  const std::string text = to_json_text(original);
  const Playbook loaded = load_ok(text);
  EXPECT_EQ(to_json_text(loaded), text);
  EXPECT_EQ(loaded.scheme, GetParam());
}

INSTANTIATE_TEST_SUITE_P(EveryScheme, RoundTripTest,
                         ::testing::Values(Scheme::PlayBased, Scheme::UtilityBased, Scheme::Greedy),
                         [](const auto& test) { return std::string(name(test.param)) + "Scheme"; });

// The sample is only worth round-tripping if it has every op, feature and behavior in it.
TEST(IrJsonTest, SampleCoversEveryOpFeatureAndBehavior) {
  const Playbook playbook = sample_playbook();
  std::set<Op> ops;
  std::set<Feature> features;
  std::set<ValueType> constants;
  std::set<Op> banded;
  auto scan = [&](const Expr& expr) {
    for (const Node& node : expr.nodes) {
      ops.insert(node.op);
      if (node.op == Op::Feature) features.insert(node.feature);
      if (node.op == Op::Constant) constants.insert(node.type);
      if (node.band > 0) banded.insert(node.op);
    }
  };
  for (const Predicate& predicate : playbook.predicates) scan(predicate.expr);
  std::set<Behavior> behaviors;
  for (const Role& role : playbook.roles) {
    scan(role.utility);
    behaviors.insert(role.behavior);
  }
  EXPECT_EQ(ops.size(), all_ops().size());
  EXPECT_EQ(features.size(), all_features().size());
  EXPECT_EQ(behaviors.size(), all_behaviors().size());
  EXPECT_EQ(constants,
            (std::set<ValueType>{ValueType::Number, ValueType::Boolean, ValueType::Possession}));
  EXPECT_EQ(banded, (std::set<Op>{Op::Lt, Op::Gt, Op::Ge}));
  std::set<OutcomeKind> outcomes;
  for (const Outcome& outcome : playbook.adaptation.outcomes) outcomes.insert(outcome.kind);
  EXPECT_EQ(outcomes.size(), all_outcomes().size());
}

TEST(IrJsonTest, LoadGivesBackTheSameStructs) {
  const Playbook original = sample_playbook();
  const Playbook loaded = load_ok(to_json_text(original));
  EXPECT_EQ(loaded.source, "sample.play");
  EXPECT_EQ(loaded.team_size, 4);
  EXPECT_EQ(loaded.default_play, 2);
  EXPECT_EQ(loaded.comm_timeout, 1.5);
  EXPECT_EQ(loaded.fixed_leader, 3);
  EXPECT_EQ(loaded.greedy_hysteresis, 0.25);
  ASSERT_EQ(loaded.fixed.size(), 1u);
  EXPECT_EQ(loaded.fixed[0].role, 0);
  ASSERT_EQ(loaded.forbidden.size(), 1u);
  EXPECT_EQ(loaded.forbidden[0].to, 1);
  ASSERT_EQ(loaded.predicates.size(), original.predicates.size());
  for (std::size_t i = 0; i < original.predicates.size(); ++i) {
    const Predicate& a = original.predicates[i];
    const Predicate& b = loaded.predicates[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.hold, b.hold);
    EXPECT_EQ(a.hysteresis, b.hysteresis);
    EXPECT_EQ(a.expr.type, b.expr.type);
    EXPECT_EQ(a.expr.state_slots, b.expr.state_slots);
    ASSERT_EQ(a.expr.nodes.size(), b.expr.nodes.size());
    for (std::size_t k = 0; k < a.expr.nodes.size(); ++k) {
      const Node& x = a.expr.nodes[k];
      const Node& y = b.expr.nodes[k];
      EXPECT_EQ(x.op, y.op);
      EXPECT_EQ(x.type, y.type);
      EXPECT_EQ(x.constant, y.constant);
      EXPECT_EQ(x.feature, y.feature);
      EXPECT_EQ(x.index, y.index);
      EXPECT_EQ(x.a, y.a);
      EXPECT_EQ(x.b, y.b);
      EXPECT_EQ(x.c, y.c);
      EXPECT_EQ(x.band, y.band);
      EXPECT_EQ(x.slot, y.slot);
    }
  }
  ASSERT_EQ(loaded.roles.size(), original.roles.size());
  EXPECT_EQ(loaded.roles[0].region.x1, -0.7);
  EXPECT_EQ(loaded.roles[8].behavior, Behavior::Advance);
  ASSERT_EQ(loaded.plays.size(), 3u);
  EXPECT_EQ(loaded.plays[1].form, RoleForm::Order);
  EXPECT_EQ(loaded.plays[1].order, (std::vector<std::int32_t>{7, 8, 3, 6}));
  EXPECT_TRUE(loaded.plays[1].applicable[0][1].negated);
  EXPECT_EQ(loaded.plays[0].roles_for_count, original.plays[0].roles_for_count);
  EXPECT_EQ(loaded.plays[1].duration, 12.5);
  EXPECT_EQ(loaded.plays[0].duration, 0);
  EXPECT_EQ(loaded.selection, Selection::Weighted);
  const Adaptation& adaptation = loaded.adaptation;
  EXPECT_FALSE(adaptation.enabled);
  EXPECT_EQ(adaptation.rule, UpdateRule::Exp3);
  EXPECT_EQ(adaptation.rate, 0.25);
  EXPECT_EQ(adaptation.min_weight, 0.5);
  EXPECT_EQ(adaptation.max_weight, 8);
  ASSERT_EQ(adaptation.outcomes.size(), original.adaptation.outcomes.size());
  for (std::size_t i = 0; i < adaptation.outcomes.size(); ++i) {
    EXPECT_EQ(adaptation.outcomes[i].kind, original.adaptation.outcomes[i].kind);
    EXPECT_EQ(adaptation.outcomes[i].predicate, original.adaptation.outcomes[i].predicate);
    EXPECT_EQ(adaptation.outcomes[i].reward, original.adaptation.outcomes[i].reward);
  }
}

// Outcomes are written by kind name, a predicate outcome with its predicate's index and the
// others with null; the adaptation object is there even when ADAPT was not given.
TEST(IrJsonTest, AdaptationIsWrittenWhole) {
  const std::string text = to_json_text(sample_playbook());
  EXPECT_NE(text.find("\"selection\": \"weighted\",\n  \"adaptation\": {\n    \"enabled\": false,\n"
                      "    \"rule\": \"exp3\",\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("{\"kind\": \"goal_for\", \"predicate\": null, \"reward\": 1.0}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"kind\": \"predicate\", \"predicate\": 7, \"reward\": 0.5}"),
            std::string::npos);
  EXPECT_NE(text.find("\"weight\": 2.5,\n      \"duration\": 12.5,"), std::string::npos);
  const std::string plain = to_json_text(Playbook{});
  EXPECT_NE(plain.find("\"selection\": \"best\""), std::string::npos);
  EXPECT_NE(plain.find("\"enabled\": false"), std::string::npos);
  EXPECT_NE(plain.find("\"outcomes\": []"), std::string::npos);
}

TEST(IrJsonTest, OutputIsDeterministic) {
  const std::string first = to_json_text(sample_playbook());
  EXPECT_EQ(to_json_text(sample_playbook()), first);
  const Playbook copy = sample_playbook();
  EXPECT_EQ(to_json_text(copy), first);
}

// The golden file is the documented example of the format: a change to it is a change of the
// IR's JSON form, to be made on purpose (UPDATE_IR_JSON_GOLDEN=1) and with docs/ir.md in the same
// commit.
TEST(IrJsonTest, MatchesTheGoldenFile) {
  golden::expect_matches("tests/ir/testdata/sample.ir.json", to_json_text(sample_playbook()),
                         "UPDATE_IR_JSON_GOLDEN");
}

// docs/ir.md's example is an IR in canonical form: it loads, and writes back byte for byte.
TEST(IrJsonTest, TheDocumentedExampleIsCanonical) {
  const std::string doc = testing::read_source_file("docs/ir.md");
  const std::string fence = "```json\n";
  const std::size_t begin = doc.find(fence);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + fence.size());
  ASSERT_NE(end, std::string::npos);
  const std::string example = doc.substr(begin + fence.size(), end - begin - fence.size());
  const Playbook loaded = load_ok(example);
  EXPECT_EQ(to_json_text(loaded), example);
  EXPECT_EQ(loaded.plays.size(), 2u);
}

TEST(IrJsonTest, LayoutIsPrettyWithIrVersionFirst) {
  const std::string text = to_json_text(sample_playbook());
  EXPECT_EQ(text.rfind("{\n  \"ir_version\": 3,\n  \"source\": \"sample.play\",\n", 0), 0u);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(text.substr(text.size() - 2), "}\n");
  EXPECT_EQ(text.find('\t'), std::string::npos);
  // A node, a region and a literal are one line each.
  EXPECT_NE(
      text.find(
          "          {\"op\": \"feature\", \"type\": \"number\", \"feature\": \"ourActive\"},\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("\"region\": {\"x0\": -1.0, \"y0\": -0.5, \"x1\": -0.7, \"y1\": 0.5},"),
            std::string::npos);
  EXPECT_NE(text.find("{\"predicate\": 4, \"negated\": true}"), std::string::npos);
  EXPECT_NE(text.find("\"order\": [],"), std::string::npos);
  EXPECT_NE(text.find("\"order\": [7, 8, 3, 6],"), std::string::npos);
}

TEST(IrJsonTest, EnumerationsAreSpelledByName) {
  const std::string text = to_json_text(sample_playbook(Scheme::UtilityBased));
  for (const char* expected :
       {"\"scheme\": \"utility\"", "\"behavior\": \"keep_goal\"", "\"behavior\": \"advance\"",
        "\"feature\": \"ball.x\"", "\"feature\": \"self.holdsRole\"", "\"feature\": \"timeToBall\"",
        "\"feature\": \"ourGoal\"", "\"op\": \"lt\"", "\"op\": \"point\"", "\"op\": \"if\"",
        "\"form\": \"order\"", "\"type\": \"possession\""}) {
    EXPECT_NE(text.find(expected), std::string::npos) << expected;
  }
  EXPECT_NE(to_json_text(sample_playbook(Scheme::PlayBased)).find("\"scheme\": \"plays\""),
            std::string::npos);
  EXPECT_NE(to_json_text(sample_playbook(Scheme::Greedy)).find("\"scheme\": \"greedy\""),
            std::string::npos);
}

TEST(IrJsonTest, NodesCarryOnlyTheFieldsTheirOpUses) {
  Playbook playbook = sample_playbook();
  Tape t;
  const auto x = t.feature(Feature::BallX);
  const auto sum = t.op(Op::Add, x, t.number(1));
  t.compare(Op::Le, sum, t.number(2));
  playbook.predicates.push_back(Predicate{"plain", t.done(), 0, 0});
  const std::string text = to_json_text(playbook);
  EXPECT_NE(text.find("{\"op\": \"feature\", \"type\": \"number\", \"feature\": \"ball.x\"}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"op\": \"constant\", \"type\": \"number\", \"value\": 1.0}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"op\": \"add\", \"type\": \"number\", \"a\": 0, \"b\": 1}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"op\": \"le\", \"type\": \"boolean\", \"a\": 2, \"b\": 3}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"op\": \"lt\", \"type\": \"boolean\", \"a\": 0, \"b\": 1, \"band\": 0.2, "
                      "\"slot\": 0}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"op\": \"predicate\", \"type\": \"boolean\", \"index\": 4}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"op\": \"clamp\", \"type\": \"number\", \"a\": 1, \"b\": 2, \"c\": 3}"),
            std::string::npos);
}

TEST(IrJsonTest, BooleanAndPossessionConstantsAreWrittenAsSuch) {
  const std::string text = to_json_text(sample_playbook());
  EXPECT_NE(text.find("{\"op\": \"constant\", \"type\": \"possession\", \"value\": \"ours\"}"),
            std::string::npos);
  EXPECT_NE(text.find("{\"op\": \"constant\", \"type\": \"boolean\", \"value\": false}"),
            std::string::npos);
}

TEST(IrJsonTest, NumbersRoundTripBitForBit) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           -2.0 / 3.0,
                           1e-300,
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::lowest(),
                           -0.0,
                           123456789.123456789,
                           0.30000000000000004,
                           9007199254740993.0,
                           6.02214076e23};
  for (double value : values) {
    Playbook playbook = sample_playbook();
    playbook.plays[0].weight = value;
    playbook.predicates[4].expr.nodes[1].constant = value;
    const std::string text = to_json_text(playbook);
    const Playbook loaded = load_ok(text);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(loaded.plays[0].weight),
              std::bit_cast<std::uint64_t>(value))
        << value;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(loaded.predicates[4].expr.nodes[1].constant),
              std::bit_cast<std::uint64_t>(value))
        << value;
    EXPECT_EQ(to_json_text(loaded), text);
  }
}

TEST(IrJsonTest, NamesAreEscaped) {
  Playbook playbook = sample_playbook();
  playbook.roles[0].name = "quote\"back\\slash\ttab";
  const std::string text = to_json_text(playbook);
  EXPECT_NE(text.find(R"("name": "quote\"back\\slash\ttab")"), std::string::npos);
  EXPECT_EQ(load_ok(text).roles[0].name, playbook.roles[0].name);
}

TEST(IrJsonTest, WritingAnInvalidPlaybookDoesNotThrow) {
  Playbook playbook = sample_playbook();
  playbook.source = "\xff\xfe";  // not UTF-8
  playbook.roles[0].behavior = static_cast<Behavior>(99);
  playbook.predicates[0].expr.nodes[0].op = static_cast<Op>(99);
  playbook.predicates[3].expr.nodes[1].constant = 7.5;  // no such possession
  playbook.comm_timeout = std::numeric_limits<double>::quiet_NaN();
  std::string text;
  EXPECT_NO_THROW(text = to_json_text(playbook));
  EXPECT_NE(text.find("\"behavior\": \"?\""), std::string::npos);
  EXPECT_FALSE(load_ir(text).ok());
}

}  // namespace
}  // namespace huddle::ir
