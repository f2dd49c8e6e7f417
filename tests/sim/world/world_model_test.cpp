#include "sim/world/world_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "sim/perception/camera.h"

namespace huddle::sim::world {
namespace {

using perception::Observation;
using perception::RobotSighting;
using perception::Sighting;

constexpr double kFrame = 1.0 / 30;  // s, the agents' perception rate in these tests

WorldModelConfig robot(int number) {
  WorldModelConfig config;
  config.number = number;
  return config;
}

Sighting at(const Eigen::Vector2d& position, double stddev = 0.05) {
  Sighting s;
  s.position = position;
  s.covariance = stddev * stddev * Eigen::Matrix2d::Identity();
  return s;
}

// A hand-made observation: the robot at `self`, the ball where given, these robots in view.
Observation observation(double time, const Pose& self, std::optional<Eigen::Vector2d> ball,
                        std::vector<RobotSighting> robots = {}) {
  Observation obs;
  obs.time = time;
  obs.self = self;
  if (ball) obs.ball = at(*ball);
  obs.robots = std::move(robots);
  return obs;
}

TeammateReport ball_report(int sender, double sent_at, const Eigen::Vector2d& ball,
                           double stddev = 0.05) {
  TeammateReport report;
  report.sender = sender;
  report.sent_at = sent_at;
  report.ball_seen = true;
  report.ball_position = ball;
  report.ball_covariance = stddev * stddev * Eigen::Matrix2d::Identity();
  return report;
}

// One robot on an otherwise empty field, looking through the legged camera (the noisiest:
// a single ball sighting at 1.5 m is good to about 0.15 m per axis).
struct CameraRig {
  perception::TrueWorldView view;
  perception::CameraModel camera = perception::legged_camera();
  Random random;

