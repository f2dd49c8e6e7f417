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

namespace {

// The scripted raw world: field, ball and `per_team` robots a side at their start poses.
struct ScriptedWorld {
  ScriptedWorld(const Profile& profile, int robots_per_team) : world(b2Vec2(0.0f, 0.0f)) {
    const int per_team = std::clamp(robots_per_team, 0, profile.team_size);
    internal::configure_world(world);
    internal::build_field(world, profile.field);
    internal::make_ball(world, profile.ball, b2Vec2(0.0f, 0.0f));
    for (int i = 0; i < 2 * per_team; ++i) {
      const Pose pose = start_pose(profile, per_team, i);
      const int number = i % per_team + 1;
      bodies.push_back(internal::make_robot(
          world, robot_spec(profile, number),
          b2Vec2(static_cast<float>(pose.position.x()), static_cast<float>(pose.position.y())),
          static_cast<float>(pose.heading),
          internal::fixture_tag(internal::FixtureKind::Robot, static_cast<std::uint32_t>(i))));
    }
  }
  void step(const Profile& profile, int step) {
    const double t = step * profile.step_seconds;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      const BenchDrive d = bench_drive(profile, static_cast<int>(i), t);
      bodies[i]->SetLinearVelocity(b2Vec2(static_cast<float>(d.vx), static_cast<float>(d.vy)));
      bodies[i]->SetAngularVelocity(static_cast<float>(d.turn_rate));
    }
    world.Step(static_cast<float>(profile.step_seconds), profile.velocity_iterations,
               profile.position_iterations);
  }
  b2World world;
  std::vector<b2Body*> bodies;
};

// A bare world put through a recording's ops (physics_recording.h).
struct ReplayWorld {
  explicit ReplayWorld(const PhysicsRecording& r) : recording(r), world(b2Vec2(0.0f, 0.0f)) {
    const Profile& profile = recording.profile;
    internal::configure_world(world);
    world.SetContactListener(&listener);
    internal::build_field(world, profile.field);
    ball = internal::make_ball(world, profile.ball, b2Vec2(0.0f, 0.0f));
    robots.assign(static_cast<std::size_t>(2 * profile.team_size), nullptr);
  }
  ReplayWorld(const ReplayWorld&) = delete;
  ReplayWorld& operator=(const ReplayWorld&) = delete;

  b2Body* body(std::uint8_t index) const {
    return index == PhysicsRecording::kBall ? ball : robots.at(index);
  }

  // Applies every op; after each step calls after_step(step index).
  template <typename AfterStep>
  void run(AfterStep&& after_step) {
    const Profile& profile = recording.profile;
    const auto dt = static_cast<float>(profile.step_seconds);
    std::int64_t step = 0;
    for (const PhysicsRecording::Op& op : recording.ops) {
      using K = PhysicsRecording::OpKind;
      switch (op.kind) {
        case K::AddRobot: {
          const int number = op.body % profile.team_size + 1;
          robots.at(op.body) =
              internal::make_robot(world, robot_spec(profile, number), b2Vec2(op.x, op.y), op.a,
                                   internal::fixture_tag(internal::FixtureKind::Robot, op.body));
          break;
        }
        case K::Velocity: {
          b2Body* b = body(op.body);
          b->SetLinearVelocity(b2Vec2(op.x, op.y));
          b->SetAngularVelocity(op.a);
          break;
        }
        case K::Transform:
          body(op.body)->SetTransform(b2Vec2(op.x, op.y), op.a);
          break;
        case K::Enable:
          body(op.body)->SetEnabled(true);
          break;
        case K::Disable:
          body(op.body)->SetEnabled(false);
          break;
        case K::Steps:
          for (int k = 0; k < op.steps; ++k) {
            world.Step(dt, profile.velocity_iterations, profile.position_iterations);
            after_step(step++);
          }
          break;
      }
    }
  }

  const PhysicsRecording& recording;
  internal::MaterialsListener listener;
  b2World world;  // after the listener: destroyed first
  b2Body* ball = nullptr;
  std::vector<b2Body*> robots;  // dense index; null until added
};

}  // namespace

double raw_box2d_steps_per_second(const Profile& profile, int robots_per_team, int steps) {
  ScriptedWorld w(profile, robots_per_team);
  return steps_per_second(steps, [&](int step) { w.step(profile, step); });
}

std::uint64_t raw_box2d_touching_contacts(const Profile& profile, int robots_per_team, int steps) {
  ScriptedWorld w(profile, robots_per_team);
  std::uint64_t contacts = 0;
  for (int i = 0; i < steps; ++i) {
    w.step(profile, i);
    contacts += internal::touching_contacts(w.world);
  }
  return contacts;
}

double replayed_box2d_steps_per_second(const PhysicsRecording& recording) {
  ReplayWorld w(recording);
  const auto start = std::chrono::steady_clock::now();
  w.run([](std::int64_t) {});
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  return elapsed.count() > 0 ? static_cast<double>(recording.steps) / elapsed.count() : 0.0;
}

ReplayComparison compare_replay(const PhysicsRecording& recording) {
  ReplayWorld w(recording);
  ReplayComparison out;
  std::vector<const b2Body*> bodies;
  w.run([&](std::int64_t step) {
    bodies.assign(w.robots.begin(), w.robots.end());
    const PhysicsRecording::Check replayed{internal::body_state_hash(w.ball, bodies),
                                           internal::touching_contacts(w.world)};
    ++out.steps;
    out.replayed_contacts += replayed.touching_contacts;
    const auto i = static_cast<std::size_t>(step);
    const bool recorded = i < recording.checks.size();
    if (recorded) out.recorded_contacts += recording.checks[i].touching_contacts;
    if (!recorded || recording.checks[i].state_hash != replayed.state_hash ||
        recording.checks[i].touching_contacts != replayed.touching_contacts) {
      ++out.mismatched_steps;
      if (out.first_mismatch < 0) out.first_mismatch = step;
    }
  });
  return out;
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
