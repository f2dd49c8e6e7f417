// An agent's belief about the match: its own pose, the ball, its teammates and the robots it
// has seen, built only from its own Observations and its teammates' reports. Pure belief: this
// header reaches no true state (it includes perception's Observation, never TrueWorldView), and
// nothing here knows the network or physics.
//
// The ball runs in two constant-velocity Kalman filters. The *own* filter hears only this
// robot's camera and is what the robot tells its teammates; the *fused* filter also hears the
// teammates and is what the robot believes. Sharing only own-camera estimates keeps a robot's
// information from echoing back to it through a teammate as if it were new.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "sim/perception/observation.h"
#include "sim/perception/pose.h"
#include "sim/world/ball_filter.h"

namespace huddle::sim::world {

using perception::Pose;

// Robots tracked per colour: more than a team fields (a match plays at most six a side), so a
// full list means stale duplicates, and the stalest one makes way. Each sighting is matched
// against every track at every decision, so the bound is also what association costs.
inline constexpr std::size_t kMaxTracks = 8;

// Who controls the ball, as one agent believes; the values match ir::PossessionValue.
enum class Possession : std::uint8_t { None = 0, Ours = 1, Theirs = 2 };

// What a robot tells its teammates about itself and the ball. The coordination runtime embeds
// it in its message payload; every field is the sender's own knowledge (never what it heard, so
// that nothing echoes back to its source as if it were new evidence).
struct TeammateReport {
  int sender = 1;      // robot number
  double sent_at = 0;  // s, match time when the sender made the report
  Pose pose;           // the sender's own pose estimate
  // Whether the ball fields carry a sighting: false when the sender has not seen the ball
  // itself within its `ball_lost_after`.
  bool ball_seen = false;
  Eigen::Vector2d ball_position = Eigen::Vector2d::Zero();  // m, own-camera estimate at sent_at
  Eigen::Vector2d ball_velocity = Eigen::Vector2d::Zero();  // m/s
  Eigen::Matrix2d ball_covariance = Eigen::Matrix2d::Identity();  // m², of ball_position
  double ball_age = 0;  // s, from the sender's last own sighting to sent_at
  // The sender's evidence for the team's possession belief (WorldModel::possession()), each
  // with the match time it last changed, so that every receiver times the evidence from when it
  // began, not from when the radio brought it: teammates who hear each other then agree.
  bool has_ball = false;               // the sender believes it controls the ball
  double has_ball_since = 0;           // s
  bool opponent_has_ball = false;      // its own camera shows an opponent controlling the ball
  double opponent_has_ball_since = 0;  // s
};

struct WorldModelConfig {
  int team = 0;  // this robot's team and number
  int number = 1;
  int team_size = 4;                     // robots in the team, numbered 1..team_size
  Eigen::Vector2d field_size{6.0, 4.0};  // m, from the rules; an unseen ball stays inside it
  // m²/s³, the ball filter's process noise (see BallFilter): over a second unseen, about
  // 0.7 m/s of velocity and 0.4 m of position the constant-velocity model cannot explain
  // (friction, bumps). Lower trusts the model more; kicks are caught by the gate below.
  double ball_process_noise = 0.5;
  // m/s, velocity stddev of a ball first seen or seen somewhere unexpected.
  double ball_initial_velocity_stddev = 1.0;
  // m/s: a teammate's report, extrapolated along its velocity to now, is trusted less the older
  // it is; its position stddev grows by this much per second of age (time since it was made,
  // on this robot's clock). A fresh report counts fully, one 2 s old adds (2 x this)² m².
  double report_drift_speed = 0.5;
  // Squared Mahalanobis distance beyond which a measurement contradicts the belief (chi-squared,
  // 2 degrees of freedom, 0.999). An own sighting past it resets the filter (the ball was kicked
  // or placed); a teammate's report past it is ignored (our own eyes win).
  double innovation_gate = 13.8;
  double ball_lost_after = 3.0;       // s without a sighting or accepted report: ball unknown
  double teammate_timeout = 1.0;      // s: a teammate is heard from within this (COMM_TIMEOUT)
  double robot_decay = 1.0;           // s, time constant of a robot sighting's confidence
  double robot_forget_after = 3.0;    // s after its last sighting a seen robot is dropped
  double association_distance = 0.5;  // m: a sighting this close to a track updates it
  // m, the robot's radius and the ball's, from the rules (physics::RobotSpec and BallSpec; the
  // agent sets them): a robot touches the ball with their centres this far apart. Every robot
  // of a profile is this size (the middle-size goalkeeper too), so an opponent track's control is
  // judged by the same distances. The defaults are the legged profile's.
  double robot_radius = 0.15;
  double ball_radius = 0.0425;
  // m beyond contact, robot centre to ball: within it, a robot gains the ball. About the reach of
  // a kick or a dribble plus a few centimetres of the camera's noise in the ball's distance; on
  // the legged field it gives the 0.3 m the legged world model was tuned with.
  double control_margin = 0.1075;
  // m beyond control_distance(), robot centre to ball: a robot that has the ball (this one, or an
  // opponent track) keeps it until the ball is farther than control_distance() plus this. The
  // dead band is the hysteresis of a real world model: the distance is the difference of two
  // estimates (the robot's pose or a sighting, and the ball), each with 0.1-0.15 m of noise drawn
  // afresh at every camera frame, so it scatters by about 0.15 m; a robot standing at the ball
  // would otherwise gain and lose it frame by frame, and with it the team's possession, play and
  // roles (Clockwork Orange changed roles every 0.03-0.08 s without it). Two standard
  // deviations; both profiles' localisation is that noisy. Negative counts as 0 (no dead band).
  double release_margin = 0.3;
  // m, robot centre to ball: within it, a robot gains the ball (legged: 0.3 m, midsize 0.4675 m).
  double control_distance() const { return robot_radius + ball_radius + control_margin; }
  // m, robot centre to ball: beyond it, a robot that had the ball has lost it (legged: 0.6 m,
  // midsize 0.7675 m).
  double release_distance() const {
    return control_distance() + (release_margin > 0 ? release_margin : 0.0);
  }
  double possession_memory = 0.5;  // s: an opponent seen this recently can hold the ball
  // s: the team's possession belief takes a new value only once the team's evidence for it has
  // held this long (WorldModel::possession()). The evidence is distances at the edge of the
  // control dead band, judged by robots with different noise, and a duel at the ball makes it
  // flicker between Ours, None and Theirs; the team's strategy follows it (Spaan et al. §4.1),
  // so unheld the field players disagree and flip roles. 0.3 s is the radio's report period
  // plus its latency twice over: every teammate has heard the evidence before the belief moves,
  // and it is short against the paper's time between role changes. 0: no hold.
  double possession_hold = 0.3;
};

// Spaan et al.'s "time a robot expects it needs to reach the ball" (their F_m's first measure):
// straight-line distance at `max_speed` (m/s) plus turning to face the target at
// `max_turn_rate` (rad/s).
double time_to_reach(const Pose& pose, const Eigen::Vector2d& target, double max_speed,
                     double max_turn_rate);

struct BallBelief {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();    // m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();    // m/s
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  // of (x, y, vx, vy)
  bool known = false;        // evidence (own sighting or accepted report) within ball_lost_after
  double last_seen = 0;      // s, last own sighting; -infinity if never
  double last_evidence = 0;  // s, last own sighting or accepted report; -infinity if never
  // m, the position's uncertainty as one number: sqrt of the mean of its two variances.
  double position_stddev() const { return std::sqrt(covariance.topLeftCorner<2, 2>().trace() / 2); }
};

struct TeammateBelief {
  int number = 0;
  bool reported = false;   // ever heard from; the rest is meaningful only then
  Pose pose;               // as last reported
  double reported_at = 0;  // s, when the last report was made (its sent_at)
  double heard_at = 0;     // s, when it reached us (own clock)
  // Its possession evidence as last reported (TeammateReport).
  bool has_ball = false;
  double has_ball_since = 0;  // s
  bool opponent_has_ball = false;
  double opponent_has_ball_since = 0;  // s
};

// A robot seen by the camera (teammate or opponent: the colour tells, the number rarely does).
struct RobotTrack {
  int team = 0;
  int number = 0;                                      // 0: not identified
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m, at the last sighting
  double last_seen = 0;                                // s
  int sightings = 0;
  // Opponents: the track held the ball at its last update (gained within control_distance(),
  // kept within release_distance(); WorldModelConfig).
  bool controls_ball = false;
};

class WorldModel {
 public:
  explicit WorldModel(const WorldModelConfig& config);

