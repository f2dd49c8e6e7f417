// Weighted selection and adaptation at the coordination level (docs/language.md, "Weighted
// selection and adaptation"): PlayWeights' update rules and bounds, PlaySelector::draw's shares
// and candidates, OutcomeWatch's edges, and play-based coordinators of a compiled adaptive
// playbook stepped by hand: the leader learns and broadcasts, followers adopt, a new leader
// continues, draws are seeded.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "compiler/compile.h"
#include "ir/eval.h"
#include "ir/ir.h"
#include "sim/coord/outcome_watch.h"
#include "sim/coord/play_selector.h"
#include "sim/coord/play_weights.h"
#include "tests/sim/coord/coord_test_support.h"
#include "tests/sim/coord/expected_weights.h"

namespace huddle::sim::coord {
namespace {

using testing::PlaybookBuilder;
using testing::TeamHarness;

// --- PlayWeights ---------------------------------------------------------------------------

// Three plays of WEIGHT 1, 2, 4, A the default.
ir::Playbook three_plays() {
  PlaybookBuilder b(1, ir::Scheme::PlayBased);
  b.role("R", testing::minus(ir::Feature::TimeToBall))
      .play_roles("A", 1, {}, {{"R"}})
      .play_roles("B", 2, {}, {{"R"}})
      .play_roles("C", 4, {}, {{"R"}})
      .default_play("A");
  return b.build();
}

// ADAPT `rule` RATE `rate` BOUNDS 0.5 5.
ir::Adaptation adapt(ir::UpdateRule rule, double rate) {
  ir::Adaptation adaptation;
  adaptation.enabled = true;
  adaptation.rule = rule;
  adaptation.rate = rate;
  adaptation.min_weight = 0.5;
  adaptation.max_weight = 5;
  return adaptation;
}

TEST(PlayWeightsTest, StartsFromTheWeightLines) {
  const PlayWeights weights(three_plays());
  EXPECT_EQ(std::vector<double>(weights.values().begin(), weights.values().end()),
            (std::vector<double>{1, 2, 4}));
  EXPECT_EQ(weights.version(), 0u);
  EXPECT_FALSE(weights.frozen());
}

void expect_weights(const PlayWeights& weights, const std::vector<double>& expected) {
  ASSERT_EQ(weights.values().size(), expected.size());
  for (std::size_t p = 0; p < expected.size(); ++p) {
    EXPECT_NEAR(weights.values()[p], expected[p], 1e-12) << "play " << p;
  }
}

// The probabilities of a draw among the three plays; `kNotDrawn` for a play that was not.
const std::vector<double> kDrawn = {0.25, 0.25, 0.5};
const std::vector<double> kNotDrawn;

TEST(PlayWeightsTest, HedgeMultipliesByExpOfRateTimesRewardAndKeepsTheSum) {
  PlayWeights weights(three_plays());
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Hedge, 0.3), 1, 1, kDrawn));
  // Hedge ignores the probability the play was drawn with. The sum, 7, stays.
  const double up = 2 * std::exp(0.3);
  const std::vector<double> once = {7 / (5 + up), 7 * up / (5 + up), 28 / (5 + up)};
  expect_weights(weights, once);
  EXPECT_DOUBLE_EQ(weights.values()[0] + weights.values()[1] + weights.values()[2], 7);
  // The played one gained against the others; their ratio to each other is unchanged.
  EXPECT_GT(weights.values()[1] / weights.values()[0], 2);
  EXPECT_DOUBLE_EQ(weights.values()[2] / weights.values()[0], 4);
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Hedge, 0.3), 1, -0.5, kNotDrawn));
  expect_weights(weights,
                 ::huddle::sim::testing::expected_update(once, 1, std::exp(-0.15), 0.5, 5));
  EXPECT_EQ(weights.version(), 2u);
}

