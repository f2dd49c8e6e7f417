#include "sim/physics/raw_box2d_bench.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "sim/physics/internal/box2d_bodies.h"
#include "sim/physics/physics_world.h"

namespace huddle::sim::physics {

namespace {

// Where robot `index` (dense, 0-based) of `per_team` a side starts: two columns, one per half.
Pose start_pose(const Profile& profile, int per_team, int index) {
  const int team = index / per_team;
  const int slot = index % per_team;
  const double x = -attack_direction(team) * 0.25 * profile.field.length;
  const double y = (static_cast<double>(slot) + 0.5) / per_team * profile.field.width -
                   0.5 * profile.field.width;
  return Pose{Eigen::Vector2d(x, y), team == kHome ? 0.0 : 3.141592653589793};
}

template <typename Loop>
double steps_per_second(int steps, Loop&& loop) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) loop(i);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  return elapsed.count() > 0 ? steps / elapsed.count() : 0.0;
}

}  // namespace

BenchDrive bench_drive(const Profile& profile, int robot_index, double t) {
  const RobotSpec& spec = profile.robot;
  const double angle = 0.7 * t + 1.3 * robot_index;
  return BenchDrive{spec.max_speed * std::cos(angle), spec.max_speed * std::sin(angle),
                    0.5 * spec.max_turn_rate};
}

double raw_box2d_steps_per_second(const Profile& profile, int robots_per_team, int steps) {
  const int per_team = std::clamp(robots_per_team, 0, profile.team_size);
  b2World world(b2Vec2(0.0f, 0.0f));
  internal::configure_world(world);
  internal::build_field(world, profile.field);
  internal::make_ball(world, profile.ball, b2Vec2(0.0f, 0.0f));
  std::vector<b2Body*> bodies;
  for (int i = 0; i < 2 * per_team; ++i) {
    const Pose pose = start_pose(profile, per_team, i);
    const int number = i % per_team + 1;
    bodies.push_back(internal::make_robot(
        world, robot_spec(profile, number),
        b2Vec2(static_cast<float>(pose.position.x()), static_cast<float>(pose.position.y())),
        static_cast<float>(pose.heading),
        internal::fixture_tag(internal::FixtureKind::Robot, static_cast<std::uint32_t>(i))));
  }
  const float dt = static_cast<float>(profile.step_seconds);
  return steps_per_second(steps, [&](int step) {
    const double t = step * profile.step_seconds;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const BenchDrive d = bench_drive(profile, static_cast<int>(i), t);
      bodies[i]->SetLinearVelocity(b2Vec2(static_cast<float>(d.vx), static_cast<float>(d.vy)));
      bodies[i]->SetAngularVelocity(static_cast<float>(d.turn_rate));
    }
    world.Step(dt, profile.velocity_iterations, profile.position_iterations);
  });
}

double physics_world_steps_per_second(const Profile& profile, int robots_per_team, int steps) {
  const int per_team = std::clamp(robots_per_team, 0, profile.team_size);
  PhysicsWorld world(profile);
  std::vector<RobotId> ids;
  for (int i = 0; i < 2 * per_team; ++i) {
    const RobotId id{i / per_team, i % per_team + 1};
    world.add_robot(id, start_pose(profile, per_team, i));
    ids.push_back(id);
  }
  MotionCommand command;
  return steps_per_second(steps, [&](int step) {
    const double t = step * profile.step_seconds;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const BenchDrive d = bench_drive(profile, static_cast<int>(i), t);
      command.velocity = Eigen::Vector2d(d.vx, d.vy);
      command.turn_rate = d.turn_rate;
      world.set_command(ids[i], command);
    }
    world.step();
    world.poll_events();
  });
}

}  // namespace huddle::sim::physics
