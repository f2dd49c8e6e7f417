#include "sim/world/world_model.h"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>

namespace huddle::sim::world {

namespace {

constexpr double kNever = -std::numeric_limits<double>::infinity();
// m beyond the field lines an unseen ball may still be believed to be (it rolls a little past
// a line before the referee calls it out).
constexpr double kBallMargin = 0.3;

}  // namespace

double time_to_reach(const Pose& pose, const Eigen::Vector2d& target, double max_speed,
                     double max_turn_rate) {
  if (!(max_speed > 0) || !(max_turn_rate > 0)) return std::numeric_limits<double>::infinity();
  const Eigen::Vector2d offset = target - pose.position;
  const double distance = offset.norm();
  // Within a millimetre the direction means nothing, and the robot is already there.
  const double turn =
      distance > 1e-3
          ? std::abs(perception::wrap_angle(std::atan2(offset.y(), offset.x()) - pose.heading))
          : 0.0;
  return distance / max_speed + turn / max_turn_rate;
}

WorldModel::WorldModel(const WorldModelConfig& config)
    : config_(config),
      fused_(config.ball_process_noise, Eigen::Vector2d::Zero(), config.field_size.x() / 2,
             config.ball_initial_velocity_stddev),
      own_(fused_),
      last_seen_(kNever),
      last_evidence_(kNever),
      own_has_ball_since_(kNever),
      own_opponent_since_(kNever) {
  if (config_.team_size < 1 || config_.number < 1 || config_.number > config_.team_size) {
    throw std::invalid_argument("robot " + std::to_string(config_.number) +
                                " is not in a team of " + std::to_string(config_.team_size));
  }
  teammates_.resize(static_cast<std::size_t>(config_.team_size));
  for (int n = 1; n <= config_.team_size; ++n) {
    teammates_[static_cast<std::size_t>(n - 1)].number = n;
  }
  fused_sighting_at_.assign(teammates_.size(), kNever);
  opponents_.reserve(kMaxTracks);
  seen_teammates_.reserve(kMaxTracks);
}

void WorldModel::advance(double now) {
  if (!(now > time_)) return;
  const double dt = now - time_;
  time_ = now;
  const Eigen::Vector2d half_extent =
      config_.field_size / 2 + Eigen::Vector2d::Constant(kBallMargin);
  for (BallFilter* filter : {&fused_, &own_}) {
    filter->predict(dt);
    filter->clamp(half_extent);
  }
  for (auto* tracks : {&opponents_, &seen_teammates_}) {
    std::erase_if(*tracks, [&](const RobotTrack& track) {
      return now - track.last_seen > config_.robot_forget_after;
    });
  }
  // Time alone changes evidence: the ball is lost, an opponent unseen too long, a teammate's
  // report goes stale, a new value has held long enough.
  update_possession();
}

double WorldModel::confidence(const RobotTrack& track) const {
  return std::exp(-(time_ - track.last_seen) / config_.robot_decay);
}

void WorldModel::integrate(const perception::Observation& observation) {
  advance(observation.time);
  self_pose_ = observation.self;
  if (observation.ball) integrate_own_sighting(*observation.ball);
  integrate_robots(observation);
  update_control();
  update_possession();
}

void WorldModel::update_control() {
  // Only the positions move control: that the ball is unknown, or an opponent unseen for too
  // long, is checked when possession is read, because it changes with time alone.
  const Eigen::Vector2d ball = fused_.position();
  // Squared distances: the same comparisons without a square root per robot and decision.
  const double control = config_.control_distance();
  const double control_sq = control * control;
  const double release = config_.release_distance();
  const double release_sq = release * release;
  auto holds = [&](bool held, const Eigen::Vector2d& at) {
    const double distance_sq = (at - ball).squaredNorm();
    return distance_sq <= control_sq || (held && distance_sq <= release_sq);
  };
  const bool known = ball_known();
  self_control_ = known && holds(self_control_, self_pose_.position);
  for (RobotTrack& track : opponents_) {
    track.controls_ball = known && time_ - track.last_seen <= config_.possession_memory &&
                          holds(track.controls_ball, track.position);
  }
}

void WorldModel::integrate_own_sighting(const perception::Sighting& ball) {
  for (BallFilter* filter : {&fused_, &own_}) {
    if (filter->distance_squared(ball.position, ball.covariance) > config_.innovation_gate) {
      filter->reset(ball.position, ball.covariance, config_.ball_initial_velocity_stddev);
    } else {
      filter->update(ball.position, ball.covariance);
    }
  }
  last_seen_ = time_;
  last_evidence_ = time_;
}

void WorldModel::integrate_robots(const perception::Observation& observation) {
  std::array<bool, kMaxTracks> opponent_matched{};
  std::array<bool, kMaxTracks> teammate_matched{};
  for (const perception::RobotSighting& seen : observation.robots) {
    const bool ours = seen.team == config_.team;
    std::vector<RobotTrack>& tracks = ours ? seen_teammates_ : opponents_;
    std::array<bool, kMaxTracks>& matched = ours ? teammate_matched : opponent_matched;
    const Eigen::Vector2d& at = seen.sighting.position;

    // The nearest track not yet claimed by this observation, within the association distance
    // (compared squared: no square root per track and sighting).
    std::size_t best = tracks.size();
    double best_distance_sq = config_.association_distance * config_.association_distance;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      const double distance_sq = (tracks[i].position - at).squaredNorm();
      if (!matched[i] && distance_sq <= best_distance_sq) {
        best = i;
        best_distance_sq = distance_sq;
      }
    }
    if (best == tracks.size()) {
      if (tracks.size() < kMaxTracks) {
        tracks.push_back(RobotTrack{seen.team, 0, at, time_, 0, false});
      } else {
        const auto stalest = std::min_element(
            tracks.begin(), tracks.end(),
            [](const RobotTrack& a, const RobotTrack& b) { return a.last_seen < b.last_seen; });
        best = static_cast<std::size_t>(stalest - tracks.begin());
        *stalest = RobotTrack{seen.team, 0, at, time_, 0, false};
      }
    }
    RobotTrack& track = tracks[best];
    matched[best] = true;
    track.position = at;
    track.last_seen = time_;
    ++track.sightings;
    if (seen.number != 0) track.number = seen.number;
  }
}

