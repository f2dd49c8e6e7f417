#include "sim/match/agent_pipeline.h"

#include <pthread.h>

#include <utility>

namespace huddle::sim::match {

namespace {

using physics::RobotId;

agent::GamePhase agent_phase(referee::GamePhase phase) {
  switch (phase) {
    case referee::GamePhase::Kickoff:
      return agent::GamePhase::Kickoff;
    case referee::GamePhase::Playing:
      return agent::GamePhase::Playing;
    case referee::GamePhase::GoalScored:
      return agent::GamePhase::GoalScored;
    case referee::GamePhase::HalfTime:
      return agent::GamePhase::HalfTime;
    case referee::GamePhase::Timeout:
      return agent::GamePhase::Timeout;
    case referee::GamePhase::FullTime:
      return agent::GamePhase::FullTime;
  }
  return agent::GamePhase::FullTime;
}

// How long a thread spins on the other's progress before it blocks or gives up: 4000 pause
// instructions (a pause's length differs between processors), more than a frame's share of
// either thread, so that a thread that is merely behind is waited for without a sleep.
constexpr int kSpins = 4000;

void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Waits until `counter` is no longer `seen`: a short spin first, as the other thread's share of
// a frame takes microseconds and a futex wake-up costs as much, then a blocking wait.
void await_change(const std::atomic<std::uint32_t>& counter, std::uint32_t seen) {
  for (int spin = 0; spin < kSpins; ++spin) {
    if (counter.load(std::memory_order_acquire) != seen) return;
    spin_pause();
  }
  while (counter.load(std::memory_order_acquire) == seen) {
    counter.wait(seen, std::memory_order_acquire);
  }
}

}  // namespace

AgentPipeline::AgentPipeline(const MatchConfig& config, const physics::Profile& profile,
                             const std::array<std::shared_ptr<const ir::Playbook>, 2>& playbooks,
                             std::array<int, 2> fielded)
    : team_size_(profile.team_size),
      fielded_(fielded),
      camera_(config.camera ? *config.camera : profile_camera(config.profile)) {
  const int n = team_size_;
  for (int team = 0; team < 2; ++team) {
    const auto t = static_cast<std::size_t>(team);
    net::NetworkConfig network_config = config.network[t];
    network_config.seed = Random::stream(config.seed, "match.network", t).next_u64();
    for (const net::Outage& outage : config.faults.network_outages) {
      if (outage.team == team) network_config.outages.push_back(outage);
    }
    networks_[t] = std::make_unique<net::Network<agent::TeamMessage>>(network_config,
                                                                      std::array<int, 2>{n, n});
    active_numbers_[t].reserve(static_cast<std::size_t>(n));
  }
  const auto robots = static_cast<std::size_t>(fielded_[0] + fielded_[1]);
  agents_.reserve(robots);
  observations_.resize(robots);
  observations_ahead_.resize(robots);
  outputs_.resize(robots);
  decided_commands_.resize(robots);
  cameras_.reserve(robots);
  view_.field_size = Eigen::Vector2d(profile.field.length, profile.field.width);
  view_.robots.resize(robots);
  for (int team = 0; team < 2; ++team) {
    for (int number = 1; number <= fielded_[static_cast<std::size_t>(team)]; ++number) {
      agent::AgentConfig a;
      a.team = team;
      a.number = number;
      a.robot = physics::robot_spec(profile, number);
      a.field = profile.field;
      a.ball = profile.ball;
      const TeamSetup& setup = config.teams[static_cast<std::size_t>(team)];
      a.coordination.scheme = setup.scheme;
      a.coordination.seed = Random::stream(config.seed, "selection", agents_.size()).next_u64();
      agents_.emplace_back(a, playbooks[static_cast<std::size_t>(team)]);
      if (setup.start_weights) agents_.back().start_from_weights(*setup.start_weights);
      cameras_.push_back(Random::stream(config.seed, "perception", cameras_.size()));
    }
  }
  reports_.resize(robots);
  decided_reports_.resize(robots);
  refresh_reports();
  if (config.agents_thread) {
    thread_ = std::thread([this] {
      pthread_setname_np(pthread_self(), "huddle-agents");  // for top and perf
      agents_loop();
    });
  }
}

AgentPipeline::~AgentPipeline() {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_relaxed);
  frames_asked_.fetch_add(1, std::memory_order_release);
  frames_asked_.notify_one();
  thread_.join();
}

