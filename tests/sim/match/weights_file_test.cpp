// The learnt-weights file (sim/match/weights_file.h) that carries ADAPT's learning from one match
// to the next: what it writes reads back the same, and every bad file says what is wrong.
#include "sim/match/weights_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tests/sim/match/match_test_support.h"

namespace huddle::sim::match {
namespace {

using testing_support::compile_play;

// plays/adaptation.play: Fortress, Hunt, Spread, WEIGHT 1 each, BOUNDS 0.2 3.
const ir::Playbook& adaptive() {
  static const std::shared_ptr<const ir::Playbook> playbook = compile_play("adaptation.play");
  return *playbook;
}

// The error of reading `text` for `playbook`, "" when it reads.
std::string error_of(const std::string& text, const ir::Playbook& playbook = adaptive()) {
  std::string error;
  const std::optional<LearntWeights> read = read_weights_file(text, playbook, error);
  EXPECT_EQ(read.has_value(), error.empty()) << error;
  return error;
}

TEST(WeightsFileTest, WhatIsWrittenReadsBackTheSame) {
  const ir::Playbook& playbook = adaptive();
  ASSERT_EQ(playbook.plays.size(), 3u);
  const LearntWeights learnt{{2 * std::exp(0.3), 0.2, 3}, 4};
  const std::string text = weights_file_text(playbook, learnt);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("\"huddle_weights\":1"), std::string::npos) << text;
  EXPECT_NE(text.find("\"matches\":4"), std::string::npos) << text;
  EXPECT_NE(text.find("\"Hunt\":"), std::string::npos) << text;
  std::string error;
  const std::optional<LearntWeights> read = read_weights_file(text, playbook, error);
  ASSERT_TRUE(read.has_value()) << error;
  EXPECT_EQ(read->matches, 4);
  EXPECT_EQ(read->weights, learnt.weights);  // exactly: a carried weight does not drift
}

TEST(WeightsFileTest, APlayTheFileDoesNotNameKeepsItsWeightLine) {
  std::string error;
  const std::optional<LearntWeights> read = read_weights_file(
      R"({"huddle_weights":1,"playbook":"adaptation.play","weights":{"Hunt":2.5}})", adaptive(),
      error);
  ASSERT_TRUE(read.has_value()) << error;
  EXPECT_EQ(read->weights, (std::vector<double>{1, 2.5, 1}));
  EXPECT_EQ(read->matches, 0);
}

TEST(WeightsFileTest, EachBadFileSaysWhatIsWrong) {
  const std::string head = R"({"huddle_weights":1,"matches":1,"weights":)";
  EXPECT_EQ(error_of(head + R"({"Sprint":1}})"),
            "`weights`: `Sprint` is not a play of adaptation.play");
  EXPECT_EQ(error_of(head + R"({"Hunt":"high"}})"), "`weights`: `Hunt` must be a number");
  EXPECT_EQ(error_of(head + R"({"Hunt":25}})"),
            "`weights`: `Hunt` 25 is outside the BOUNDS 0.2 3 of adaptation.play");
  EXPECT_EQ(error_of(head + R"({"Hunt":0.01}})"),
            "`weights`: `Hunt` 0.01 is outside the BOUNDS 0.2 3 of adaptation.play");
  EXPECT_EQ(error_of(head + "[1,2,3]}"), "`weights` must be an object of play names and weights");
  EXPECT_EQ(error_of(R"({"huddle_weights":2,"weights":{}})"),
            "not a weights file: `huddle_weights` must be 1");
  EXPECT_EQ(error_of(R"({"weights":{}})"), "not a weights file: `huddle_weights` must be 1");
  EXPECT_EQ(error_of("Fortress 1\nHunt 2\n"), "not a weights file: not a JSON object");
  EXPECT_EQ(error_of("[1, 2, 3]"), "not a weights file: not a JSON object");
  EXPECT_EQ(error_of(R"({"huddle_weights":1,"matches":-1,"weights":{}})"),
            "`matches` must be a whole number >= 0");
}

TEST(WeightsFileTest, APlaybookWithoutAdaptHasNoLearntWeights) {
  const std::shared_ptr<const ir::Playbook> fixed = compile_play("adaptation_fixed.play");
  ASSERT_TRUE(fixed);
  EXPECT_EQ(error_of(R"({"huddle_weights":1,"weights":{"Hunt":1}})", *fixed),
            "`adaptation_fixed.play` does not adapt (no ADAPT line): it has no learnt weights");
}

}  // namespace
}  // namespace huddle::sim::match
