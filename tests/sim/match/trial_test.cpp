// Trials (MatchConfig::trial, sim/match/trial.h): McMillen & Veloso's ball-advancement set-up, a
// team alone on the field, started from given poses and ended by the ball reaching the far end
// or by the time limit; and the experiment's coach schedule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "match_test_support.h"
#include "sim/match/metrics.h"
#include "sim/match/record_names.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;
using Eigen::Vector2d;

constexpr double kPostY = 0.425;  // m, a legged post's centre: half the 0.8 m mouth and a radius

// Three robots of `playbook` alone on the legged field, from `start`, with the ball at `ball`.
MatchConfig trial_config(const std::string& playbook, std::vector<StartPose> start, Vector2d ball,
                         double time_limit = 30) {
  MatchConfig config = default_match_config("legged");
  config.teams[0].playbook = compile_play(playbook);
  config.seed = 3;
  TrialSetup trial;
  trial.start = std::move(start);
  trial.ball = ball;
  trial.time_limit = time_limit;
  config.trial = trial;
  return config;
}

StartPose at(int number, double x, double y, double heading = 0) {
  return {number, physics::Pose{Vector2d(x, y), heading}};
}

// Robots in the home team's own corner, far from a ball at the other end.
std::vector<StartPose> far_back() {
  return {at(1, -2.7, -1.7), at(2, -2.4, -1.7), at(3, -2.7, -1.4)};
}

// The trial's end event: exactly one, the log's last event.
event::TrialEnd trial_end(const MatchLog& log, double& time) {
  const auto ends = events_of<event::TrialEnd>(log);
  EXPECT_EQ(ends.size(), 1u);
  EXPECT_FALSE(log.events.empty());
  if (ends.empty() || log.events.empty()) return {};
  EXPECT_NE(log.events.back().as<event::TrialEnd>(), nullptr) << "events follow the trial's end";
  time = ends.front().time;
  return ends.front();
}

// Plays the trial to its end; the ending as the match and the log both report it.
struct Played {
  TrialEnding ending;
  MatchLog log;
};
Played play_trial(MatchConfig config) {
  StringLogSink sink;
  Match match(std::move(config), &sink);
  match.run();
  EXPECT_TRUE(match.finished());
  Played played;
  EXPECT_TRUE(match.trial_ending().has_value());
  if (match.trial_ending()) played.ending = *match.trial_ending();
  played.log = read_log(sink.take());
  double logged = -1;
  const event::TrialEnd end = trial_end(played.log, logged);
  EXPECT_EQ(end.ending, played.ending.kind);
  EXPECT_DOUBLE_EQ(logged, played.ending.time);
  EXPECT_TRUE(played.log.end.has_value() && played.log.end->finished);
  return played;
}

TEST(TrialTest, StrikerBehindTheBallInFrontOfTheirGoalScores) {
  const Played p = play_trial(trial_config("ball_advancement_dsi.play",
                                           {at(1, 2.35, 0.0), at(2, 1.9, 0.6), at(3, 1.9, -0.6)},
                                           Vector2d(2.6, 0.0)));
  EXPECT_EQ(p.ending.kind, TrialEndingKind::Goal);
  EXPECT_GT(p.ending.time, 0.1);  // the robot must see, decide and reach the ball first
  EXPECT_LT(p.ending.time, 15.0);
  const auto goals = events_of<event::Goal>(p.log);
  ASSERT_EQ(goals.size(), 0u) << "a trial's goal is its end, not a goal of a game";
}

TEST(TrialTest, BallRolledAtAPostEndsWithPost) {
  MatchConfig config = trial_config("ball_advancement_dsi.play", far_back(), Vector2d(2.4, kPostY));
  config.trial->ball_velocity = Vector2d(1.0, 0.0);
  const Played p = play_trial(std::move(config));
  EXPECT_EQ(p.ending.kind, TrialEndingKind::Post);
  EXPECT_GT(p.ending.time, 0.5);  // 0.6 m less the radii at 1 m/s, slowing
  EXPECT_LT(p.ending.time, 2.0);
}

TEST(TrialTest, BallRolledOverTheBackLineBesideTheGoalEndsWithBackLine) {
  MatchConfig config = trial_config("ball_advancement_dsi.play", far_back(), Vector2d(2.4, 1.2));
  config.trial->ball_velocity = Vector2d(1.0, 0.0);
  const Played p = play_trial(std::move(config));
  EXPECT_EQ(p.ending.kind, TrialEndingKind::BackLine);
  EXPECT_GT(p.ending.time, 0.6);  // the whole ball over the line: 0.6 m and a radius
  EXPECT_LT(p.ending.time, 2.0);
}