TEST(PlayWeightsTest, Exp3DividesTheExponentByTheDrawsProbability) {
  PlayWeights weights(three_plays());
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Exp3, 0.2), 0, 1, kDrawn));
  const std::vector<double> once =
      ::huddle::sim::testing::expected_update({1, 2, 4}, 0, std::exp(0.8), 0.5, 5);
  expect_weights(weights, once);
  // A play not drawn (probability 1) learns as under hedge.
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Exp3, 0.2), 1, -1, kNotDrawn));
  expect_weights(weights, ::huddle::sim::testing::expected_update(once, 1, std::exp(-0.2), 0.5, 5));
}

TEST(PlayWeightsTest, GradientMovesEveryCandidateByItsScoreAndNothingWhenNotDrawn) {
  PlayWeights weights(three_plays());
  // Play 2, drawn with 0.5, scores: it gains e^(0.2 * 0.5), the others lose e^(-0.2 * 0.25).
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Gradient, 0.2), 2, 1, kDrawn));
  const std::vector<double> once = ::huddle::sim::testing::expected_update(
      {1, 2, 4}, {std::exp(-0.05), std::exp(-0.05), std::exp(0.1)}, 0.5, 5);
  expect_weights(weights, once);
  // A goal against while play 0 runs, play 1 no candidate of the draw: it keeps its share
  // beside play 2, and play 0 loses to both.
  const std::vector<double> without_1 = {0.4, 0, 0.6};
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Gradient, 0.2), 0, -1, without_1));
  const std::vector<double> twice =
      ::huddle::sim::testing::expected_update(once, {std::exp(-0.12), 1, std::exp(0.12)}, 0.5, 5);
  expect_weights(weights, twice);
  EXPECT_NEAR(weights.values()[2] / weights.values()[1], once[2] / once[1] * std::exp(0.12), 1e-12);
  // A play that was not drawn teaches nothing; the version still counts the update.
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Gradient, 0.2), 1, 1, kNotDrawn));
  expect_weights(weights, twice);
  EXPECT_EQ(weights.version(), 3u);
}

// A weight the update takes past a bound is held at it, and the others make up the sum: the
// lower bound stays a share of the sum, however many updates hold a play at it.
TEST(PlayWeightsTest, UpdatesAreClampedToTheBoundsAndTheOthersKeepTheSum) {
  PlayWeights weights(three_plays());
  const std::vector<double> rare = {0.01, 0.01, 0.98};
  weights.update(adapt(ir::UpdateRule::Hedge, 3), 2, 1, kNotDrawn);  // 4e^3 of 7: above 5
  expect_weights(weights, {2.0 / 3, 4.0 / 3, 5});                    // 1 : 2 share what 5 leaves
  weights.update(adapt(ir::UpdateRule::Exp3, 1), 1, -1, rare);       // e^-100: below 0.5
  expect_weights(weights, {1.5, 0.5, 5});
  for (int i = 0; i < 50; ++i) weights.update(adapt(ir::UpdateRule::Exp3, 1), 1, -1, rare);
  expect_weights(weights, {1.5, 0.5, 5});
  EXPECT_EQ(weights.version(), 52u);
}

TEST(PlayWeightsTest, FrozenOrNotEnabledChangesNothing) {
  PlayWeights weights(three_plays());
  weights.freeze(true);
  EXPECT_FALSE(weights.update(adapt(ir::UpdateRule::Hedge, 0.3), 1, 1, kNotDrawn));
  EXPECT_DOUBLE_EQ(weights.values()[1], 2);
  EXPECT_EQ(weights.version(), 0u);
  weights.freeze(false);
  ir::Adaptation off = adapt(ir::UpdateRule::Hedge, 0.3);
  off.enabled = false;
  EXPECT_FALSE(weights.update(off, 1, 1, kNotDrawn));
  EXPECT_DOUBLE_EQ(weights.values()[1], 2);
  EXPECT_EQ(weights.version(), 0u);
  EXPECT_TRUE(weights.update(adapt(ir::UpdateRule::Hedge, 0.3), 1, 1, kNotDrawn));
}