void AgentPipeline::start(double t, const physics::PhysicsWorld& world,
                          const referee::GameState& game) {
  if (observed_ahead_count_ > 0) {
    std::swap(observations_, observations_ahead_);
  } else {
    world.snapshot(truth_);
    build_view(t, truth_, game);
  }
  observed_ahead_ = std::exchange(observed_ahead_count_, 0);
  decide_game_ = game;
  decide_time_ = t;
  decided_ = true;
  if (!thread_.joinable()) {
    decide();
    return;
  }
  in_flight_ = true;
  frames_asked_.fetch_add(1, std::memory_order_release);
  frames_asked_.notify_one();
}

// The robots' observations, in robot order, once the agents' thread is past its cameras and
// until it is done; decide() takes the rest. Each robot's observation depends only on the true
// state and its own camera stream, so who takes it does not change it. In a stoppage, with no
// physics to step, the match thread reaches the frame while the other is still at its cameras,
// and waits for them (a spin, kSpins at most) rather than give up: some 4500 frames of a match
// are such, and there the agents' thread is the slower.
void AgentPipeline::observe_ahead(double t, const physics::PhysicsWorld& world,
                                  const referee::GameState& game) {
  if (!in_flight_) return;
  // A frame done is a frame past its cameras too (decide() marks 4b before it goes on).
  const std::uint32_t asked = frames_asked_.load(std::memory_order_relaxed);
  for (int spin = 0; frames_observed_.load(std::memory_order_acquire) != asked; ++spin) {
    if (spin == kSpins) return;
    spin_pause();
  }
  if (frames_done_.load(std::memory_order_acquire) != frames_done_seen_) return;
  world.snapshot(truth_);
  build_view(t, truth_, game);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    if (frames_done_.load(std::memory_order_acquire) != frames_done_seen_) break;
    observe(i, observations_ahead_[i]);
    observed_ahead_count_ = i + 1;
  }
}

// The cameras' view of the true state: the physics snapshot and who is on the field.
void AgentPipeline::build_view(double t, const physics::WorldSnapshot& truth,
                               const referee::GameState& game) {
  view_.time = t;
  view_.ball_position = truth.ball.position;
  view_.ball_velocity = truth.ball.velocity;
  for (std::size_t i = 0; i < truth.robots.size(); ++i) {
    const physics::RobotState& r = truth.robots[i];
    perception::TrueRobot& v = view_.robots[i];
    v.id = perception::RobotId{r.id.team, r.id.number};
    v.active = game.robots[i].active;
    v.pose = perception::Pose{r.pose.position, r.pose.heading};
  }
}

void AgentPipeline::observe(std::size_t i, perception::Observation& out) {
  const RobotId id = id_at(i);
  perception::observe(view_, perception::RobotId{id.team, id.number}, camera_, cameras_[i], out);
}

void AgentPipeline::await() {
  if (!in_flight_) return;
  await_change(frames_done_, frames_done_seen_);
  frames_done_seen_ = frames_done_.load(std::memory_order_acquire);
  in_flight_ = false;
  if (agents_error_) std::rethrow_exception(std::exchange(agents_error_, nullptr));
}

bool AgentPipeline::take_decisions() {
  await();
  if (!decided_) return false;
  std::swap(reports_, decided_reports_);
  std::swap(network_stats_, decided_network_stats_);
  return true;
}

net::TeamNetworkStats AgentPipeline::radio_stats(int team) const {
  return networks_[static_cast<std::size_t>(team)]->stats(team);
}