TEST(TrialTest, ATeamThatCannotReachTheBallEndsAtExactlyTheTimeLimit) {
  MatchConfig config =
      trial_config("ball_advancement_dsi.play", far_back(), Vector2d(2.0, 0.0), 2.5);
  config.half_seconds = 1.0;  // halves play no part in a trial
  const Played p = play_trial(std::move(config));
  EXPECT_EQ(p.ending.kind, TrialEndingKind::TimeLimit);
  EXPECT_EQ(events_of<event::HalfTime>(p.log).size(), 0u);
  EXPECT_DOUBLE_EQ(p.ending.time, 2.5);
  ASSERT_TRUE(p.log.end.has_value());
  EXPECT_DOUBLE_EQ(p.log.end->time, 2.5);
  EXPECT_EQ(p.log.states.back().phase, referee::GamePhase::FullTime);
}

TEST(TrialTest, AGoalIsNotAnEndingWhenTheTrialSaysSo) {
  MatchConfig config =
      trial_config("ball_advancement_dsi.play", far_back(), Vector2d(2.5, 0.0), 3.0);
  config.trial->ball_velocity = Vector2d(1.0, 0.0);
  config.trial->end_on_goal = false;
  const Played p = play_trial(std::move(config));
  EXPECT_EQ(p.ending.kind, TrialEndingKind::TimeLimit);
  EXPECT_EQ(events_of<event::Goal>(p.log).size(), 1u) << "the goal counts as in a game";
}

TEST(TrialTest, StartsInPlayFromTheSetUpsPosesWithNoAwayRobot) {
  const std::vector<StartPose> start = {at(1, -1.0, 0.5, 0.5), at(3, -0.5, -1.0, -1.0)};
  const MatchLog log = read_log(
      play_to_log(trial_config("ball_advancement_dsi.play", start, Vector2d(-1.65, 0.6)), 2.0));
  ASSERT_FALSE(log.states.empty());
  const StateRecord& first = log.states.front();
  EXPECT_EQ(first.phase, referee::GamePhase::Playing);
  EXPECT_EQ(first.ball, (Point{-1.65, 0.6}));
  ASSERT_EQ(first.robots.size(), 3u);
  EXPECT_EQ(first.robots[0].pose, (Pose{-1.0, 0.5, 0.5}));
  EXPECT_EQ(first.robots[2].pose, (Pose{-0.5, -1.0, -1.0}));
  // Robot 2 is not listed: it stands where it would for a home kickoff, behind the centre spot.
  EXPECT_LT(first.robots[1].pose.x, 0.0);
  EXPECT_NEAR(first.robots[1].pose.y, 0.0, 1e-9);
  EXPECT_EQ(events_of<event::Restart>(log).size(), 0u) << "no kickoff";

  EXPECT_EQ(log.header.teams[1].name, "");
  EXPECT_EQ(log.header.teams[1].team_size, 0);
  for (const StateRecord& s : log.states) {
    ASSERT_EQ(s.robots.size(), 3u) << "at " << s.time;
    for (const RobotRecord& r : s.robots) EXPECT_EQ(r.team, 0) << "at " << s.time;
    EXPECT_EQ(s.teams[1].playbook, "");
    EXPECT_EQ(s.teams[1].leader, std::nullopt);
  }
  const MatchMetrics metrics = compute_metrics(log);
  EXPECT_EQ(metrics.teams[0].robots.size(), 3u);
  EXPECT_EQ(metrics.teams[1].robots.size(), 0u);
  EXPECT_GT(metrics.played_seconds, 1.5) << "in play from the start";
}

TEST(TrialTest, AThrowInOwedToTheAbsentOpponentsGoesToTheHomeTeam) {
  // The ball rolled along the touchline glances off robot 1 and out: a home robot touched it
  // last, so the throw-in would be the away team's, which fields no robot.
  MatchConfig config = trial_config("ball_advancement_dsi.play",
                                    {at(1, 0.0, 1.65), at(2, -2.4, -1.7), at(3, -2.7, -1.4)},
                                    Vector2d(-0.5, 1.82), 3.0);
  config.trial->ball_velocity = Vector2d(1.5, 0.0);
  const Played p = play_trial(std::move(config));
  const auto outs = events_of<event::OutOfPlay>(p.log);
  ASSERT_FALSE(outs.empty());
  EXPECT_EQ(outs[0].last_touch, std::optional<int>(0));
  EXPECT_GT(outs[0].position.y, 1.9) << "over the touchline";
  const auto restarts = events_of<event::Restart>(p.log);
  ASSERT_FALSE(restarts.empty());
  EXPECT_EQ(restarts[0].restart, referee::RestartKind::ThrowIn);
  EXPECT_EQ(restarts[0].team, std::optional<int>(0));
  EXPECT_EQ(p.ending.kind, TrialEndingKind::TimeLimit) << "a touchline ends nothing";
}