TEST(PlayWeightsTest, AdoptTakesNewerOrEqualVersionsOnly) {
  PlayWeights weights(three_plays());
  weights.set(std::vector<double>{1, 1, 1});
  weights.set(std::vector<double>{1, 1, 1});
  ASSERT_EQ(weights.version(), 2u);
  weights.adopt(std::vector<double>{3, 3, 3}, 1);  // older: ignored
  EXPECT_DOUBLE_EQ(weights.values()[0], 1);
  EXPECT_EQ(weights.version(), 2u);
  weights.adopt(std::vector<double>{2, 2, 2}, 2);  // equal: taken
  EXPECT_DOUBLE_EQ(weights.values()[0], 2);
  weights.adopt(std::vector<double>{3, 4, 5}, 7);  // newer: taken, with its version
  EXPECT_EQ(std::vector<double>(weights.values().begin(), weights.values().end()),
            (std::vector<double>{3, 4, 5}));
  EXPECT_EQ(weights.version(), 7u);
}

// --- PlaySelector::draw --------------------------------------------------------------------

// How often each play is drawn over u = (i + 0.5) / n, i < n: the shares of a uniform u.
std::vector<double> shares(const ir::Playbook& playbook, const std::vector<double>& weights,
                           const ir::TeamFeatures& team, std::int32_t current) {
  ir::PredicateEvaluator evaluator(playbook);
  evaluator.update(team, 0);
  const PlaySelector selector(playbook);
  constexpr int kDraws = 10000;
  std::vector<double> counts(playbook.plays.size(), 0);
  for (int i = 0; i < kDraws; ++i) {
    const Selection drawn =
        selector.draw(playbook, weights, evaluator, current, (i + 0.5) / kDraws);
    EXPECT_EQ(drawn.reason, Reason::Drawn);
    counts[static_cast<std::size_t>(drawn.play)] += 1.0 / kDraws;
  }
  return counts;
}

// D the default (APPLICABLE only when the ball is ours, which the draw ignores), A and B always
// applicable, P only when the ball is ours.
ir::Playbook draw_playbook() {
  PlaybookBuilder b(1, ir::Scheme::PlayBased);
  b.predicate("ours", testing::possession_is(ir::PossessionValue::Ours))
      .role("R", testing::minus(ir::Feature::TimeToBall))
      .play_roles("D", 1, {{"ours"}}, {{"R"}})
      .play_roles("A", 2, {}, {{"R"}})
      .play_roles("B", 3, {}, {{"R"}})
      .play_roles("P", 4, {{"ours"}}, {{"R"}})
      .default_play("D");
  return b.build();
}

ir::TeamFeatures ball(ir::PossessionValue possession) {
  ir::TeamFeatures team;
  team.possession = possession;
  team.field_length = 6;
  team.field_width = 4;
  return team;
}

TEST(PlayDrawTest, SharesFollowTheWeights) {
  const ir::Playbook playbook = draw_playbook();
  const std::vector<double> s = shares(playbook, {1, 2, 3, 4}, ball(ir::PossessionValue::Ours), -1);
  EXPECT_NEAR(s[0], 0.1, 1e-3);
  EXPECT_NEAR(s[1], 0.2, 1e-3);
  EXPECT_NEAR(s[2], 0.3, 1e-3);
  EXPECT_NEAR(s[3], 0.4, 1e-3);
}

