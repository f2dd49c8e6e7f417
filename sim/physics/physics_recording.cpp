#include "sim/physics/physics_recording.h"

#include <bit>

namespace huddle::sim::physics {

using OpKind = PhysicsRecording::OpKind;

PhysicsRecorder::PhysicsRecorder(PhysicsRecording& recording, const Profile& profile)
    : recording_(recording) {
  recording_ = PhysicsRecording{};
  recording_.profile = profile;
}

PhysicsRecorder::Shadow PhysicsRecorder::shadow_of(const Motion& m) {
  return Shadow{std::bit_cast<std::uint32_t>(m.vx), std::bit_cast<std::uint32_t>(m.vy),
                std::bit_cast<std::uint32_t>(m.w)};
}

PhysicsRecorder::Shadow& PhysicsRecorder::shadow(std::uint8_t body) {
  return body == kBall ? ball_ : robots_[body];
}

void PhysicsRecorder::record(OpKind kind, std::uint8_t body, float x, float y, float a) {
  recording_.ops.push_back(PhysicsRecording::Op{kind, body, 0, x, y, a});
}

void PhysicsRecorder::robot_added(std::uint8_t body, float x, float y, float angle) {
  record(OpKind::AddRobot, body, x, y, angle);
}

void PhysicsRecorder::moved(std::uint8_t body, float x, float y, float angle) {
  record(OpKind::Transform, body, x, y, angle);
}

void PhysicsRecorder::robot_active(std::uint8_t body, bool active) {
  record(active ? OpKind::Enable : OpKind::Disable, body);
}

// The velocities set since the last step, where they changed (setting an unchanged one again is
// a no-op in Box2D), then the step, run-length coded.
void PhysicsRecorder::stepping(std::span<const Motion> bodies) {
  for (const Motion& m : bodies) {
    const Shadow now = shadow_of(m);
    Shadow& last = shadow(m.body);
    if (now.vx == last.vx && now.vy == last.vy && now.w == last.w) continue;
    record(OpKind::Velocity, m.body, m.vx, m.vy, m.w);
    last = now;
  }
  std::vector<PhysicsRecording::Op>& ops = recording_.ops;
  if (!ops.empty() && ops.back().kind == OpKind::Steps && ops.back().steps < 0xffff) {
    ++ops.back().steps;
  } else {
    ops.push_back(PhysicsRecording::Op{OpKind::Steps, 0, 1, 0, 0, 0});
  }
  ++recording_.steps;
}

// What the bodies hold now: the next step's baseline, and the check.
void PhysicsRecorder::stepped(std::uint64_t state_hash, std::uint32_t touching_contacts,
                              std::span<const Motion> bodies) {
  for (const Motion& m : bodies) shadow(m.body) = shadow_of(m);
  recording_.checks.push_back(PhysicsRecording::Check{state_hash, touching_contacts});
}

}  // namespace huddle::sim::physics