// Copied by whoever just touched the agents and radios (decide() at its end, a coach's call):
// the copies of a frame wait in decided_* until it takes effect. The agents' thread writes them,
// so that between frames no line of an agent or a radio is read from the other core: a cache
// line crossing cores is dear (on a virtual machine above all), and a frame's share of the
// agents is short.
void AgentPipeline::report_decisions() {
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    decided_reports_[i].status = agents_[i].status();
    decided_reports_[i].playbook = &agents_[i].playbook();
  }
  for (int team = 0; team < 2; ++team) {
    decided_network_stats_[static_cast<std::size_t>(team)] = radio_stats(team);
  }
}

void AgentPipeline::refresh_reports() {
  report_decisions();
  reports_ = decided_reports_;
  network_stats_ = decided_network_stats_;
}

// The agents' thread: one decide() per frame asked for, until the match ends.
void AgentPipeline::agents_loop() {
  std::uint32_t asked = 0;
  for (;;) {
    await_change(frames_asked_, asked);
    asked = frames_asked_.load(std::memory_order_acquire);
    if (stopping_.load(std::memory_order_relaxed)) return;
    try {
      decide();
    } catch (...) {
      agents_error_ = std::current_exception();
    }
    frames_done_.store(asked, std::memory_order_release);
    frames_done_.notify_one();
  }
}

// Every robot sees the frame of decide_time_, hears, decides and talks. Touches only the agents,
// their cameras, observations and outputs and the radios: the physics world, the referee and the
// log belong to the match's thread, which goes on stepping meanwhile.
void AgentPipeline::decide() {
  const double t = decide_time_;
  const referee::GameState& game = decide_game_;

  // The game controller's information, per team.
  for (int team = 0; team < 2; ++team) {
    auto& numbers = active_numbers_[static_cast<std::size_t>(team)];
    numbers.clear();
    for (int number = 1; number <= fielded_[static_cast<std::size_t>(team)]; ++number) {
      if (game.robots[index(RobotId{team, number})].active) numbers.push_back(number);
    }
  }
  std::array<agent::GameControllerInfo, 2> info;
  for (int team = 0; team < 2; ++team) {
    const auto tt = static_cast<std::size_t>(team);
    agent::GameControllerInfo& g = info[tt];
    g.phase = agent_phase(game.phase);
    g.half = game.half;
    g.game_time_left = game.game_time_left;
    g.half_time_left = game.half_time_left;
    g.our_score = game.score[tt];
    g.their_score = game.score[1 - tt];
    g.our_active = active_numbers_[tt];
    g.their_active = static_cast<int>(active_numbers_[1 - tt].size());
  }

  // 4b. Every robot's own observation (those not taken ahead, observe_ahead()).
  for (std::size_t i = observed_ahead_; i < agents_.size(); ++i) observe(i, observations_[i]);
  if (thread_.joinable()) {
    frames_observed_.store(frames_asked_.load(std::memory_order_relaxed),
                           std::memory_order_release);
  }

  // 4c. The radios deliver what is due.
  for (auto& network : networks_) network->deliver(t);

  // 4d. The agents, in (team, number) order.
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    const RobotId id = id_at(i);
    outputs_[i] = agents_[i].tick(
        t, observations_[i],
        networks_[static_cast<std::size_t>(id.team)]->inbox(net::RobotId{id.team, id.number}),
        info[static_cast<std::size_t>(id.team)]);
  }

  // 4e. Their messages go out.
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    if (!outputs_[i].message) continue;
    const RobotId id = id_at(i);
    networks_[static_cast<std::size_t>(id.team)]->send(net::RobotId{id.team, id.number},
                                                       *outputs_[i].message, t);
  }
  // 4f. What the match thread reads of them, packed, so that few cache lines cross cores.
  decided_any_event_ = false;
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    decided_commands_[i] = outputs_[i].command;
    decided_any_event_ = decided_any_event_ || !outputs_[i].events.empty();
  }
  report_decisions();
}

}  // namespace huddle::sim::match