TEST(TrialTest, TheSchedulesForcedPlayTakesEffectInPlay) {
  MatchConfig config =
      trial_config("ball_advancement_switch.play", far_back(), Vector2d(-1.65, 0.6), 7.0);
  // The heavier play is selected from the start; the schedule forces the other one.
  const std::string first = "DefenderStrikerIndependent";
  const std::string other = "DefenderMidfielderIndependent";
  ScheduledCoachAction force;
  force.at = 5.0;
  force.play = other;
  config.coach_schedule.push_back(force);
  const MatchLog log = read_log(play_to_log(config));

  const auto coach = events_of<event::Coach>(log);
  ASSERT_EQ(coach.size(), 1u);
  EXPECT_DOUBLE_EQ(coach[0].time, 5.0);
  EXPECT_EQ(coach[0].action, CoachAction::ForcePlay);
  EXPECT_EQ(coach[0].play, other);
  EXPECT_TRUE(coach[0].accepted) << coach[0].reason;
  EXPECT_TRUE(coach[0].scheduled);
  const StateRecord& before = state_at(log, 4.9);
  EXPECT_EQ(before.phase, referee::GamePhase::Playing);
  EXPECT_EQ(before.teams[0].play, first);
  for (const StateRecord& s : log.states) {
    if (s.time < 5.2 || s.phase != referee::GamePhase::Playing) continue;
    for (const RobotRecord& r : s.robots) EXPECT_EQ(r.play, other) << "at " << s.time;
  }
}

TEST(TrialTest, TheScheduleAppliesWeightsAndForcedPlaysInAMatchToo) {
  MatchConfig config = short_config("ball_advancement_switch.play", "ball_advancement_dsi.play", 3);
  const std::string other = config.teams[0].playbook->plays[1].name;
  ScheduledCoachAction weights;
  weights.at = 1.0;
  weights.kind = ScheduledCoachAction::Kind::SetWeights;
  weights.weights = {{other, 5.0}};
  ScheduledCoachAction away;  // at the kickoff, in its set-up
  away.team = 1;
  away.play = "DefenderStrikerIndependent";
  config.coach_schedule = {weights, away};
  const MatchLog log = read_log(play_to_log(config, 2.0));
  const auto coach = events_of<event::Coach>(log);
  ASSERT_EQ(coach.size(), 2u);
  EXPECT_DOUBLE_EQ(coach[0].time, 0.0) << "by time, not in the order given";
  EXPECT_EQ(coach[0].team, 1);
  EXPECT_TRUE(coach[0].accepted) << "whatever the phase: " << coach[0].reason;
  EXPECT_DOUBLE_EQ(coach[1].time, 1.0);
  EXPECT_EQ(coach[1].action, CoachAction::SetWeights);
  EXPECT_TRUE(coach[1].accepted) << coach[1].reason;
  EXPECT_EQ(coach[1].weights[1], 5.0);
  EXPECT_TRUE(coach[1].scheduled);
}

TEST(TrialTest, TheSameTrialGivesTheSameLogOnOneThreadOrTwo) {
  MatchConfig config =
      trial_config("ball_advancement_switch.play", far_back(), Vector2d(-1.65, 0.6), 4.0);
  ScheduledCoachAction force;
  force.at = 2.0;
  force.play = config.teams[0].playbook->plays[1].name;
  config.coach_schedule.push_back(force);
  const std::string one = play_to_log(config);
  config.agents_thread = true;
  EXPECT_EQ(play_to_log(config), one);
  EXPECT_NE(one.find("\"trial\":{\"opponents\":false"), std::string::npos);
  EXPECT_NE(one.find("\"coach_schedule\":[{\"at\":2,\"team\":0,\"action\":\"force_play\""),
            std::string::npos);
}

