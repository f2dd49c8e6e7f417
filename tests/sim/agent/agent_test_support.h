// Helpers for the agent tests: playbooks compiled from text or from plays/, observations made by
// hand, the game controller's information, and a lossless radio between agents.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/source.h"
#include "sim/agent/agent.h"

namespace huddle::sim::agent::testing {

inline std::shared_ptr<const ir::Playbook> compile(const std::string& text,
                                                   const std::string& path = "test.play") {
  diag::SourceManager sources;
  compiler::CompileOutput out = compiler::compile_text(sources, path, text);
  if (!out.playbook) throw std::runtime_error("the test playbook " + path + " does not compile");
  return std::make_shared<const ir::Playbook>(std::move(*out.playbook));
}

inline std::shared_ptr<const ir::Playbook> play_file(const std::string& name) {
  const std::string path = std::string(HUDDLE_SOURCE_DIR) + "/plays/" + name;
  diag::SourceManager sources;
  compiler::FileCompileOutput compiled = compiler::compile_file(sources, path);
  if (!compiled.output.playbook) throw std::runtime_error(path + " does not compile");
  return std::make_shared<const ir::Playbook>(std::move(*compiled.output.playbook));
}

inline std::int32_t play_index(const ir::Playbook& playbook, const std::string& name) {
  for (std::size_t i = 0; i < playbook.plays.size(); ++i) {
    if (playbook.plays[i].name == name) return static_cast<std::int32_t>(i);
  }
  throw std::runtime_error("no play " + name);
}

inline std::string role_name(const Agent& agent) {
  const std::int32_t role = agent.status().role;
  return role < 0 ? std::string("-") : agent.playbook().roles[static_cast<std::size_t>(role)].name;
}

inline std::string play_name(const Agent& agent) {
  const std::int32_t play = agent.status().play;
  return play < 0 ? std::string("-") : agent.playbook().plays[static_cast<std::size_t>(play)].name;
}

inline AgentConfig config(int team, int number) {
  AgentConfig c;
  c.team = team;
  c.number = number;
  return c;
}

// What robot (team, number) perceives: its pose estimate and, if given, the ball (world
// coordinates, as a camera places it on the pose estimate).
inline perception::Observation observation(double time, int team, int number,
                                           const Eigen::Vector2d& self, double heading,
                                           const std::optional<Eigen::Vector2d>& ball) {
  perception::Observation o;
  o.time = time;
  o.team = team;
  o.number = number;
  o.self.position = self;
  o.self.heading = heading;
  o.self_position_stddev = 0.02;
  o.self_heading_stddev = 0.01;
  if (ball) {
    perception::Sighting s;
    s.position = *ball;
    s.covariance = 0.0004 * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d offset = *ball - self;
    s.range = offset.norm();
    s.bearing = perception::wrap_angle(std::atan2(offset.y(), offset.x()) - heading);
    o.ball = s;
  }
  return o;
}

// The game controller's information while playing, with `active` on the field.
struct Game {
  std::vector<int> active;
  GameControllerInfo info;
  explicit Game(std::vector<int> on_field, GamePhase phase = GamePhase::Playing)
      : active(std::move(on_field)) {
    info.phase = phase;
    info.half = 1;
    info.game_time_left = 1200;
    info.half_time_left = 600;
    info.our_active = active;
    info.their_active = static_cast<int>(active.size());
  }
};

// A lossless radio with one tick of latency: what a robot sends at one tick, its teammates read
// at the next.
class Radio {
 public:
  void send(int team, int number, double now, const std::optional<TeamMessage>& message) {
    if (!message) return;
    Envelope e;
    e.sender = {team, number};
    e.sequence = sequence_++;
    e.sent_at = now;
    e.arrives_at = now;
    e.payload = *message;
    next_.push_back(e);
  }
  // Moves what was sent into the inboxes; call once per tick, before the agents tick.
  void deliver() {
    current_ = std::move(next_);
    next_.clear();
  }
  std::vector<Envelope> inbox(int team, int number) const {
    std::vector<Envelope> out;
    for (const Envelope& e : current_) {
      if (e.sender.team == team && e.sender.number != number) out.push_back(e);
    }
    return out;
  }

 private:
  std::uint64_t sequence_ = 0;
  std::vector<Envelope> next_;
  std::vector<Envelope> current_;
};

}  // namespace huddle::sim::agent::testing