  // Moves the belief to `now` (s): the ball is predicted, sightings decay. Time never runs
  // backwards: an earlier `now` is ignored.
  void advance(double now);
  // Takes in what the robot perceived, at the observation's time.
  void integrate(const perception::Observation& observation);
  // Takes in a teammate's report, received at `received_at` (s, own clock). Reports from this
  // robot itself or from numbers outside the team change nothing; one made before a report
  // already heard from the same sender only shows that the sender is still heard from.
  void integrate(const TeammateReport& report, double received_at);

  // What this robot tells its teammates now: own pose, own-camera ball estimate, possession.
  TeammateReport report() const;

  double time() const { return time_; }
  const WorldModelConfig& config() const { return config_; }
  const Pose& self_pose() const { return self_pose_; }
  BallBelief ball() const;
  bool ball_known() const;
  // The own-camera estimate only (what report() shares).
  BallBelief own_ball() const;

  // Every teammate's last report, indexed by number - 1; this robot's own entry stays
  // unreported.
  std::span<const TeammateBelief> teammates() const { return teammates_; }
  // True for this robot itself; for a teammate, a report reached us within teammate_timeout.
  bool heard_from(int number) const;
  // s since the teammate's last report was made; +infinity if it never was; 0 for self.
  double staleness(int number) const;