  CameraRig(const Pose& pose, int robot_index)
      : random(Random::stream(11, "perception", static_cast<std::uint64_t>(robot_index))) {
    view.robots.push_back({{0, 1}, true, pose});
  }
  Observation look(double time) {
    view.time = time;
    return perception::observe(view, {0, 1}, camera, random);
  }
  Pose& pose() { return view.robots[0].pose; }
};

// Sixty robots with their own noise each watch for three seconds; the statistics are over them,
// so that no single lucky or unlucky stream decides.
constexpr int kRobots = 60;

TEST(WorldModelTest, ConvergesOnAStaticBall) {
  double error_sq = 0;
  double velocity_sq = 0;
  Eigen::Vector2d mean_velocity = Eigen::Vector2d::Zero();
  double claimed = 0;
  for (int r = 0; r < kRobots; ++r) {
    CameraRig rig({{-1.0, 0.0}, 0.2}, r);
    rig.view.ball_position = {0.5, 0.3};
    WorldModel model(robot(1));
    for (int frame = 0; frame <= 90; ++frame) model.integrate(rig.look(frame * kFrame));
    const BallBelief ball = model.ball();
    ASSERT_TRUE(ball.known);
    error_sq += (ball.position - rig.view.ball_position).squaredNorm() / 2 / kRobots;
    velocity_sq += ball.velocity.squaredNorm() / 2 / kRobots;
    mean_velocity += ball.velocity / kRobots;
    claimed += ball.position_stddev() / kRobots;
  }
  // Per axis: half a single sighting's error, a ball believed at rest (the initial 1 m/s
  // uncertainty shrunk fourfold, no drift), and an honest claimed spread.
  EXPECT_LT(std::sqrt(error_sq), 0.08);
  EXPECT_LT(std::sqrt(velocity_sq), 0.25);
  EXPECT_LT(mean_velocity.norm(), 0.08);
  EXPECT_LT(claimed, 0.08);
  EXPECT_NEAR(std::sqrt(error_sq), claimed, 0.5 * claimed);
}

TEST(WorldModelTest, TracksAMovingBall) {
  const Eigen::Vector2d start(-0.8, -0.4);
  const Eigen::Vector2d velocity(0.6, 0.2);
  double error_sq = 0;
  Eigen::Vector2d mean_velocity = Eigen::Vector2d::Zero();
  for (int r = 0; r < kRobots; ++r) {
    CameraRig rig({{-2.0, 0.0}, 0.0}, r);
    WorldModel model(robot(1));
    for (int frame = 0; frame <= 90; ++frame) {
      const double t = frame * kFrame;
      rig.view.ball_position = start + t * velocity;
      rig.view.ball_velocity = velocity;
      // The robot turns to keep the ball in the middle of its view.
      const Eigen::Vector2d offset = rig.view.ball_position - rig.pose().position;
      rig.pose().heading = std::atan2(offset.y(), offset.x());
      model.integrate(rig.look(t));
    }
    error_sq += (model.ball().position - rig.view.ball_position).squaredNorm() / 2 / kRobots;
    mean_velocity += model.ball().velocity / kRobots;
  }
  // It keeps up (no lag behind a 0.63 m/s ball: a quarter second of it, 0.16 m, fails this) and
  // knows where the ball is going. Over 60 robots both figures vary by about a fifth from one
  // set of camera streams to another (seeds 11 to 30: 0.085-0.142 m and 0.007-0.077 m/s).
  EXPECT_LT(std::sqrt(error_sq), 0.15);
  EXPECT_LT((mean_velocity - velocity).norm(), 0.1);
}

TEST(WorldModelTest, AFreshReportCountsMoreThanAnOldOne) {
  const TeammateReport fresh = ball_report(2, 5.0, {1.0, 0.0});
  const TeammateReport old = ball_report(3, 3.0, {-1.0, 0.0});
  for (const bool fresh_first : {true, false}) {
    WorldModel model(robot(1));
    model.advance(5.0);
    model.integrate(fresh_first ? fresh : old, 5.0);
    model.integrate(fresh_first ? old : fresh, 5.0);
    EXPECT_GT(model.ball().position.x(), 0.9) << "fresh first: " << fresh_first;
  }
  // Alone, the old one leaves the ball far less certain.
  WorldModel fresh_only(robot(1));
  fresh_only.integrate(fresh, 5.0);
  WorldModel old_only(robot(1));
  old_only.integrate(old, 5.0);
  EXPECT_LT(fresh_only.ball().position_stddev(), 0.06);
  EXPECT_GT(old_only.ball().position_stddev(), 0.9);
}

TEST(WorldModelTest, ARepeatedSightingInReportsIsFusedOnce) {
  WorldModel model(robot(1));
  TeammateReport first = ball_report(2, 1.0, {0.5, 0.5}, 0.2);
  first.ball_age = 0.2;
  model.integrate(first, 1.05);
  const double after_first = model.ball().position_stddev();
  TeammateReport again = first;  // the same sighting, 0.1 s later
  again.sent_at = 1.1;
  again.ball_age = 0.3;
  model.integrate(again, 1.15);
  EXPECT_GE(model.ball().position_stddev(), after_first);
  TeammateReport newer = again;  // a new sighting
  newer.ball_age = 0.0;
  model.integrate(newer, 1.15);
  EXPECT_LT(model.ball().position_stddev(), after_first);
}

TEST(WorldModelTest, ALostBallGrowsUncertainAndIsThenUnknown) {
  WorldModel model(robot(1));
  const Pose self{{0, 0}, 0};
  for (int frame = 0; frame <= 30; ++frame) {
    model.integrate(observation(frame * kFrame, self, Eigen::Vector2d(1.0, 0.0)));
  }
  const double seen_at = 30 * kFrame;
  double previous = model.ball().position_stddev();
  for (const double after : {1.0, 2.0, 3.5, 5.0}) {
    model.integrate(observation(seen_at + after, self, std::nullopt));
    const BallBelief ball = model.ball();
    EXPECT_GT(ball.position_stddev(), previous * 1.2) << after << " s after";
    previous = ball.position_stddev();
    EXPECT_EQ(ball.known, after < 3) << after << " s after";  // ball_lost_after = 3 s
    EXPECT_EQ(model.report().ball_seen, after < 3);
  }
}

TEST(WorldModelTest, OwnEyesWinOverBeliefAndOverTeammates) {
  WorldModel model(robot(1));
  const Pose self{{0, 0}, 0};
  for (int frame = 0; frame <= 30; ++frame) {
    model.integrate(observation(frame * kFrame, self, Eigen::Vector2d(1.0, 0.0)));
  }
  // A teammate insisting on another place is ignored while we see the ball.
  model.integrate(ball_report(2, 1.0, {-1.5, 1.0}), 1.0);
  EXPECT_LT((model.ball().position - Eigen::Vector2d(1.0, 0.0)).norm(), 0.05);
  // The ball was kicked out of our reckoning: the next sighting is believed at once.
  model.integrate(observation(1.0 + kFrame, self, Eigen::Vector2d(2.0, 1.0)));
  EXPECT_LT((model.ball().position - Eigen::Vector2d(2.0, 1.0)).norm(), 0.05);
}

TEST(WorldModelTest, ReportSharesOnlyWhatTheRobotSawItself) {
  WorldModel model(robot(1));
  model.integrate(ball_report(2, 0.0, {-1.0, 0.5}), 0.05);
  EXPECT_TRUE(model.ball_known());  // it believes a teammate…
  TeammateReport mine = model.report();
  EXPECT_FALSE(mine.ball_seen);  // …but never repeats it as its own
  EXPECT_EQ(mine.sender, 1);

  model.integrate(observation(0.1, {{0.2, 0.1}, 0.5}, Eigen::Vector2d(1.0, 1.0)));
  mine = model.report();
  EXPECT_TRUE(mine.ball_seen);
  EXPECT_EQ(mine.ball_age, 0.0);
  EXPECT_EQ(mine.sent_at, 0.1);
  EXPECT_LT((mine.ball_position - Eigen::Vector2d(1.0, 1.0)).norm(), 0.01);
  EXPECT_EQ(mine.pose.position, Eigen::Vector2d(0.2, 0.1));
}

TEST(WorldModelTest, TeammatesTurnStaleAndThenAreNoLongerHeardFrom) {
  WorldModel model(robot(2));
  TeammateReport report;
  report.sender = 3;
  report.sent_at = 1.0;
  report.pose = {{1.5, -0.5}, 0.3};
  model.integrate(report, 1.3);
  EXPECT_TRUE(model.heard_from(3));
  EXPECT_DOUBLE_EQ(model.staleness(3), 0.3);
  EXPECT_EQ(model.teammates()[2].pose.position, Eigen::Vector2d(1.5, -0.5));
  EXPECT_FALSE(model.heard_from(1));  // never heard
  EXPECT_TRUE(std::isinf(model.staleness(1)));
  EXPECT_TRUE(model.heard_from(2));  // itself

  // An older report overtaken in the network does not roll the teammate back, but it was heard.
  TeammateReport older = report;
  older.sent_at = 0.8;
  older.pose.position = {-2.0, 0.0};
  model.integrate(older, 1.4);
  EXPECT_EQ(model.teammates()[2].pose.position, Eigen::Vector2d(1.5, -0.5));
  EXPECT_DOUBLE_EQ(model.teammates()[2].heard_at, 1.4);
  EXPECT_DOUBLE_EQ(model.staleness(3), 0.4);

  model.advance(2.35);  // 0.95 s since it was heard: within teammate_timeout = 1 s
  EXPECT_TRUE(model.heard_from(3));
  model.advance(2.45);
  EXPECT_FALSE(model.heard_from(3));
  EXPECT_DOUBLE_EQ(model.staleness(3), 1.45);
}

TEST(WorldModelTest, PossessionEvidenceFollowsWhoIsAtTheBall) {
  const Pose self{{0, 0}, 0};
  const RobotSighting opponent_at_ball{1, 0, at({1.1, 0.0})};
  const RobotSighting opponent_far{1, 0, at({2.5, 1.5})};

  WorldModel model(robot(1));
  EXPECT_EQ(model.possession_evidence(), Possession::None);  // nothing known yet

  model.integrate(observation(0.0, self, Eigen::Vector2d(1.0, 0.0), {opponent_far}));
  EXPECT_EQ(model.possession_evidence(), Possession::None);  // nobody within reach of it

  model.integrate(observation(0.1, self, Eigen::Vector2d(1.0, 0.0), {opponent_at_ball}));
  EXPECT_EQ(model.possession_evidence(), Possession::Theirs);
  model.integrate(observation(0.7, self, Eigen::Vector2d(1.0, 0.0)));
  EXPECT_EQ(model.possession_evidence(), Possession::None);  // 0.6 s unseen > possession_memory

  model.integrate(observation(0.8, self, Eigen::Vector2d(0.2, 0.0)));
  EXPECT_TRUE(model.self_has_ball());
  EXPECT_TRUE(model.report().has_ball);
  EXPECT_EQ(model.possession_evidence(), Possession::Ours);
  const RobotSighting opponent_contesting{1, 0, at({0.4, 0.1})};
  model.integrate(observation(0.9, self, Eigen::Vector2d(0.2, 0.0), {opponent_contesting}));
  EXPECT_EQ(model.possession_evidence(), Possession::None);  // a duel is nobody's ball

  // A teammate that says it has the ball, far from us, makes it ours while its word is fresh.
  WorldModel other(robot(1));
  other.integrate(observation(5.0, self, Eigen::Vector2d(1.0, 0.0)));
  TeammateReport report = ball_report(4, 5.0, {-1.5, 1.0});
  report.has_ball = true;
  other.integrate(report, 5.2);
  EXPECT_EQ(other.possession_evidence(), Possession::Ours);
  other.advance(6.1);
  EXPECT_EQ(other.possession_evidence(), Possession::None);
}

// A noisy camera puts an opponent at the ball at a distance that hovers around
// control_distance from frame to frame: the ball must stay theirs until it is clearly gone.
TEST(WorldModelTest, PossessionEvidenceHoldsWhileASeenDistanceOscillatesInsideTheDeadBand) {
  const Pose self{{0, 0}, 0};
  const Eigen::Vector2d ball(1.0, 0.0);
  // Seen distances of the opponent from the ball, frame after frame: gained at 0.25 m, then
  // hovering between control_distance (0.3 m) and release_distance (0.6 m).
  const std::vector<double> distances = {0.25, 0.45, 0.28, 0.55, 0.31, 0.58, 0.29, 0.4, 0.36};
  auto play = [&](const WorldModelConfig& config) {
    WorldModel model(config);
    std::vector<Possession> seen;
    for (std::size_t k = 0; k < distances.size(); ++k) {
      const RobotSighting opponent{1, 0, at({ball.x() + distances[k], 0.0})};
      model.integrate(observation(static_cast<double>(k) * kFrame, self, ball, {opponent}));
      seen.push_back(model.possession_evidence());
    }
    // Then clearly away from it: released.
    const RobotSighting gone{1, 0, at({ball.x() + 0.7, 0.0})};
    model.integrate(
        observation(static_cast<double>(distances.size()) * kFrame, self, ball, {gone}));
    seen.push_back(model.possession_evidence());
    return seen;
  };

  const std::vector<Possession> with_band = play(robot(1));
  for (std::size_t k = 0; k < distances.size(); ++k) {
    EXPECT_EQ(with_band[k], Possession::Theirs)
        << "frame " << k << ", seen " << distances[k] << " m from the ball";
  }
  EXPECT_EQ(with_band.back(), Possession::None) << "beyond release_distance the ball is free";

  // Without the dead band the same frames flip possession (what the band is for).
  WorldModelConfig no_band = robot(1);
  no_band.release_margin = 0;
  const std::vector<Possession> flicker = play(no_band);
  int flips = 0;
  for (std::size_t k = 1; k < distances.size(); ++k) flips += flicker[k] != flicker[k - 1];
  EXPECT_GE(flips, 5);
}

// Control is judged at the robot's and the ball's sizes: the legged figures are the 0.3 m and
// 0.6 m the world model was tuned with (exactly, so legged matches are unchanged), and a
// middle-size robot (0.25 m) touching its ball (0.11 m), 0.36 m centre to centre, has it.
TEST(WorldModelTest, ControlDistancesFollowTheRobotAndBallSizes) {
  const WorldModelConfig legged = robot(1);
  EXPECT_EQ(legged.control_distance(), 0.3);
  EXPECT_EQ(legged.release_distance(), 0.6);

  WorldModelConfig midsize = robot(1);
  midsize.robot_radius = 0.25;
  midsize.ball_radius = 0.11;
  const Eigen::Vector2d ball(1.0, 0.0);
  auto has_ball_at = [&](WorldModel& model, double k, double offset) {
    model.integrate(observation(k * kFrame, Pose{{ball.x() - offset, 0.0}, 0}, ball));
    return model.self_has_ball();
  };
  WorldModel mid(midsize);
  EXPECT_TRUE(has_ball_at(mid, 0, 0.365)) << "touching the ball";
  EXPECT_TRUE(has_ball_at(mid, 1, 0.7)) << "inside the dead band";
  EXPECT_FALSE(has_ball_at(mid, 2, 0.8)) << "beyond the release distance";
  EXPECT_FALSE(has_ball_at(mid, 3, 0.7)) << "not regained inside the dead band";
  // An AIBO as far from its ball is not touching it.
  WorldModel aibo(legged);
  EXPECT_FALSE(has_ball_at(aibo, 0, 0.365));
}

// This robot's own localisation jitters around the ball it stands at: it keeps the ball, tells
// its teammates so every time, and loses it only beyond release_distance.
TEST(WorldModelTest, OwnControlHoldsThroughLocalisationNoiseInsideTheDeadBand) {
  const Eigen::Vector2d ball(1.0, 0.0);
  WorldModel model(robot(2));
  const std::vector<double> offsets = {0.2, 0.48, 0.26, 0.57, 0.32, 0.41};
  for (std::size_t k = 0; k < offsets.size(); ++k) {
    const Pose self{{ball.x() - offsets[k], 0.0}, 0};
    // Only the pose estimate moves; the ball is seen at the same place.
    model.integrate(observation(static_cast<double>(k) * kFrame, self, ball));
    EXPECT_TRUE(model.self_has_ball()) << "frame " << k << ", " << offsets[k] << " m off";
    EXPECT_TRUE(model.report().has_ball);
    EXPECT_EQ(model.possession_evidence(), Possession::Ours);
  }
  model.integrate(observation(static_cast<double>(offsets.size()) * kFrame,
                              Pose{{ball.x() - 0.7, 0.0}, 0}, ball));
  EXPECT_FALSE(model.self_has_ball());
  EXPECT_EQ(model.possession_evidence(), Possession::None);
}

// --- the team's possession belief -------------------------------------------------------------

// Robot 2 sees an opponent take the ball; robot 3, beside it, sees the ball but not the
// opponent. Each hears the other's reports (10 Hz, 50 ms on the air). Their own views differ,
// their teammates' reports are the same: they must believe the same possession at every frame,
// and both come to believe the ball is theirs.
TEST(WorldModelTest, TeammatesWithDifferentViewsAgreeOnPossession) {
  const Eigen::Vector2d ball(1.0, 0.0);
  const RobotSighting opponent_at_ball{1, 0, at({1.15, 0.0})};
  WorldModel two(robot(2));
  WorldModel three(robot(3));
  struct InFlight {
    TeammateReport report;
    double arrives;
    WorldModel* to;
  };
  std::vector<InFlight> air;
  double next_report = 0;
  int theirs_frames = 0;
  for (int frame = 0; frame <= 60; ++frame) {
    const double t = frame * kFrame;
    const bool taken = t >= 0.5;  // the opponent reaches the ball
    two.integrate(observation(
        t, Pose{{0.0, 0.2}, 0}, ball,
        taken ? std::vector<RobotSighting>{opponent_at_ball} : std::vector<RobotSighting>{}));
    three.integrate(observation(t, Pose{{0.0, -0.2}, 0}, ball));
    std::erase_if(air, [&](const InFlight& m) {
      if (m.arrives > t) return false;
      m.to->integrate(m.report, t);
      return true;
    });
    if (t >= next_report - 1e-9) {
      air.push_back({two.report(), t + 0.05, &three});
      air.push_back({three.report(), t + 0.05, &two});
      next_report += 0.1;
    }
    EXPECT_EQ(two.possession(), three.possession()) << "at " << t << " s";
    theirs_frames += three.possession() == Possession::Theirs;
  }
  EXPECT_EQ(two.possession(), Possession::Theirs);
  EXPECT_GT(theirs_frames, 20) << "robot 3 never took robot 2's word for it";
}

// One frame with a bad pose estimate puts this robot 0.8 m from the ball it dribbles (beyond
// release_distance), the next frame it is at the ball again: its own control drops for a frame,
// the team's belief does not.
TEST(WorldModelTest, PossessionDoesNotFlipOnOneNoisyFrame) {
  const Eigen::Vector2d ball(1.0, 0.0);
  WorldModel model(robot(2));
  std::vector<Possession> seen;
  for (int frame = 0; frame < 40; ++frame) {
    const double offset = frame == 25 ? 0.8 : 0.2;
    model.integrate(observation(frame * kFrame, Pose{{ball.x() - offset, 0.0}, 0}, ball));
    if (frame == 25) {
      EXPECT_FALSE(model.self_has_ball());
    }
    seen.push_back(model.possession());
  }
  // Ours once the control has held for possession_hold (0.3 s, 9 frames), and from then on.
  for (std::size_t k = 10; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k], Possession::Ours) << "frame " << k;
  }
  EXPECT_EQ(seen.front(), Possession::None) << "a belief that moved before the evidence held";
}