// Every problem of a bad set-up, as its line of match_config_problems.
TEST(TrialTest, BadSetUpsAreRefusedLineByLine) {
  MatchConfig config =
      trial_config("ball_advancement_dsi.play",
                   {at(4, 0, 0), at(1, 3.5, 0), at(2, 0, 0), at(2, 1, 1)}, Vector2d(0.0, 2.5), 0);
  ScheduledCoachAction late;
  late.at = -1;
  late.play = "NoSuchPlay";
  ScheduledCoachAction away;
  away.team = 1;
  away.play = "Intercept";
  ScheduledCoachAction weights;
  weights.at = 3;
  weights.kind = ScheduledCoachAction::Kind::SetWeights;
  weights.weights = {{"Nonsense", 1}};
  config.coach_schedule = {late, away, weights};
  EXPECT_EQ(match_config_problems(config),
            (std::vector<std::string>{
                "trial: the time limit must be a number of seconds > 0, not 0",
                "trial: no home robot 4 to place (TEAM 3)",
                "trial: home robot 1's start (3.5, 0) is off the 6 m x 4 m field",
                "trial: home robot 2 has two start poses",
                "trial: the ball's start (0, 2.5) is off the 6 m x 4 m field",
                "coach schedule: action 1 (at -1 s): its time must be a number of seconds >= 0",
                "coach schedule: action 1 (at -1 s): no play `NoSuchPlay` in the home team's "
                "playbook `ball_advancement_dsi.play`",
                "coach schedule: action 2 (at 0 s): the away team fields no robot in this trial",
                "coach schedule: action 3 (at 3 s): no play `Nonsense` in the home team's "
                "playbook `ball_advancement_dsi.play`",
            }));

  // With opponents the away team needs its playbook; without, none is asked for.
  MatchConfig good = trial_config("ball_advancement_dsi.play", {}, Vector2d(0, 0));
  EXPECT_EQ(match_config_problems(good), std::vector<std::string>{});
  good.trial->opponents = true;
  EXPECT_EQ(match_config_problems(good), std::vector<std::string>{"the away team has no playbook"});
  EXPECT_THROW(Match{config}, std::invalid_argument);
}

TEST(TrialTest, TheAwayTeamsCoachIsRefusedWhenItFieldsNoRobot) {
  Match match(trial_config("ball_advancement_dsi.play", far_back(), Vector2d(0, 0), 1.0));
  const CoachResult result = match.request_timeout(1);
  EXPECT_FALSE(result.accepted);
  EXPECT_EQ(result.reason, "the team fields no robot in this trial");
  EXPECT_FALSE(match.force_play(1, "Intercept").accepted);
  EXPECT_FALSE(match.coach_permissions(1).timeout);
  EXPECT_THROW(match.playbook(1), std::out_of_range);
}

// Fig. 4 of McMillen & Veloso: three robots of the legged profile in our half, each facing the
// ball, which lies in our defence area (x = -0.55 x half the length, y = 0.3 x half the width).
// Facing it matters: a robot that starts with the ball behind it seeks until the stalled ball
// is dropped, 10 s later, which then dominates the trial's time.
TrialSetup fig4_trial() {
  const Vector2d ball(-0.55 * 3.0, 0.3 * 2.0);
  const auto facing = [&](int number, double x, double y) {
    return StartPose{number, physics::Pose{Vector2d(x, y), std::atan2(ball.y() - y, ball.x() - x)}};
  };
  TrialSetup trial;
  trial.start = {facing(1, -2.4, 0.0), facing(2, -1.2, -0.9), facing(3, -0.3, 0.9)};
  trial.ball = ball;
  trial.time_limit = 120;
  return trial;
}

TEST(TrialTest, TheBallAdvancementPlaysCompleteFigureFoursTrialWithinTwoMinutes) {
  for (const char* playbook : {"ball_advancement_dsi.play", "ball_advancement_dmi.play"}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      MatchConfig config = default_match_config("legged");
      config.teams[0].playbook = compile_play(playbook);
      config.seed = seed;
      config.trial = fig4_trial();
      Match match(std::move(config));
      match.run();
      ASSERT_TRUE(match.trial_ending().has_value());
      const TrialEnding ending = *match.trial_ending();
      EXPECT_NE(ending.kind, TrialEndingKind::TimeLimit) << playbook << " seed " << seed;
      // The ball has 4.6 m to go at a robot's 0.35 m/s at most, pushed or kicked.
      EXPECT_GT(ending.time, 5.0) << playbook << " seed " << seed;
      EXPECT_LT(ending.time, 120.0) << playbook << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace huddle::sim::match
