// Weighted selection and adaptation in a real match: plays/adaptation.play against
// plays/opponent_rush.play (legged). The same seed gives the same log; the log's `outcome`
// events carry the weights the state records show; the coach's freeze, reset and set_weights
// keep to their rules; learnt weights to start from are checked; a playbook without ADAPT has
// no adaptation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/sim/coord/expected_weights.h"
#include "tests/sim/match/match_test_support.h"

namespace huddle::sim::match {
namespace {

using testing_support::compile_play;
using testing_support::events_of;
using testing_support::play_to_log;
using testing_support::read_log;
using testing_support::short_config;

constexpr double kRate = 0.3;  // eager_adaptation's ADAPT hedge RATE 0.3, adaptation.play's BOUNDS
constexpr double kMin = 0.2;
constexpr double kMax = 3;

// adaptation.play with two outcomes that happen every few seconds (the file's goals and 20 s
// timeouts are too rare for a short match to move its weights), learning by hedge, whose factor
// a log can check (gradient's depends on the draw's probabilities, which the log does not
// carry).
std::shared_ptr<const ir::Playbook> eager_adaptation() {
  const std::string path = std::string(HUDDLE_SOURCE_DIR) + "/plays/adaptation.play";
  std::string error;
  std::string text = diag::read_file(path, error).value_or("");
  const std::string line = "OUTCOME timeout 0\n";
  const std::size_t at = text.find(line);
  EXPECT_NE(at, std::string::npos) << "adaptation.play has no `" << line << "`";
  text.insert(at + line.size(), "OUTCOME theirHalf 0.5\nOUTCOME possessionLost -0.5\n");
  const std::string rule = "ADAPT gradient RATE 0.4";
  const std::size_t rule_at = text.find(rule);
  EXPECT_NE(rule_at, std::string::npos) << "adaptation.play has no `" << rule << "`";
  if (rule_at != std::string::npos) text.replace(rule_at, rule.size(), "ADAPT hedge RATE 0.3");
  diag::SourceManager sources;
  compiler::CompileOutput output = compiler::compile_text(sources, "adaptation.play", text);
  EXPECT_TRUE(output.playbook.has_value());
  return std::make_shared<const ir::Playbook>(std::move(*output.playbook));
}

MatchConfig adaptation_config(double half_seconds = 60) {
  return short_config("adaptation.play", "opponent_rush.play", half_seconds);
}

MatchConfig eager_config(double half_seconds = 15) {
  MatchConfig config = adaptation_config(half_seconds);
  config.teams[0].playbook = eager_adaptation();
  return config;
}

TEST(AdaptationMatchTest, TheSameSeedGivesTheSameLog) {
  const std::string first = play_to_log(adaptation_config());
  const std::string second = play_to_log(adaptation_config());
  EXPECT_EQ(first.size(), second.size());
  EXPECT_TRUE(first == second) << "two runs of the same adaptive match wrote different logs";
  EXPECT_NE(first.find("\"outcome\""), std::string::npos) << "no outcome in a 2 x 60 s match";
}

TEST(AdaptationMatchTest, OutcomesUpdateTheWeightsTheStateShows) {
  const MatchLog log = read_log(play_to_log(eager_config()));
  const auto outcomes = events_of<event::Outcome>(log);
  ASSERT_GE(outcomes.size(), 5u);
  std::vector<double> weights = {1, 1, 1};
  const std::vector<std::string>& plays = log.header.teams[0].plays;
  int moved = 0;
  for (const auto& outcome : outcomes) {
    ASSERT_EQ(outcome.team, 0) << "the away playbook has no OUTCOME lines";
    const auto play = static_cast<std::size_t>(std::find(plays.begin(), plays.end(), outcome.play) -
                                               plays.begin());
    ASSERT_LT(play, plays.size()) << outcome.play;
    const std::vector<double> expected = ::huddle::sim::testing::expected_update(
        weights, play, std::exp(kRate * outcome.reward), kMin, kMax);
    ASSERT_EQ(outcome.weights.size(), 3u);
    for (std::size_t p = 0; p < 3; ++p) {
      // The log writes weights to four decimals, and the next update starts from those.
      EXPECT_NEAR(outcome.weights[p], expected[p], 2e-4 + 1e-4 * expected[p])
          << outcome.outcome << " at " << outcome.time << " s, play " << p;
    }
    if (outcome.reward != 0) ++moved;
    weights = outcome.weights;
  }
  EXPECT_GE(moved, 3);
  // Every state record after the first (see StartsFromTheWeightLinesBeforeTheFirstFrame) shows
  // the weights of the last outcome before it. A state record is taken at the end of a tick and
  // stamped with the time the next tick starts at, so an outcome of that next tick, stamped
  // with the same time, comes after it.
  ASSERT_GE(log.states.size(), 2u);
  for (const StateRecord& state : log.states) {
    ASSERT_TRUE(state.teams[0].adaptation.has_value()) << state.time;
    EXPECT_FALSE(state.teams[1].adaptation.has_value()) << state.time;
    if (state.time == 0) continue;
    std::vector<double> before = {1, 1, 1};
    for (const auto& outcome : outcomes) {
      if (outcome.time < state.time - 1e-9) before = outcome.weights;
    }
    EXPECT_EQ(state.teams[0].adaptation->weights, before) << "state at " << state.time << " s";
  }
}

// Plays `match` on for `seconds` of match time.
void play_for(Match& match, double seconds) {
  const double until = match.time() + seconds;
  while (match.time() < until - 1e-9 && !match.finished()) match.tick();
}

TEST(AdaptationMatchTest, TheCoachFreezesAndResetsInATimeoutOnly) {
  Match match(eager_config(30));
  play_for(match, 10);
  const std::vector<double> learnt = match.team_weights(0);
  ASSERT_NE(learnt, (std::vector<double>{1, 1, 1})) << "nothing learnt in 10 s";
  // In play: refused.
  CoachResult freeze = match.freeze_weights(0, true);
  EXPECT_FALSE(freeze.accepted);
  EXPECT_EQ(freeze.refusal, CoachRefusal::NotAllowed);
  CoachResult reset = match.reset_weights(0);
  EXPECT_FALSE(reset.accepted);
  EXPECT_EQ(reset.refusal, CoachRefusal::NotAllowed);
  // In a timeout: accepted.
  ASSERT_TRUE(match.request_timeout(0).accepted);
  match.tick();
  const std::vector<PlayWeight> too_heavy = {{"Hunt", 50}};
  CoachResult outside = match.set_weights(0, too_heavy);
  EXPECT_FALSE(outside.accepted);
  EXPECT_EQ(outside.refusal, CoachRefusal::BadValue);
  EXPECT_EQ(outside.reason, "every weight must lie within the BOUNDS 0.2 3");
  EXPECT_TRUE(match.freeze_weights(0, true).accepted);
  EXPECT_TRUE(match.resume(0).accepted);
  const std::vector<double> frozen = match.team_weights(0);
  // Play on until outcomes that would move the weights have happened.
  int would_move = 0;
  while (would_move < 2 && match.time() < 50 && !match.finished()) {
    match.tick();
    for (const EventRecord& record : match.recent_events()) {
      const event::Outcome* outcome = record.as<event::Outcome>();
      if (outcome == nullptr || outcome->team != 0 || outcome->reward == 0) continue;
      ++would_move;
      for (std::size_t p = 0; p < frozen.size(); ++p) {
        EXPECT_NEAR(outcome->weights[p], frozen[p], 1e-4) << "at " << record.time << " s";
      }
    }
  }
  ASSERT_EQ(would_move, 2) << "too few outcomes to tell";
  EXPECT_EQ(match.team_weights(0), frozen) << "frozen weights moved";
  ASSERT_TRUE(match.state().teams[0].adaptation.has_value());
  EXPECT_TRUE(match.state().teams[0].adaptation->frozen);
  // A timeout again (the team's own is used: the away coach's) for the reset.
  ASSERT_TRUE(match.request_timeout(1).accepted);
  match.tick();
  EXPECT_TRUE(match.reset_weights(0).accepted);
  play_for(match, 0.1);  // the robots' next reports
  EXPECT_EQ(match.team_weights(0), (std::vector<double>{1, 1, 1}));
}

TEST(AdaptationMatchTest, LearntWeightsToStartFromAreChecked) {
  const auto problems_with = [](int team, std::vector<double> weights) {
    MatchConfig config = adaptation_config(5);
    config.teams[static_cast<std::size_t>(team)].start_weights = std::move(weights);
    std::string all;
    for (const std::string& problem : match_config_problems(config)) all += problem + "\n";
    if (!all.empty()) {
      EXPECT_THROW(Match{std::move(config)}, std::invalid_argument);
    }
    return all;
  };
  EXPECT_EQ(problems_with(0, {2, 0.5, 1}), "");
  EXPECT_NE(problems_with(0, {1, 1, 25}).find("`Spread` 25 is outside the BOUNDS 0.2 3"),
            std::string::npos);
  EXPECT_NE(problems_with(0, {1, 1}).find("2 weights for 3 plays"), std::string::npos);
  EXPECT_NE(problems_with(1, {1, 1, 1}).find("has no ADAPT"), std::string::npos);

  MatchConfig config = adaptation_config(5);
  config.teams[0].start_weights = std::vector<double>{2, 0.5, 1};
  Match match(std::move(config));
  play_for(match, 0.1);
  EXPECT_EQ(match.team_weights(0), (std::vector<double>{2, 0.5, 1}));
}

// Before the robots' first decision the state and team_weights already show the weights the
// team starts from (an agent reports its weights from its construction on).
TEST(AdaptationMatchTest, StartsFromTheWeightLinesBeforeTheFirstFrame) {
  MatchConfig config = adaptation_config(5);
  config.teams[0].start_weights = std::vector<double>{2, 0.5, 1};
  Match match(std::move(config));
  EXPECT_EQ(match.team_weights(0), (std::vector<double>{2, 0.5, 1}));
  match.tick();
  EXPECT_EQ(match.team_weights(0), (std::vector<double>{2, 0.5, 1}));
  ASSERT_TRUE(match.state().teams[0].adaptation.has_value());
  EXPECT_EQ(match.state().teams[0].adaptation->weights, (std::vector<double>{2, 0.5, 1}));
}

TEST(AdaptationMatchTest, APlaybookWithoutAdaptHasNoAdaptation) {
  const MatchLog log =
      read_log(play_to_log(short_config("adaptation_fixed.play", "opponent_rush.play", 10)));
  EXPECT_TRUE(events_of<event::Outcome>(log).empty());
  ASSERT_FALSE(log.states.empty());
  for (const StateRecord& state : log.states) {
    EXPECT_FALSE(state.teams[0].adaptation.has_value()) << state.time;
    EXPECT_FALSE(state.teams[1].adaptation.has_value()) << state.time;
  }
}

}  // namespace
}  // namespace huddle::sim::match
