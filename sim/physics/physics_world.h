// The physical match: field, goals, posts, robots and ball in a top-down Box2D world with zero
// gravity and a fixed step. This is the only door to Box2D: nothing here exposes a Box2D type,
// and nothing outside sim/physics/ includes it.
//
// Conventions: metres, seconds, radians; origin at the centre spot. The home team (team 0)
// defends the goal at negative x and the away team (team 1) the goal at positive x for the whole
// match (teams keep their ends at halftime).
//
// Box2D keeps positions and velocities in single precision: what is placed reads back rounded to
// float (about 1e-7 relative), and states are exact only in that sense.
//
// Deterministic: the same profile, placements and commands give the same trajectory bit for bit
// (Box2D is deterministic; our own arithmetic is built with -ffp-contract=off and iterates in a
// fixed order). Events are collected during a step and polled afterwards, never called back.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "sim/common/robot.h"
#include "sim/physics/body_observer.h"
#include "sim/physics/profile.h"

namespace huddle::sim::physics {

using sim::kAway;
using sim::kHome;

// +1 for the home team (it attacks towards positive x), -1 for the away team.
constexpr double attack_direction(int team) { return team == kHome ? 1.0 : -1.0; }
constexpr int other_team(int team) { return 1 - team; }

using sim::MotionCommand;
using sim::Pose;
using sim::RobotId;

struct RobotState {
  RobotId id;
  Pose pose;
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
  double turn_rate = 0;                                // rad/s
  bool active = false;     // on the field (false: penalised, crashed or taken off)
  bool dribbling = false;  // held the ball in front of it during the last step
};

struct BallState {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // m
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // m/s
};

// The true state of the world after a step, as the match runner hands it to perception and the
// match log. Plain data.
struct WorldSnapshot {
  double time = 0;  // s, physics time
  BallState ball;
  std::vector<RobotState> robots;  // every robot added, in (team, number) order
};

enum class PhysicsEventKind : std::uint8_t {
  BallInGoal,   // the whole ball crossed a goal line between the posts; `goal_team` conceded
  BallHitPost,  // the ball began touching a post of `goal_team`'s goal; `point` = post centre
  BallOut,      // the whole ball crossed `line` outside the goal; `point` = where, on the line
  BallTouched,  // `robot` began touching the ball
  BallKicked,   // `robot` kicked the ball
};

enum class BoundaryLine : std::uint8_t { Touchline, GoalLine };

struct PhysicsEvent {
  PhysicsEventKind kind = PhysicsEventKind::BallTouched;
  double time = 0;     // s, physics time at the end of the step in which it happened
  int goal_team = -1;  // BallInGoal, BallHitPost, BallOut over a goal line: the team defending it
  RobotId robot;       // BallTouched, BallKicked
  BoundaryLine line = BoundaryLine::Touchline;      // BallOut
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // m, see the kinds
};

class PhysicsWorld {
 public:
  // The world keeps its own copy of the profile. Builds the field, goals and ball (at the centre
  // spot, at rest); robots are added with add_robot. With an `observer` (which must outlive the
  // world), everything done to the bodies is reported to it from the start, for a benchmark to
  // record and replay in a bare Box2D world (physics_recording.h); it changes nothing in the
  // simulation.
  explicit PhysicsWorld(const Profile& profile, BodyObserver* observer = nullptr);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;
  PhysicsWorld(PhysicsWorld&&) noexcept;
  PhysicsWorld& operator=(PhysicsWorld&&) noexcept;

  const Profile& profile() const;

  // Adds an active robot at rest. Throws std::invalid_argument for a team other than 0 or 1, a
  // number outside 1..team_size, or an id already added (these are bugs in the caller).
  void add_robot(RobotId id, const Pose& pose);
  bool has_robot(RobotId id) const;
  // Every robot added, in (team, number) order.
  std::span<const RobotId> robots() const;

  // The command applies from the next step on. Non-finite numbers count as zero. Ignored while
  // the robot is inactive. Throws std::out_of_range for an id never added (as do the other
  // per-robot calls).
  void set_command(RobotId id, const MotionCommand& command);

  // Advances the world by one Profile::step_seconds.
  void step();

  RobotState robot_state(RobotId id) const;
  // Where the robot is (robot_state(id).pose.position, without the rest): the referee's rules
  // read it for every robot at every step.
  Eigen::Vector2d robot_position(RobotId id) const;
  BallState ball_state() const;
  // The true state of everything, into `out` (its storage is reused: no allocation once sized).
  void snapshot(WorldSnapshot& out) const;
  WorldSnapshot snapshot() const;

  // Teleports (the referee's hands): the ball or robot is put there, at the given velocity or at
  // rest, and a ball put back in the field can leave it again (a new BallOut or BallInGoal).
  void place_ball(const Eigen::Vector2d& position,
                  const Eigen::Vector2d& velocity = Eigen::Vector2d::Zero());
  void place_robot(RobotId id, const Pose& pose);
  // An inactive robot has left the field: its body takes no part in the simulation and its
  // command is cleared. It stays where it was until placed again.
  void set_robot_active(RobotId id, bool active);

  double time() const;         // s, steps() * step_seconds
  std::int64_t steps() const;  // steps taken since construction

  // The events of every step since the last poll, in the order they happened. The reference is
  // valid until the next call; the storage is reused, so steady-state stepping never allocates.
  const std::vector<PhysicsEvent>& poll_events();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace huddle::sim::physics
