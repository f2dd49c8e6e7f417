// What a benchmark may watch of a PhysicsWorld's bodies: every change the world makes to one, and
// each step, as plain values (no Box2D type). The simulation never reads anything back from it,
// so a watched world is the same world. The one observer is the match benchmark's recorder
// (physics_recording.h), which lives outside the production libraries.
#pragma once

#include <cstdint>
#include <span>

namespace huddle::sim::physics {

class BodyObserver {
 public:
  // A body: a robot's dense index (team * team_size + number - 1) or kBall.
  static constexpr std::uint8_t kBall = 0xff;
  struct Motion {
    std::uint8_t body = 0;
    float vx = 0, vy = 0;  // m/s, linear velocity
    float w = 0;           // rad/s, angular velocity
  };

  virtual ~BodyObserver() = default;
  // A robot's body was made there (m, m, rad).
  virtual void robot_added(std::uint8_t body, float x, float y, float angle) = 0;
  // A body was put somewhere (a kickoff placement, a teleport, an angle folded back).
  virtual void moved(std::uint8_t body, float x, float y, float angle) = 0;
  // A robot was taken off the field (false) or put back on (true).
  virtual void robot_active(std::uint8_t body, bool active) = 0;
  // Just before a step: the velocity every body steps with (the robots made, then the ball).
  virtual void stepping(std::span<const Motion> bodies) = 0;
  // Just after it: a hash of every body's state (FNV-1a 64 over the bits of positions, angles
  // and velocities), the touching contacts, and the velocity every body holds now.
  virtual void stepped(std::uint64_t state_hash, std::uint32_t touching_contacts,
                       std::span<const Motion> bodies) = 0;
};

}  // namespace huddle::sim::physics
