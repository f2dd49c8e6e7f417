// The agents' side of a match: one agent per robot with its camera's random stream, the two
// teams' radios, and the hand-off to the agents' thread (MatchConfig::agents_thread). At each
// camera frame the match hands it the true state; the robots observe, hear, decide and talk, on
// that thread while physics steps on, and their decisions take effect at the next frame.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <span>
#include <thread>
#include <vector>

#include "ir/ir.h"
#include "sim/agent/agent.h"
#include "sim/common/random.h"
#include "sim/match/match_config.h"
#include "sim/net/network.h"
#include "sim/perception/camera.h"
#include "sim/perception/true_world_view.h"
#include "sim/physics/physics_world.h"
#include "sim/physics/profile.h"
#include "sim/referee/referee.h"

namespace huddle::sim::match {

class AgentPipeline {
 public:
  // What the log and the viewers read of an agent (reports()).
  struct AgentReport {
    agent::AgentStatus status;
    const ir::Playbook* playbook = nullptr;  // the agent's; names status.play and status.role
  };

  // One agent for each robot a team fields (`fielded`, the referee's: a trial's away team may
  // field none, and then needs no playbook).
  AgentPipeline(const MatchConfig& config, const physics::Profile& profile,
                const std::array<std::shared_ptr<const ir::Playbook>, 2>& playbooks,
                std::array<int, 2> fielded);
  ~AgentPipeline();  // stops the agents' thread
  AgentPipeline(const AgentPipeline&) = delete;
  AgentPipeline& operator=(const AgentPipeline&) = delete;

  // Robots in (team, number) order: index() and id_at() convert. The home team's come first, so
  // an away team that fields none leaves the home team's indices as they are.
  std::size_t index(physics::RobotId id) const {
    return static_cast<std::size_t>(id.team * team_size_ + id.number - 1);
  }
  physics::RobotId id_at(std::size_t i) const {
    return physics::RobotId{static_cast<int>(i) / team_size_, static_cast<int>(i) % team_size_ + 1};
  }
  std::size_t size() const { return agents_.size(); }
  // The robots' camera, the same for every robot of the match.
  const perception::CameraModel& camera() const { return camera_; }

  // The frame at `t`: the robots see `world` as it is now and decide, on the agents' thread or
  // here. Their decisions wait until take_decisions().
  void start(double t, const physics::PhysicsWorld& world, const referee::GameState& game);
  // While the agents' thread still decides the last frame: this frame's first observations,
  // taken here so that start() need not wait for them. Not when the true state will change
  // before start() (a leader crash pending).
  void observe_ahead(double t, const physics::PhysicsWorld& world, const referee::GameState& game);
  // Waits until the agents' thread is idle: from then on the caller may touch the agents and
  // the radios. Rethrows what a robot's decision threw there.
  void await();
  // Waits, and when a frame was decided, makes its reports the current ones and returns true:
  // decisions() and commands() are that frame's until the next start().
  bool take_decisions();
  // Whether the frame taken has commands not yet sent to physics; commands_sent() clears it.
  bool commands_pending() const { return decided_; }
  void commands_sent() { decided_ = false; }

  std::span<const agent::AgentOutput> decisions() const { return outputs_; }
  bool any_event() const { return decided_any_event_; }
  const MotionCommand& command(std::size_t i) const { return decided_commands_[i]; }

  // The agents, for the coach's calls and tests: touch them only after await().
  agent::Agent& agent(std::size_t i) { return agents_[i]; }
  const agent::Agent& agent(std::size_t i) const { return agents_[i]; }
  // What the match thread reads of the agents and radios between frames (never the agents
  // themselves, which the agents' thread is changing).
  const AgentReport& report(std::size_t i) const { return reports_[i]; }
  const net::TeamNetworkStats& network_stats(int team) const {
    return network_stats_[static_cast<std::size_t>(team)];
  }
  // A team's radio totals now: after await() only.
  net::TeamNetworkStats radio_stats(int team) const;
  // After a coach's change, while the agents' thread is idle: the reports show the agents as
  // they are now, and so will the frame waiting to take effect.
  void refresh_reports();

 private:
  void build_view(double t, const physics::WorldSnapshot& truth, const referee::GameState& game);
  void observe(std::size_t i, perception::Observation& out);
  void report_decisions();
  void agents_loop();
  void decide();

  int team_size_;
  std::array<int, 2> fielded_;  // robots per team
  perception::CameraModel camera_;
  std::array<std::unique_ptr<net::Network<agent::TeamMessage>>, 2> networks_;
  std::vector<agent::Agent> agents_;  // (team, number) order
  std::vector<Random> cameras_;       // each robot's perception stream
  std::vector<perception::Observation> observations_;
  // This frame's first observations, taken by observe_ahead() while the agents' thread finished
  // the last frame: observed_ahead_count_ of them, this thread's until start() makes them the
  // frame's (observed_ahead_, read by decide()).
  std::vector<perception::Observation> observations_ahead_;
  std::size_t observed_ahead_count_ = 0;
  std::size_t observed_ahead_ = 0;
  std::vector<agent::AgentOutput> outputs_;
  std::vector<MotionCommand> decided_commands_;  // outputs' commands, side by side (4f)
  std::array<std::vector<int>, 2> active_numbers_;
  physics::WorldSnapshot truth_;    // the frame's, from which build_view() makes `view_`
  referee::GameState decide_game_;  // the frame's, for the game-controller information
  double decide_time_ = 0;
  perception::TrueWorldView view_;
  std::vector<AgentReport> reports_;
  std::array<net::TeamNetworkStats, 2> network_stats_;
  std::vector<AgentReport> decided_reports_;  // the last frame's, until it takes effect
  std::array<net::TeamNetworkStats, 2> decided_network_stats_;
  bool decided_ = false;  // a frame was decided and its commands have not gone to physics
  // The agents' thread: frames_asked_ counts the frames handed to it, frames_done_ those it
  // finished. in_flight_ and frames_done_seen_ are the match thread's. What each thread writes
  // for the other has a cache line of its own, apart from the fields that only the match thread
  // uses: a write to a line makes the other core fetch it again, and two threads writing one
  // line would fetch it to and fro.
  std::thread thread_;
  alignas(64) std::atomic<std::uint32_t> frames_asked_{0};  // the match thread's writes
  std::atomic<bool> stopping_{false};
  alignas(64) std::atomic<std::uint32_t> frames_done_{0};  // the agents' thread's writes
  std::atomic<std::uint32_t> frames_observed_{0};  // the last frame whose 4b that thread did
  bool decided_any_event_ = false;                 // has any of outputs_ an event (4f)
  std::exception_ptr agents_error_;
  alignas(64) bool in_flight_ = false;
  std::uint32_t frames_done_seen_ = 0;
};

}  // namespace huddle::sim::match