// A teammate's word goes stale when its reports stop (lost, or it crashed): the belief it made
// lasts until the report is older than teammate_timeout, then goes after possession_hold.
TEST(WorldModelTest, PossessionFromATeammateFadesWhenItsReportsStop) {
  WorldModel model(robot(1));
  const Pose self{{-2.0, 0.0}, 0};
  TeammateReport report = ball_report(4, 5.0, {1.5, 1.0});
  report.has_ball = true;
  report.has_ball_since = 4.0;  // it has had the ball for a second already
  model.integrate(observation(5.0, self, std::nullopt));
  model.integrate(report, 5.05);
  EXPECT_EQ(model.possession(), Possession::Ours) << "the evidence has held since 4.0 s";
  model.advance(5.9);
  EXPECT_EQ(model.possession(), Possession::Ours);
  model.advance(6.1);  // the report is 1.1 s old: stale since 6.0 s
  EXPECT_EQ(model.possession_evidence(), Possession::None);
  EXPECT_EQ(model.possession(), Possession::Ours);
  model.advance(6.31);
  EXPECT_EQ(model.possession(), Possession::None);
}

// This robot's report carries its own evidence and since when, never what it heard.
TEST(WorldModelTest, ReportsCarryOwnPossessionEvidenceAndItsStart) {
  const Eigen::Vector2d ball(1.0, 0.0);
  WorldModel model(robot(2));
  model.integrate(
      observation(1.0, Pose{{0.0, 0.0}, 0}, ball, {RobotSighting{1, 0, at({1.1, 0.0})}}));
  model.integrate(
      observation(1.5, Pose{{0.0, 0.0}, 0}, ball, {RobotSighting{1, 0, at({1.1, 0.0})}}));
  TeammateReport heard = ball_report(3, 1.5, ball);
  heard.has_ball = true;
  heard.has_ball_since = 1.2;
  model.integrate(heard, 1.5);
  const TeammateReport mine = model.report();
  EXPECT_TRUE(mine.opponent_has_ball);
  EXPECT_DOUBLE_EQ(mine.opponent_has_ball_since, 1.0);
  EXPECT_FALSE(mine.has_ball) << "a teammate's control is not this robot's to report";
  EXPECT_EQ(model.possession_evidence(), Possession::None) << "a duel is nobody's ball";
}

