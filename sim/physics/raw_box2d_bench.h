// Benchmark support, so that bench/ can measure what PhysicsWorld adds to Box2D without
// including Box2D: the same bodies (built by the same code) stepped in a bare b2World, and in a
// PhysicsWorld, under the same scripted drive; and a bare b2World replaying what a recorded
// PhysicsWorld did (physics_recording.h). All time with the steady clock; nothing in the
// simulation itself reads a clock.
#pragma once

#include <cstdint>

#include "sim/physics/physics_recording.h"
#include "sim/physics/profile.h"

namespace huddle::sim::physics {

// The scripted drive both loops use: robot i of n (dense order, 0-based) at time t seconds moves
// at its max speed along a heading that turns slowly, so robots meet each other, the ball and
// the walls as in play. Exposed so a benchmark can check both loops do the same work.
struct BenchDrive {
  double vx = 0;         // m/s
  double vy = 0;         // m/s
  double turn_rate = 0;  // rad/s
};
BenchDrive bench_drive(const Profile& profile, int robot_index, double t);

// Steps per second of a bare b2World holding the field, goals, posts, ball and
// `robots_per_team` robots a side (at most team_size), each robot's velocity set every step.
double raw_box2d_steps_per_second(const Profile& profile, int robots_per_team, int steps);

// The same through PhysicsWorld: set_command for every robot, step(), poll_events().
double physics_world_steps_per_second(const Profile& profile, int robots_per_team, int steps);

// Steps per second of a bare b2World, built by the same code as the recorded world (field,
// goals, posts, ball, then the robots in the order they were added) with only the contact
// materials as listener, put through the recording's ops: its velocities, teleports and steps.
// Building the world is not timed; applying the ops and stepping are (the raw loop above also
// sets every robot's velocity each step). recording.steps steps in all.
double replayed_box2d_steps_per_second(const PhysicsRecording& recording);

// The replay above, untimed, checked after every step against what the recorded world held.
struct ReplayComparison {
  std::int64_t steps = 0;               // replayed
  std::int64_t mismatched_steps = 0;    // steps whose body states or contact count differ
  std::int64_t first_mismatch = -1;     // 0-based step, -1: none
  std::uint64_t recorded_contacts = 0;  // touching contacts summed over the steps
  std::uint64_t replayed_contacts = 0;
};
ReplayComparison compare_replay(const PhysicsRecording& recording);

// Touching contacts summed over `steps` steps of the scripted raw loop (untimed), to set beside
// a recording's: how much pushing each baseline does.
std::uint64_t raw_box2d_touching_contacts(const Profile& profile, int robots_per_team, int steps);

}  // namespace huddle::sim::physics
