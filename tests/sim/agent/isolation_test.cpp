// The isolation invariant (ARCHITECTURE.md: agents know only what they perceive and hear): an agent
// knows only its own noisy, limited perception and the messages it received. Structurally: its API
// takes nothing else, and its code reaches no true state, referee or physics world. Behaviourally:
// what it cannot see and was not told changes nothing it does, and agents share no mutable state.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "sim/agent/agent.h"
#include "sim/common/random.h"
#include "sim/perception/camera.h"
#include "sim/perception/true_world_view.h"
#include "tests/sim/agent/agent_test_support.h"

namespace huddle::sim::agent {
namespace {

using Eigen::Vector2d;
using testing::compile;
using testing::config;
using testing::Game;

// --- (a) Structure -------------------------------------------------------------------------

// The one way in: the robot's observation, its inbox and the game controller's information.
static_assert(std::is_same_v<decltype(&Agent::tick),
                             AgentOutput (Agent::*)(double, const perception::Observation&,
                                                    std::span<const net::Envelope<TeamMessage>>,
                                                    const GameControllerInfo&)>);
// Built from its own configuration and the (immutable, shared) playbook only.
static_assert(
    std::is_constructible_v<Agent, const AgentConfig&, std::shared_ptr<const ir::Playbook>>);
static_assert(!std::is_constructible_v<Agent, const AgentConfig&, std::shared_ptr<ir::Playbook>&,
                                       const perception::TrueWorldView&>);
// No copies that could alias one agent's memory into another's.
static_assert(!std::is_copy_constructible_v<Agent> && !std::is_copy_assignable_v<Agent>);
// The leader's broadcast that travels in messages is plain data: it cannot point into the
// sender's memory.
static_assert(std::is_trivially_copyable_v<coord::PlayBroadcast>);

const std::filesystem::path kRoot = HUDDLE_SOURCE_DIR;

std::vector<std::filesystem::path> sources_in(const std::string& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(kRoot / folder)) {
    const std::string ext = entry.path().extension().string();
    if (ext == ".h" || ext == ".cpp") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Include {
  std::string path;
  bool quoted;
};

std::vector<Include> includes_of(const std::string& text) {
  static const std::regex include(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, include)) out.push_back({m[2].str(), m[1].str() == "\""});
  }
  return out;
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

// Headers no agent may reach, directly or through another header: the true world, the camera
// model that reads it, the physics world, the referee, and Box2D.
bool forbidden(const std::string& include) {
  return include == "sim/physics/physics_world.h" ||
         starts_with(include, "sim/physics/internal/") || starts_with(include, "sim/referee/") ||
         include == "sim/perception/true_world_view.h" || include == "sim/perception/camera.h" ||
         starts_with(include, "box2d/");
}

// Every header of ours that `file` reaches through quoted includes, itself excluded.
std::set<std::string> reached_from(const std::filesystem::path& file) {
  std::set<std::string> seen;
  std::vector<std::filesystem::path> pending{file};
  while (!pending.empty()) {
    const std::filesystem::path next = pending.back();
    pending.pop_back();
    for (const Include& inc : includes_of(read(next))) {
      if (!inc.quoted) {
        if (forbidden(inc.path)) seen.insert(inc.path);
        continue;
      }
      if (!seen.insert(inc.path).second) continue;
      if (std::filesystem::exists(kRoot / inc.path)) pending.push_back(kRoot / inc.path);
    }
  }
  return seen;
}

void expect_only_allowed_includes(const std::string& folder,
                                  const std::vector<std::string>& allowed_prefixes) {
  const auto files = sources_in(folder);
  ASSERT_GE(files.size(), 2u) << "no sources found in " << folder;
  for (const auto& file : files) {
    for (const Include& inc : includes_of(read(file))) {
      if (!inc.quoted) {
        EXPECT_FALSE(forbidden(inc.path)) << file << " includes <" << inc.path << ">";
        continue;
      }
      bool allowed = false;
      for (const std::string& prefix : allowed_prefixes) allowed |= starts_with(inc.path, prefix);
      EXPECT_TRUE(allowed) << file << " includes \"" << inc.path << "\"";
    }
    for (const std::string& reached : reached_from(file)) {
      EXPECT_FALSE(forbidden(reached)) << file << " reaches " << reached;
    }
  }
}

TEST(IsolationTest, AgentCodeIncludesOnlyBeliefSideHeaders) {
  expect_only_allowed_includes(
      "sim/agent", {"sim/agent/", "sim/behavior/", "sim/coord/", "sim/world/", "sim/net/network.h",
                    "sim/perception/observation.h", "sim/perception/pose.h",
                    "sim/physics/profile.h", "sim/common/", "ir/"});
}

TEST(IsolationTest, BehaviourCodeIncludesOnlyBeliefSideHeaders) {
  expect_only_allowed_includes("sim/behavior", {"sim/behavior/", "sim/perception/pose.h",
                                                "sim/physics/profile.h", "ir/ir.h"});
}

TEST(IsolationTest, TheIncludeCheckSeesAForbiddenHeaderBehindAnother) {
  // The check itself: sim/referee/referee.h reaches the physics world.
  const std::set<std::string> reached = reached_from(kRoot / "sim/referee/referee.h");
  EXPECT_TRUE(reached.count("sim/physics/physics_world.h"));
}

TEST(IsolationTest, AgentCodeHasNoMutableStaticState) {
  // Shared memory between agents would be a static or thread_local variable; constants and
  // functions are fine.
  static const std::regex mutable_static(
      R"(^\s*(static|thread_local)\s+(?!constexpr\b|const\b|inline\s+constexpr\b)[^(]*(=|;|\{))");
  for (const std::string folder : {"sim/agent", "sim/behavior"}) {
    for (const auto& file : sources_in(folder)) {
      std::istringstream lines(read(file));
      int number = 0;
      for (std::string line; std::getline(lines, line);) {
        ++number;
        EXPECT_FALSE(std::regex_search(line, mutable_static))
            << file << ":" << number << ": " << line;
      }
    }
  }
}

// --- (b) Behaviour -------------------------------------------------------------------------

// The bits of everything an agent puts out in a tick, for a bit-for-bit comparison.
std::string bytes(const AgentOutput& out) {
  std::string b;
  auto put = [&b](const auto& value) {
    b.append(reinterpret_cast<const char*>(&value), sizeof value);
  };
  const MotionCommand& c = out.command;
  put(c.velocity.x());
  put(c.velocity.y());
  put(c.turn_rate);
  put(c.heading.has_value());
  put(c.heading.value_or(0.0));
  put(c.kick);
  put(c.kick_direction.x());
  put(c.kick_direction.y());
  put(c.kick_speed);
  put(c.dribble);
  put(out.action);
  put(out.message.has_value());
  if (out.message) {
    const TeamMessage& m = *out.message;
    put(m.report.sender);
    put(m.report.sent_at);
    put(m.report.pose.position.x());
    put(m.report.pose.position.y());
    put(m.report.pose.heading);
    put(m.report.ball_seen);
    put(m.report.ball_position.x());
    put(m.report.ball_position.y());
    put(m.report.ball_velocity.x());
    put(m.report.ball_velocity.y());
    put(m.report.ball_age);
    put(m.report.has_ball);
    put(m.role);
    put(m.action);
    put(m.time_to_ball);
    put(m.playbook_epoch);
    put(m.play.has_value());
    if (m.play) {
      put(m.play->leader);
      put(m.play->play);
      for (std::int16_t role : m.play->role_of_robot) put(role);
      put(m.play->epoch);
      put(m.play->sent_at);
    }
    for (double u : m.utilities) put(u);
  }
  for (const coord::CoordinationEvent& e : out.events) {
    put(e.kind);
    put(e.reason);
    put(e.from);
    put(e.to);
  }
  return b;
}

// A match fragment as the runner plays it, with the agent's robot (home 1) standing at (-1, 0)
// facing +x and a ball rolling slowly in front of it. `elsewhere` moves everything the robot
// cannot see: whatever it is, the robot's camera and radio report the same.
struct Fragment {
  Vector2d ball_offset = Vector2d::Zero();  // m, moves the ball (in view)
  // Places the robots the agent's robot never sees: an opponent and a teammate behind it.
  std::function<void(double, perception::TrueWorldView&)> elsewhere;
};

std::vector<std::string> play(const Fragment& fragment, int ticks) {
  Agent agent(config(0, 1), compile(R"(
TEAM 2
PLAY Pair
ROLES 1 Attacker
ROLES 2 Attacker Defender
)"));
  Game game({1, 2});
  perception::CameraModel camera = perception::legged_camera();
  Random random = Random::stream(42, "perception", 0);
  perception::TrueWorldView view;
  view.robots = {{{0, 1}, true, {{-1.0, 0}, 0.0}},
                 {{0, 2}, true, {{-2.5, -1.5}, 0.0}},
                 {{1, 1}, true, {{-2.5, 1.5}, 0.0}}};
  perception::Observation observation;
  std::vector<std::string> outputs;
  for (int i = 0; i < ticks; ++i) {
    const double now = i * 0.01;
    view.time = now;
    view.ball_position = Vector2d(0.2 + 0.1 * now, 0.1) + fragment.ball_offset;
    fragment.elsewhere(now, view);
    perception::observe(view, {0, 1}, camera, random, observation);
    // The teammate's scripted report: the same in every fragment (it is what robot 1 is told).
    std::vector<Envelope> inbox;
    if (i % 10 == 5) {
      Envelope e;
      e.sender = {0, 2};
      e.sent_at = now - 0.05;
      e.payload.report.sender = 2;
      e.payload.report.sent_at = now - 0.05;
      e.payload.report.pose.position = {-2.4, -1.4};
      e.payload.role = -1;
      e.payload.action = ActionType::Move;
      inbox.push_back(e);
    }
    outputs.push_back(bytes(agent.tick(now, observation, inbox, game.info)));
  }
  return outputs;
}

TEST(IsolationTest, WhatTheRobotCannotSeeAndWasNotToldChangesNothingItDoes) {
  Fragment still;
  still.elsewhere = [](double, perception::TrueWorldView& view) {
    view.robots[1].pose = {{-2.5, -1.5}, 0.0};
    view.robots[2].pose = {{-2.5, 1.5}, 0.0};
  };
  Fragment busy;  // behind the robot, out of its cone, the others run about
  busy.elsewhere = [](double now, perception::TrueWorldView& view) {
    view.robots[1].pose = {{-2.0 - 0.5 * std::cos(now), -1.2 + 0.4 * std::sin(3 * now)}, now};
    view.robots[2].pose = {{-2.8 + 0.3 * std::sin(now), 1.0 + 0.5 * std::cos(2 * now)}, -now};
  };
  const auto a = play(still, 300);
  const auto b = play(busy, 300);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "tick " << i;
}

TEST(IsolationTest, WhatTheRobotSeesDoesChangeWhatItDoes) {
  // The comparison above is not blind: moving the ball it sees changes its outputs.
  Fragment still;
  still.elsewhere = [](double, perception::TrueWorldView&) {};
  Fragment moved = still;
  moved.ball_offset = {0.3, -0.3};
  const auto a = play(still, 50);
  const auto b = play(moved, 50);
  EXPECT_NE(a, b);
}

TEST(IsolationTest, TickingOneAgentNeverChangesAnother) {
  auto playbook = testing::play_file("cmpack_legged.play");
  Agent busy(config(0, 1), playbook);
  Agent watched(config(0, 2), playbook);
  Agent twin(config(0, 2), playbook);  // what `watched` would be had `busy` never ticked
  Game game({1, 2, 3, 4});
  const AgentStatus before = watched.status();

  testing::Radio radio;
  for (int i = 0; i < 300; ++i) {
    const double now = i * 0.01;
    radio.deliver();
    const AgentOutput out = busy.tick(
        now, testing::observation(now, 0, 1, {-1.0 + 0.002 * i, 0.3}, 0.01 * i, Vector2d(0.5, 0.2)),
        radio.inbox(0, 1), game.info);
    radio.send(0, 1, now, out.message);
  }
  busy.force_play(testing::play_index(*playbook, "Pressure"));
  const double weights[] = {1, 9, 3, 4, 5};
  busy.set_weights(with_weights(busy.playbook(), weights));

  EXPECT_EQ(watched.status().pose.position, before.pose.position);
  EXPECT_EQ(watched.status().pose.heading, before.pose.heading);
  EXPECT_EQ(watched.status().ball, before.ball);
  EXPECT_EQ(watched.status().play, before.play);
  EXPECT_EQ(watched.status().role, before.role);
  EXPECT_EQ(watched.status().time, before.time);
  EXPECT_EQ(&watched.playbook(), playbook.get());
  EXPECT_EQ(playbook->plays[1].weight, 2);

  // And from here on `watched` behaves exactly as its twin.
  for (int i = 0; i < 200; ++i) {
    const double now = 3.0 + i * 0.01;
    const auto o = testing::observation(now, 0, 2, {0.5, -0.5}, 0.0, Vector2d(1.0, 0.0));
    ASSERT_EQ(bytes(watched.tick(now, o, {}, game.info)), bytes(twin.tick(now, o, {}, game.info)))
        << "tick " << i;
  }
}

}  // namespace
}  // namespace huddle::sim::agent