TEST(WorldModelTest, SeenRobotsAreTrackedDecayAndAreForgotten) {
  WorldModel model(robot(1));
  const Pose self{{0, 0}, 0};
  for (int frame = 0; frame <= 30; ++frame) {
    const double t = frame * kFrame;
    const RobotSighting opponent{1, 0, at({1.0 + 0.3 * t, 0.5})};  // walking at 0.3 m/s
    const RobotSighting teammate{0, 0, at({1.5, -0.5})};
    model.integrate(observation(t, self, std::nullopt, {opponent, teammate}));
  }
  ASSERT_EQ(model.opponents().size(), 1u);
  EXPECT_EQ(model.opponents()[0].sightings, 31);
  EXPECT_NEAR(model.opponents()[0].position.x(), 1.3, 1e-9);
  EXPECT_EQ(model.seen_teammates().size(), 1u);

  model.advance(1.0 + 1.0);  // one decay time after the last sighting
  ASSERT_EQ(model.opponents().size(), 1u);
  EXPECT_NEAR(model.confidence(model.opponents()[0]), std::exp(-1.0), 1e-9);
  model.advance(1.0 + 3.1);  // past robot_forget_after
  EXPECT_TRUE(model.opponents().empty());
  EXPECT_TRUE(model.seen_teammates().empty());
}