void WorldModel::integrate(const TeammateReport& report, double received_at) {
  advance(received_at);
  if (report.sender == config_.number || report.sender < 1 || report.sender > config_.team_size) {
    return;
  }
  const auto index = static_cast<std::size_t>(report.sender - 1);
  TeammateBelief& teammate = teammates_[index];
  // Any message proves the teammate is alive; only a newer one says where it is.
  const bool overtaken = teammate.reported && report.sent_at < teammate.reported_at;
  teammate.heard_at = time_;
  if (overtaken) return;
  teammate.reported = true;
  teammate.pose = report.pose;
  teammate.reported_at = report.sent_at;
  // A change cannot have happened after the report was made: a sender whose clock claims so is
  // believed only up to its report's time.
  teammate.has_ball = report.has_ball;
  teammate.has_ball_since = std::min(report.has_ball_since, report.sent_at);
  teammate.opponent_has_ball = report.opponent_has_ball;
  teammate.opponent_has_ball_since = std::min(report.opponent_has_ball_since, report.sent_at);
  fuse_reported_ball(report, index);
  update_possession();
}

void WorldModel::fuse_reported_ball(const TeammateReport& report, std::size_t index) {
  if (!report.ball_seen) return;
  const double sighting_at = report.sent_at - report.ball_age;
  if (sighting_at <= fused_sighting_at_[index]) return;  // nothing we have not fused already
  const double age = std::max(0.0, time_ - report.sent_at);
  const Eigen::Vector2d z = report.ball_position + age * report.ball_velocity;
  const double drift = config_.report_drift_speed * age;
  const Eigen::Matrix2d r = report.ball_covariance + drift * drift * Eigen::Matrix2d::Identity();
  if (fused_.distance_squared(z, r) > config_.innovation_gate) return;
  fused_.update(z, r);
  fused_sighting_at_[index] = sighting_at;
  last_evidence_ = std::max(last_evidence_, sighting_at);
  update_control();
}

TeammateReport WorldModel::report() const {
  TeammateReport r;
  r.sender = config_.number;
  r.sent_at = time_;
  r.pose = self_pose_;
  r.ball_seen = time_ - last_seen_ <= config_.ball_lost_after;
  if (r.ball_seen) {
    r.ball_position = own_.position();
    r.ball_velocity = own_.velocity();
    r.ball_covariance = own_.position_covariance();
    r.ball_age = time_ - last_seen_;
  }
  r.has_ball = own_has_ball_;
  r.has_ball_since = own_has_ball_since_;
  r.opponent_has_ball = own_opponent_;
  r.opponent_has_ball_since = own_opponent_since_;
  return r;
}