  std::span<const RobotTrack> opponents() const { return opponents_; }
  // How much a track is still to be believed: exp(-age / robot_decay), 1 just after a
  // sighting. Computed when asked (nothing in the agent reads it every tick).
  double confidence(const RobotTrack& track) const;
  std::span<const RobotTrack> seen_teammates() const { return seen_teammates_; }

  // The ball is known and this robot controls it: it came within control_distance() of this
  // robot's own pose estimate and has not since been farther than release_distance() (the
  // hysteresis is updated at each observation and accepted report).
  bool self_has_ball() const;
  // This robot's own evidence about an opponent: the ball is known and an opponent track seen
  // within possession_memory controls it (came within control_distance(), not since beyond
  // release_distance()). What report() tells the teammates as opponent_has_ball.
  bool opponent_has_ball() const;
  // The team's evidence now, fused from this robot's own evidence and each teammate's last
  // report while it is younger than teammate_timeout (an older one is stale and counts for
  // nothing). Ours: a robot of the team says it has the ball; Theirs: a robot of the team sees
  // an opponent control it. Both or neither: None (a contested ball is nobody's).
  Possession possession_evidence() const;
  // The team's possession belief: possession_evidence() once it has held for possession_hold,
  // timed from when the robots whose word makes it began to say so (their reports carry the
  // time), so that teammates who hear each other change their belief at the same moment; until
  // then the previous belief. Starts as None.
  Possession possession() const { return possession_; }
  // time_to_reach() from `pose` to the believed ball.
  double time_to_ball(const Pose& pose, double max_speed, double max_turn_rate) const;

 private:
  void integrate_own_sighting(const perception::Sighting& ball);
  void integrate_robots(const perception::Observation& observation);
  const TeammateBelief& teammate(int number) const;
  // Moves this robot's and each opponent track's ball control through the dead band
  // (WorldModelConfig::release_distance()) after the ball, the pose or a track has changed.
  void update_control();
  // Fuses the ball estimate of teammate `index`'s report, unless it is old news or contradicts
  // the belief.
  void fuse_reported_ball(const TeammateReport& report, std::size_t index);
  // Brings the own evidence's change times and the team's possession belief up to now; called
  // after everything that changes the evidence or the time.
  void update_possession();
  // The team's evidence and the match time since which it has been what it is.
  struct TimedPossession {
    Possession value = Possession::None;
    double since = 0;  // s
  };
  TimedPossession timed_evidence() const;

  WorldModelConfig config_;
  double time_ = 0;
  Pose self_pose_;
  BallFilter fused_;
  BallFilter own_;
  double last_seen_;
  double last_evidence_;
  std::vector<TeammateBelief> teammates_;
  // Per teammate, the time of the last sighting of theirs we fused (sent_at - ball_age), so that
  // a report repeating an old sighting is not fused twice.
  std::vector<double> fused_sighting_at_;
  std::vector<RobotTrack> opponents_;       // capacity kMaxTracks, reserved once
  std::vector<RobotTrack> seen_teammates_;  // capacity kMaxTracks, reserved once
  bool self_control_ = false;               // ball control as of the last update_control()
  // This robot's own evidence as of the last update_possession(), and since when (s).
  bool own_has_ball_ = false;
  double own_has_ball_since_;
  bool own_opponent_ = false;
  double own_opponent_since_;
  Possession possession_ = Possession::None;  // the team's belief
};

}  // namespace huddle::sim::world