TEST(PlayDrawTest, TheProbabilityIsTheDrawnPlaysShare) {
  const ir::Playbook playbook = draw_playbook();
  ir::PredicateEvaluator evaluator(playbook);
  evaluator.update(ball(ir::PossessionValue::Ours), 0);
  const Selection drawn =
      PlaySelector(playbook).draw(playbook, std::vector<double>{1, 2, 3, 4}, evaluator, 0, 0.95);
  EXPECT_EQ(drawn.play, 3);
  EXPECT_EQ(drawn.probabilities, (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  // The ball is not ours: P is no candidate.
  evaluator.update(ball(ir::PossessionValue::Theirs), 0);
  const Selection without_p =
      PlaySelector(playbook).draw(playbook, std::vector<double>{1, 2, 3, 4}, evaluator, 0, 0.95);
  EXPECT_EQ(without_p.play, 2);
  EXPECT_EQ(without_p.probabilities, (std::vector<double>{1.0 / 6, 2.0 / 6, 3.0 / 6, 0}));
  // No candidate of positive weight: the default, not drawn.
  EXPECT_TRUE(PlaySelector(playbook)
                  .draw(playbook, std::vector<double>{0, 0, 0, 0}, evaluator, 0, 0.5)
                  .probabilities.empty());
}

TEST(PlayDrawTest, APlayOfWeightZeroOrLessIsNeverDrawn) {
  const ir::Playbook playbook = draw_playbook();
  const std::vector<double> s =
      shares(playbook, {1, 0, -2, 3}, ball(ir::PossessionValue::Ours), -1);
  EXPECT_EQ(s[1], 0);
  EXPECT_EQ(s[2], 0);
  EXPECT_NEAR(s[0], 0.25, 1e-3);
  EXPECT_NEAR(s[3], 0.75, 1e-3);
  // Every candidate at zero or less: the default.
  EXPECT_NEAR(shares(playbook, {0, 0, -1, 0}, ball(ir::PossessionValue::Ours), 1)[0], 1, 1e-9);
}

TEST(PlayDrawTest, AnInapplicablePlayIsNeverDrawnAndTheDefaultAlwaysIsACandidate) {
  const ir::Playbook playbook = draw_playbook();
  // The ball is not ours: P is not applicable, D's own APPLICABLE does not count.
  const std::vector<double> s =
      shares(playbook, {1, 2, 3, 4}, ball(ir::PossessionValue::Theirs), 1);
  EXPECT_EQ(s[3], 0);
  EXPECT_NEAR(s[0], 1.0 / 6, 1e-3);
  EXPECT_NEAR(s[1], 2.0 / 6, 1e-3);
  EXPECT_NEAR(s[2], 3.0 / 6, 1e-3);
}

TEST(PlayDrawTest, ForbidFromTheCurrentPlayExcludesTheForbiddenOne) {
  PlaybookBuilder b(1, ir::Scheme::PlayBased);
  b.role("R", testing::minus(ir::Feature::TimeToBall))
      .play_roles("D", 1, {}, {{"R"}})
      .play_roles("A", 1, {}, {{"R"}})
      .play_roles("B", 1, {}, {{"R"}})
      .default_play("D")
      .forbid("A", "B")
      .forbid("B", "D");
  const ir::Playbook playbook = b.build();
  const ir::TeamFeatures team = ball(ir::PossessionValue::None);
  const std::vector<double> from_a = shares(playbook, {1, 1, 1}, team, 1);
  EXPECT_EQ(from_a[2], 0);
  EXPECT_NEAR(from_a[0], 0.5, 1e-3);
  EXPECT_NEAR(from_a[1], 0.5, 1e-3);
  // From B the default is forbidden: B takes its place as the starting candidate.
  const std::vector<double> from_b = shares(playbook, {1, 1, 1}, team, 2);
  EXPECT_EQ(from_b[0], 0);
  EXPECT_NEAR(from_b[1], 0.5, 1e-3);
  EXPECT_NEAR(from_b[2], 0.5, 1e-3);
  // The same plays from A are all allowed from D.
  EXPECT_NEAR(shares(playbook, {1, 1, 1}, team, 0)[2], 1.0 / 3, 1e-3);
}

// --- OutcomeWatch --------------------------------------------------------------------------

// One outcome of every kind, the predicate one on `ours` (possession ours).
ir::Playbook watched() {
  PlaybookBuilder b(1, ir::Scheme::PlayBased);
  b.predicate("ours", testing::possession_is(ir::PossessionValue::Ours))
      .role("R", testing::minus(ir::Feature::TimeToBall))
      .play_roles("D", 1, {}, {{"R"}})
      .default_play("D");
  ir::Playbook playbook = b.build();
  playbook.selection = ir::Selection::Weighted;
  playbook.adaptation.enabled = true;
  for (const ir::OutcomeKind kind :
       {ir::OutcomeKind::GoalFor, ir::OutcomeKind::GoalAgainst, ir::OutcomeKind::TheirHalf,
        ir::OutcomeKind::PossessionWon, ir::OutcomeKind::PossessionLost, ir::OutcomeKind::Timeout,
        ir::OutcomeKind::Predicate}) {
    ir::Outcome outcome;
    outcome.kind = kind;
    outcome.predicate = kind == ir::OutcomeKind::Predicate ? 0 : -1;
    outcome.reward = 1;
    playbook.adaptation.outcomes.push_back(outcome);
  }
  return playbook;
}

class Watcher {
 public:
  Watcher() : playbook_(watched()), evaluator_(playbook_), watch_(playbook_) {
    team_.field_length = 6;
    team_.field_width = 4;
    team_.ball = {-1, 0};
  }
  ir::TeamFeatures& team() { return team_; }
  // The kinds seen at this step.
  std::vector<ir::OutcomeKind> step(bool playing = true, bool timed_out = false) {
    now_ += 0.01;
    evaluator_.update(team_, now_);
    std::vector<ir::OutcomeKind> kinds;
    for (std::int32_t index : watch_.step(playbook_, team_, evaluator_, playing, timed_out)) {
      kinds.push_back(playbook_.adaptation.outcomes[static_cast<std::size_t>(index)].kind);
    }
    return kinds;
  }

 private:
  ir::Playbook playbook_;
  ir::PredicateEvaluator evaluator_;
  OutcomeWatch watch_;
  ir::TeamFeatures team_;
  double now_ = 0;
};

using Kinds = std::vector<ir::OutcomeKind>;

TEST(OutcomeWatchTest, TheFirstStepOnlyRecords) {
  Watcher w;
  w.team().our_score = 2;
  w.team().their_score = 1;
  w.team().ball = {1, 0};
  w.team().possession = ir::PossessionValue::Ours;
  EXPECT_EQ(w.step(), Kinds{});
  EXPECT_EQ(w.step(), Kinds{});
}

TEST(OutcomeWatchTest, GoalsFireOnTheScoresRiseInEveryPhase) {
  Watcher w;
  w.step();
  w.team().our_score = 1;
  EXPECT_EQ(w.step(), Kinds{ir::OutcomeKind::GoalFor});
  EXPECT_EQ(w.step(), Kinds{});
  w.team().their_score = 1;
  EXPECT_EQ(w.step(false), Kinds{ir::OutcomeKind::GoalAgainst});  // play stopped at once
  EXPECT_EQ(w.step(false), Kinds{});
  w.team().our_score = 2;
  EXPECT_EQ(w.step(false), Kinds{ir::OutcomeKind::GoalFor});
}

TEST(OutcomeWatchTest, TheirHalfOnlyOnCrossingWhilePlaying) {
  Watcher w;
  w.step();
  w.team().ball = {0.5, 0};
  EXPECT_EQ(w.step(), Kinds{ir::OutcomeKind::TheirHalf});
  w.team().ball = {2, 0};
  EXPECT_EQ(w.step(), Kinds{});  // still there: no edge
  w.team().ball = {0, 0};        // x = 0 is not their half
  EXPECT_EQ(w.step(), Kinds{});
  w.team().ball = {1, 0};
  EXPECT_EQ(w.step(), Kinds{ir::OutcomeKind::TheirHalf});
  // A restart's placement: the ball crosses while play is stopped, or at the first step of play.
  w.team().ball = {-1, 0};
  w.step(false);
  w.team().ball = {1, 0};
  EXPECT_EQ(w.step(false), Kinds{});
  w.team().ball = {-1, 0};
  w.step(false);
  w.team().ball = {1, 0};
  EXPECT_EQ(w.step(true), Kinds{});
  w.team().ball = {-1, 0};
  w.step();
  w.team().ball = {1, 0};
  EXPECT_EQ(w.step(), Kinds{ir::OutcomeKind::TheirHalf});
}

TEST(OutcomeWatchTest, PossessionWonAndLostOnTheirEdges) {
  Watcher w;
  w.step();
  w.team().possession = ir::PossessionValue::Theirs;
  EXPECT_EQ(w.step(), Kinds{});  // lost only from ours
  w.team().possession = ir::PossessionValue::Ours;
  EXPECT_EQ(w.step(), (Kinds{ir::OutcomeKind::PossessionWon, ir::OutcomeKind::Predicate}));
  EXPECT_EQ(w.step(), Kinds{});
  w.team().possession = ir::PossessionValue::Theirs;
  EXPECT_EQ(w.step(), Kinds{ir::OutcomeKind::PossessionLost});
  w.team().possession = ir::PossessionValue::None;
  EXPECT_EQ(w.step(), Kinds{});
  // Not while play is stopped.
  w.team().possession = ir::PossessionValue::Ours;
  EXPECT_EQ(w.step(false), Kinds{});
  w.team().possession = ir::PossessionValue::Theirs;
  EXPECT_EQ(w.step(false), Kinds{});
}

TEST(OutcomeWatchTest, APredicateFiresOnItsRisingEdgeOnly) {
  Watcher w;
  w.step();
  w.team().possession = ir::PossessionValue::Ours;
  const Kinds rising = w.step();
  EXPECT_NE(std::find(rising.begin(), rising.end(), ir::OutcomeKind::Predicate), rising.end());
  EXPECT_EQ(w.step(), Kinds{});  // stays true
  w.team().possession = ir::PossessionValue::None;
  EXPECT_EQ(w.step(), Kinds{});  // falling edge
}

TEST(OutcomeWatchTest, TimeoutWhenThePlayRanItsDurationWhilePlaying) {
  Watcher w;
  w.step();
  EXPECT_EQ(w.step(true, true), Kinds{ir::OutcomeKind::Timeout});
  EXPECT_EQ(w.step(false, true), Kinds{});
}

// --- Play-based coordinators of a compiled adaptive playbook -------------------------------

constexpr double kRate = 0.5;
// kAdaptive's BOUNDS.
std::pair<double, double> playbook_bounds() { return {0.05, 20}; }

// Three plays, Hold the default; every play ends on a goal or after 0.5 s of play.
constexpr const char* kAdaptive = R"(TEAM 3
COORDINATION plays
SELECTION weighted
ADAPT hedge RATE 0.5 BOUNDS 0.05 20
OUTCOME goalFor 1
OUTCOME goalAgainst -1
OUTCOME timeout 0
DEFAULT Hold

PLAY Hold
ORDER Goalkeeper Defender Striker
WEIGHT 1
DURATION 0.5

PLAY Press
ORDER Goalkeeper InterceptBall InterceptBall
WEIGHT 2
DURATION 0.5

PLAY Roam
ORDER Goalkeeper Independent Independent
WEIGHT 1
DURATION 0.5
)";

ir::Playbook compile_adaptive(const std::string& text = kAdaptive) {
  diag::SourceManager sources;
  compiler::CompileOutput compiled = compiler::compile_text(sources, "adaptive.play", text);
  if (!compiled.playbook) throw std::runtime_error("the test's adaptive playbook does not compile");
  return *compiled.playbook;
}

std::vector<double> values(const PlayWeights& weights) {
  return {weights.values().begin(), weights.values().end()};
}

// The OutcomeSeen event of robot r's last step, if any.
const CoordinationEvent* outcome_seen(const testing::Snapshot& out) {
  for (const CoordinationEvent& event : out.events) {
    if (event.kind == EventKind::OutcomeSeen) return &event;
  }
  return nullptr;
}

TEST(AdaptiveCoordinatorTest, TheLeaderLearnsFromAGoalAndItsFollowersAdoptTheWeights) {
  TeamHarness team(compile_adaptive());
  team.run(0.2);
  ASSERT_EQ(team.out(1).leader, 1);
  const std::vector<double> before = values(team.coordinator(1).weights());
  team.change_beliefs([](ir::TeamFeatures& belief) { belief.our_score = 1; });
  team.tick();
  const CoordinationEvent* seen = outcome_seen(team.out(1));
  ASSERT_NE(seen, nullptr);
  const auto play = static_cast<std::size_t>(seen->from);
  const std::vector<double> expected = ::huddle::sim::testing::expected_update(
      before, play, std::exp(kRate * 1), playbook_bounds().first, playbook_bounds().second);
  expect_weights(team.coordinator(1).weights(), expected);
  // Followers watch too, but only the leader learns; its broadcast carries the weights at once.
  EXPECT_EQ(outcome_seen(team.out(2)), nullptr);
  ASSERT_TRUE(team.out(1).broadcast.has_value());
  EXPECT_NEAR(team.out(1).broadcast->weights[play], expected[play], 1e-12);
  EXPECT_EQ(team.out(1).broadcast->weights_version, team.coordinator(1).weights().version());
  team.tick();
  expect_weights(team.coordinator(2).weights(), expected);
  expect_weights(team.coordinator(3).weights(), expected);
  EXPECT_EQ(team.coordinator(2).weights().version(), team.coordinator(1).weights().version());
}

// Under `gradient` a goal moves every play's weight, by the probabilities of the draw that chose
// the play running: the leader keeps them from the draw to the outcome.
TEST(AdaptiveCoordinatorTest, UnderGradientAGoalMovesEveryPlayByTheDrawsProbabilities) {
  std::string text = kAdaptive;
  text.replace(text.find("ADAPT hedge"), std::string("ADAPT hedge").size(), "ADAPT gradient");
  TeamHarness team(compile_adaptive(text));
  team.run(0.7);  // past the first play's 0.5 s: the one running now was drawn
  const std::vector<double> before = values(team.coordinator(1).weights());
  double sum = 0;
  for (double w : before) sum += w;
  team.change_beliefs([](ir::TeamFeatures& belief) { belief.our_score = 1; });
  team.tick();
  const CoordinationEvent* seen = outcome_seen(team.out(1));
  ASSERT_NE(seen, nullptr);
  // Timeouts (reward 0) changed nothing, so the draw's probabilities are the weights' shares.
  std::vector<double> factors;
  for (std::size_t q = 0; q < before.size(); ++q) {
    const double score = (q == static_cast<std::size_t>(seen->from) ? 1.0 : 0.0) - before[q] / sum;
    factors.push_back(std::exp(kRate * score));
  }
  expect_weights(team.coordinator(1).weights(),
                 ::huddle::sim::testing::expected_update(before, factors, playbook_bounds().first,
                                                         playbook_bounds().second));
}

TEST(AdaptiveCoordinatorTest, ANewLeaderContinuesFromTheWeightsItLastHeard) {
  const ir::Playbook playbook = compile_adaptive();
  TeamHarness team(playbook);
  team.run(0.2);
  team.change_beliefs([](ir::TeamFeatures& belief) { belief.our_score = 1; });
  team.run(0.1);
  const std::vector<double> learnt = values(team.coordinator(1).weights());
  ASSERT_NE(learnt, (std::vector<double>{1, 2, 1}));
  // The leader goes silent: robot 2 takes over, robot 1 (hearing nobody) falls back.
  team.isolate(1);
  team.run(playbook.comm_timeout + 0.5);
  ASSERT_EQ(team.out(2).leader, 2);
  EXPECT_EQ(team.out(3).leader, 2);
  EXPECT_TRUE(team.out(1).fallback);
  EXPECT_EQ(team.out(1).play, playbook.default_play);
  EXPECT_EQ(values(team.coordinator(1).weights()), learnt);  // kept while in fallback
  EXPECT_EQ(values(team.coordinator(2).weights()), learnt);
  // The new leader learns on from there.
  team.change_beliefs([](ir::TeamFeatures& belief) { belief.their_score = 1; });
  team.tick();
  const CoordinationEvent* seen = outcome_seen(team.out(2));
  ASSERT_NE(seen, nullptr);
  const std::vector<double> expected = ::huddle::sim::testing::expected_update(
      learnt, static_cast<std::size_t>(seen->from), std::exp(-kRate), playbook_bounds().first,
      playbook_bounds().second);
  expect_weights(team.coordinator(2).weights(), expected);
  team.tick();
  expect_weights(team.coordinator(3).weights(), expected);
}

// The leader's play at every tick for `seconds`, and the ticks at which it saw an outcome.
struct LeaderRun {
  std::vector<std::int32_t> plays;
  std::vector<int> outcome_ticks;
};

LeaderRun run_leader(TeamHarness& team, double seconds) {
  LeaderRun run;
  const int ticks = static_cast<int>(seconds / testing::kTick + 0.5);
  for (int t = 0; t < ticks; ++t) {
    team.tick();
    const testing::Snapshot& out = team.out(1);
    run.plays.push_back(out.play);
    if (out.has(EventKind::OutcomeSeen)) run.outcome_ticks.push_back(t);
    for (const CoordinationEvent& event : out.events) {
      if (event.kind != EventKind::PlayChanged || event.from < 0) continue;
      // A weighted team changes play only when a draw follows an outcome.
      EXPECT_EQ(event.reason, Reason::Drawn) << "tick " << t;
      EXPECT_TRUE(out.has(EventKind::OutcomeSeen)) << "tick " << t;
    }
  }
  return run;
}

TEST(AdaptiveCoordinatorTest, APlayRunsItsDurationThenADrawFollows) {
  TeamHarness team(compile_adaptive());
  const LeaderRun run = run_leader(team, 20);
  // A timeout every 0.5 s of play, and nothing in between.
  ASSERT_GE(run.outcome_ticks.size(), 38u);
  for (std::size_t i = 1; i < run.outcome_ticks.size(); ++i) {
    EXPECT_NEAR(run.outcome_ticks[i] - run.outcome_ticks[i - 1], 50, 1) << "outcome " << i;
  }
  // Some draws picked another play, and every play was drawn.
  std::map<std::int32_t, int> seen;
  for (std::int32_t play : run.plays) ++seen[play];
  EXPECT_EQ(seen.size(), 3u);
}

std::vector<std::int32_t> plays_with_seed(std::uint64_t seed) {
  CoordinatorOptions options;
  options.seed = seed;
  TeamHarness team(compile_adaptive(), options);
  return run_leader(team, 20).plays;
}

TEST(AdaptiveCoordinatorTest, TheSeedDecidesTheDraws) {
  EXPECT_EQ(plays_with_seed(7), plays_with_seed(7));
  EXPECT_NE(plays_with_seed(7), plays_with_seed(8));
}

TEST(AdaptiveCoordinatorTest, AForcedPlayEarnsNoUpdate) {
  TeamHarness team(compile_adaptive());
  team.run(0.2);
  const std::vector<double> before = values(team.coordinator(1).weights());
  team.coordinator(1).force_play(2, team.now() + 10);
  team.run(0.1);
  ASSERT_EQ(team.out(1).play, 2);
  team.change_beliefs([](ir::TeamFeatures& belief) { belief.our_score = 1; });
  team.tick();
  ASSERT_NE(outcome_seen(team.out(1)), nullptr);  // seen, but not learnt from
  EXPECT_EQ(values(team.coordinator(1).weights()), before);
}

}  // namespace
}  // namespace huddle::sim::coord