BallBelief WorldModel::ball() const {
  return {fused_.position(), fused_.velocity(), fused_.covariance(),
          ball_known(),      last_seen_,        last_evidence_};
}

bool WorldModel::ball_known() const { return time_ - last_evidence_ <= config_.ball_lost_after; }

BallBelief WorldModel::own_ball() const {
  return {own_.position(),   own_.velocity(),
          own_.covariance(), time_ - last_seen_ <= config_.ball_lost_after,
          last_seen_,        last_seen_};
}

const TeammateBelief& WorldModel::teammate(int number) const {
  if (number < 1 || number > config_.team_size) {
    throw std::out_of_range("no robot " + std::to_string(number) + " in a team of " +
                            std::to_string(config_.team_size));
  }
  return teammates_[static_cast<std::size_t>(number - 1)];
}

bool WorldModel::heard_from(int number) const {
  const TeammateBelief& t = teammate(number);
  if (number == config_.number) return true;
  return t.reported && time_ - t.heard_at <= config_.teammate_timeout;
}

double WorldModel::staleness(int number) const {
  const TeammateBelief& t = teammate(number);
  if (number == config_.number) return 0;
  return t.reported ? time_ - t.reported_at : std::numeric_limits<double>::infinity();
}

bool WorldModel::self_has_ball() const { return self_control_ && ball_known(); }

bool WorldModel::opponent_has_ball() const {
  if (!ball_known()) return false;
  return std::any_of(opponents_.begin(), opponents_.end(), [&](const RobotTrack& track) {
    return track.controls_ball && time_ - track.last_seen <= config_.possession_memory;
  });
}

namespace {

// One side's evidence (ours: "I have the ball"; theirs: "I see an opponent have it") over the
// robots of the team, and since when it has had its value. It is true while any robot says so,
// so it has been true since the earliest start among those saying so now; false, since the
// last of them stopped (or its word went stale).
struct Side {
  bool any = false;
  double true_since = std::numeric_limits<double>::infinity();
  double false_since = kNever;
  void add(bool says, double since) {
    if (says) {
      any = true;
      true_since = std::min(true_since, since);
    } else {
      false_since = std::max(false_since, since);
    }
  }
  double since() const { return any ? true_since : false_since; }
};

}  // namespace

WorldModel::TimedPossession WorldModel::timed_evidence() const {
  Side ours;
  Side theirs;
  ours.add(own_has_ball_, own_has_ball_since_);
  theirs.add(own_opponent_, own_opponent_since_);
  for (const TeammateBelief& t : teammates_) {
    if (!t.reported || t.number == config_.number) continue;
    if (staleness(t.number) <= config_.teammate_timeout) {
      ours.add(t.has_ball, t.has_ball_since);
      theirs.add(t.opponent_has_ball, t.opponent_has_ball_since);
    } else {
      // A stale report says nothing now; what it said stopped counting when it went stale.
      const double stale_at = t.reported_at + config_.teammate_timeout;
      if (t.has_ball) ours.add(false, stale_at);
      if (t.opponent_has_ball) theirs.add(false, stale_at);
    }
  }
  TimedPossession evidence;
  if (ours.any != theirs.any) evidence.value = ours.any ? Possession::Ours : Possession::Theirs;
  // Each side has kept its value since its own time, so the pair since the later of the two.
  evidence.since = std::max(ours.since(), theirs.since());
  return evidence;
}

Possession WorldModel::possession_evidence() const { return timed_evidence().value; }

void WorldModel::update_possession() {
  const bool has_ball = self_has_ball();
  if (has_ball != own_has_ball_) {
    own_has_ball_ = has_ball;
    own_has_ball_since_ = time_;
  }
  const bool opponent = opponent_has_ball();
  if (opponent != own_opponent_) {
    own_opponent_ = opponent;
    own_opponent_since_ = time_;
  }
  const TimedPossession evidence = timed_evidence();
  if (evidence.value != possession_ && time_ - evidence.since >= config_.possession_hold) {
    possession_ = evidence.value;
  }
}

double WorldModel::time_to_ball(const Pose& pose, double max_speed, double max_turn_rate) const {
  return time_to_reach(pose, fused_.position(), max_speed, max_turn_rate);
}

}  // namespace huddle::sim::world