TEST(WorldModelTest, TimeToBallAddsTurningToTravel) {
  WorldModel model(robot(1));
  model.integrate(observation(0.0, {{0, 0}, 0}, Eigen::Vector2d(2.0, 0.0)));
  const Pose facing{{0, 0}, 0};
  const Pose away{{0, 0}, std::numbers::pi};
  EXPECT_NEAR(model.time_to_ball(facing, 0.5, 2.0), 4.0, 0.01);
  EXPECT_NEAR(model.time_to_ball(away, 0.5, 2.0), 4.0 + std::numbers::pi / 2.0, 0.01);
  EXPECT_LT(model.time_to_ball({{1.5, 0}, 0}, 0.5, 2.0), model.time_to_ball(facing, 0.5, 2.0));
}

// No agent reads the true world state (ARCHITECTURE.md). The world model's sources never include
// the true view or the camera that reads it; only observations and reports come in.
TEST(WorldModelTest, NeverIncludesTheTrueWorld) {
  const std::filesystem::path folder = std::filesystem::path(HUDDLE_SOURCE_DIR) / "sim" / "world";
  int scanned = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const auto extension = entry.path().extension();
    if (extension != ".h" && extension != ".cpp") continue;
    std::ifstream file(entry.path());
    std::stringstream text;
    text << file.rdbuf();
    EXPECT_EQ(text.str().find("sim/perception/true_world_view.h"), std::string::npos)
        << entry.path().filename();
    EXPECT_EQ(text.str().find("sim/perception/camera.h"), std::string::npos)
        << entry.path().filename();
    EXPECT_EQ(text.str().find("sim/physics/"), std::string::npos) << entry.path().filename();
    ++scanned;
  }
  EXPECT_GE(scanned, 2);
}

}  // namespace
}  // namespace huddle::sim::world
