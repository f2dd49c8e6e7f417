// Benchmark support, so that bench/ can measure what PhysicsWorld adds to Box2D without
// including Box2D: the same bodies (built by the same code) stepped in a bare b2World, and in a
// PhysicsWorld, under the same scripted drive. Both time with the steady clock; nothing in the
// simulation itself reads a clock.
#pragma once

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

}  // namespace huddle::sim::physics
