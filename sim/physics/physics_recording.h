// What a PhysicsWorld did to its Box2D bodies, in order, so that a bare b2World built by the same
// code (sim/physics/internal) can be put through exactly the same motions afterwards
// (replay_box2d_steps_per_second and compare_replay in raw_box2d_bench.h). This is how the match
// benchmark measures "raw Box2D stepping the same bodies": the bodies doing what they did in the
// match (clustered at the ball, pushing each other), not a scripted drive.
//
// A PhysicsRecorder, the BodyObserver (body_observer.h) a PhysicsWorld is constructed with,
// fills the recording from the world's first body on; a world without an observer pays one null
// test per mutation. Recording only reads the world: a recorded match is the same match (the
// golden traces hold that). Bench and test code only: library huddle_physics_bench.
//
// What is recorded, compactly (16 bytes an op):
//   - each robot added (where, and its dense index, which fixes its Box2D tag and creation order);
//   - before each step, the velocities the world set on a body that differ (bit for bit) from
//     what the body held after the previous step: the robots' drive, the ball's rolling
//     friction, kicks and dribbling; an unchanged velocity is not recorded (setting it again is
//     a no-op in Box2D);
//   - teleports as they happen, in order: kickoff placements, a robot or the ball put somewhere,
//     a robot taken off or put back (Box2D's broad phase depends on their order);
//   - steps, run-length coded;
//   - after each step, a check of what the world held (a hash of every body's position, angle
//     and velocity, and the number of touching contacts), for compare_replay.
// Plain data with no Box2D type; nothing here is read by the simulation itself.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/physics/body_observer.h"
#include "sim/physics/profile.h"

namespace huddle::sim::physics {

struct PhysicsRecording {
  enum class OpKind : std::uint8_t {
    AddRobot,   // body: the robot's dense index; x, y, a: where it was made (m, m, rad)
    Velocity,   // body; x, y: linear velocity (m/s); a: angular velocity (rad/s)
    Transform,  // body; x, y, a: position and angle set (m, m, rad)
    Enable,     // body: a robot back on the field
    Disable,    // body: a robot taken off
    Steps,      // steps: how many Box2D steps, one Profile::step_seconds each
  };
  // The body an op applies to: a robot's dense index (team * team_size + number - 1) or kBall.
  static constexpr std::uint8_t kBall = BodyObserver::kBall;

  struct Op {
    OpKind kind = OpKind::Steps;
    std::uint8_t body = 0;
    std::uint16_t steps = 0;  // Steps only
    float x = 0, y = 0, a = 0;
  };
  static_assert(sizeof(Op) == 16);

  // What the world held after one step.
  struct Check {
    std::uint64_t state_hash = 0;  // FNV-1a 64 over the bits of every body's state
    std::uint32_t touching_contacts = 0;
  };

  Profile profile;  // the world's, as constructed
  std::vector<Op> ops;
  std::vector<Check> checks;  // one per step, in order
  std::int64_t steps = 0;

  std::size_t bytes() const { return ops.size() * sizeof(Op) + checks.size() * sizeof(Check); }
};

// Records what a world does into `recording` (emptied first, its profile set to `profile`, the
// world's).
class PhysicsRecorder final : public BodyObserver {
 public:
  PhysicsRecorder(PhysicsRecording& recording, const Profile& profile);

  void robot_added(std::uint8_t body, float x, float y, float angle) override;
  void moved(std::uint8_t body, float x, float y, float angle) override;
  void robot_active(std::uint8_t body, bool active) override;
  void stepping(std::span<const Motion> bodies) override;
  void stepped(std::uint64_t state_hash, std::uint32_t touching_contacts,
               std::span<const Motion> bodies) override;

 private:
  // A body's velocity as of the last op or step, as float bits: what a replay's body holds at
  // that point (a new body is at rest, +0).
  struct Shadow {
    std::uint32_t vx = 0, vy = 0, w = 0;
  };
  static Shadow shadow_of(const Motion& m);
  Shadow& shadow(std::uint8_t body);
  void record(PhysicsRecording::OpKind kind, std::uint8_t body, float x = 0, float y = 0,
              float a = 0);

  PhysicsRecording& recording_;
  Shadow robots_[256];
  Shadow ball_;
};

}  // namespace huddle::sim::physics
