#include "sim/match/match.h"

#include <pthread.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <thread>
#include <utility>

#include "compiler/ir/ir_json.h"
#include "compiler/ir/names.h"
#include "compiler/ir/validate.h"
#include "sim/common/random.h"
#include "sim/perception/camera.h"
#include "sim/perception/true_world_view.h"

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

LogPose log_pose(const Eigen::Vector2d& position, double heading) {
  return {position.x(), position.y(), heading};
}

// A name of the playbook's plays or roles, "" for an index outside it (none, or an index of a
// playbook just replaced).
template <class Items>
std::string_view name_at(const Items& items, std::int32_t index) {
  if (index < 0 || static_cast<std::size_t>(index) >= items.size()) return {};
  return items[static_cast<std::size_t>(index)].name;
}

LogValue name_or_null(std::string_view name) {
  if (name.empty()) return std::monostate{};
  return std::string(name);
}

LogValue robot_or_null(int number) {
  if (number < 1) return std::monostate{};
  return static_cast<std::int64_t>(number);
}

LogValue point(const Eigen::Vector2d& p) { return std::vector<double>{p.x(), p.y()}; }

std::string event_kind(coord::EventKind kind) {
  switch (kind) {
    case coord::EventKind::PlayChanged:
      return "play_change";
    case coord::EventKind::RoleChanged:
      return "role_change";
    case coord::EventKind::LeaderChanged:
      return "leader_change";
    case coord::EventKind::FallbackEntered:
      return "fallback_entered";
    case coord::EventKind::FallbackLeft:
      return "fallback_left";
    case coord::EventKind::ForbidHeld:
      return "forbid_held";
  }
  return "?";
}

}  // namespace

std::string playbook_hash(const ir::Playbook& playbook) {
  return fnv1a64_hex(ir::to_json_text(playbook));
}

std::optional<physics::Profile> match_profile(const MatchConfig& config) {
  const physics::Profile* named = physics::find_profile(config.profile);
  if (named == nullptr) return std::nullopt;
  physics::Profile profile = *named;
  if (config.half_seconds) profile.half_seconds = *config.half_seconds;
  for (const TeamSetup& team : config.teams) {
    if (team.playbook) {
      profile.team_size = team.playbook->team_size;
      break;
    }
  }
  return profile;
}

LogHeader match_log_header(const MatchConfig& config, const physics::Profile& profile) {
  LogHeader header;
  header.seed = config.seed;
  header.profile = profile.name;
  header.team_size = profile.team_size;
  header.half_seconds = profile.half_seconds;
  header.step_seconds = profile.step_seconds;
  header.state_rate = config.state_rate;
  for (int team = 0; team < 2; ++team) {
    const TeamSetup& setup = config.teams[static_cast<std::size_t>(team)];
    LogTeam& out = header.teams[static_cast<std::size_t>(team)];
    out.team = team;
    if (!setup.playbook) continue;
    const ir::Playbook& playbook = *setup.playbook;
    out.name = playbook.source;
    out.ir_hash = playbook_hash(playbook);
    out.scheme = std::string(ir::name(setup.scheme ? *setup.scheme : playbook.scheme));
    out.team_size = playbook.team_size;
    out.default_play = std::string(name_at(playbook.plays, playbook.default_play));
    for (const ir::Play& play : playbook.plays) out.plays.push_back(play.name);
    for (const ir::Role& role : playbook.roles) {
      out.roles.push_back(role.name);
      out.regions.push_back({role.region.x0, role.region.y0, role.region.x1, role.region.y1});
    }
  }
  header.configuration_json = match_config_json(config);
  return header;
}

// ---------------------------------------------------------------------------------------------

struct Match::Impl {
  Impl(MatchConfig c, LogSink* sink, physics::PhysicsRecording* recording)
      : config(std::move(c)),
        profile(checked_profile(config)),
        world(profile, recording),
        referee(world, referee_config(), config.faults),
        camera(config.camera ? *config.camera : profile_camera(config.profile)),
        log(sink != nullptr ? std::optional<LogWriter>(std::in_place, *sink) : std::nullopt) {
    const int n = profile.team_size;
    for (int team = 0; team < 2; ++team) {
      const auto t = static_cast<std::size_t>(team);
      playbooks[t] = config.teams[t].playbook;
      net::NetworkConfig network_config = config.network[t];
      network_config.seed = Random::stream(config.seed, "match.network", t).next_u64();
      for (const referee::NetworkOutage& outage : config.faults.network_outages) {
        if (outage.team == team) {
          network_config.outages.push_back(
              net::Outage{outage.team, outage.start, outage.end, outage.robots});
        }
      }
      networks[t] = std::make_unique<net::Network<agent::TeamMessage>>(network_config,
                                                                       std::array<int, 2>{n, n});
      active_numbers[t].reserve(static_cast<std::size_t>(n));
    }
    const std::size_t robots = static_cast<std::size_t>(2 * n);
    agents.reserve(robots);
    observations.resize(robots);
    observations_ahead.resize(robots);
    outputs.resize(robots);
    decided_commands.resize(robots);
    cameras.reserve(robots);
    view.field_size = Eigen::Vector2d(profile.field.length, profile.field.width);
    view.robots.resize(robots);
    for (int team = 0; team < 2; ++team) {
      for (int number = 1; number <= n; ++number) {
        agent::AgentConfig a;
        a.team = team;
        a.number = number;
        a.robot = physics::robot_spec(profile, number);
        a.field = profile.field;
        a.ball = profile.ball;
        a.coordination.scheme = config.teams[static_cast<std::size_t>(team)].scheme;
        agents.emplace_back(a, playbooks[static_cast<std::size_t>(team)]);
        cameras.push_back(Random::stream(config.seed, "perception", cameras.size()));
      }
    }
    state_interval =
        std::max<std::int64_t>(1, std::llround(1.0 / (config.state_rate * profile.step_seconds)));
    // A camera faster than the physics step sees every tick.
    const double frame_step = camera.frame_rate * profile.step_seconds;
    ticks_per_frame =
        std::isfinite(frame_step) && frame_step > 0 && frame_step < 1 ? 1.0 / frame_step : 1.0;
    state.robots.resize(robots);
    reports.resize(robots);
    decided_reports.resize(robots);
    refresh_reports();
    events.reserve(64);
    if (log) {
      log->write_header(match_log_header(config, profile));
      capture_state();
      flush_state();
    }
    if (config.agents_thread) {
      agents_thread = std::thread([this] {
        pthread_setname_np(pthread_self(), "huddle-agents");  // for top and perf
        agents_loop();
      });
    }
  }

  ~Impl() {
    if (!agents_thread.joinable()) return;
    stopping.store(true, std::memory_order_relaxed);
    frames_asked.fetch_add(1, std::memory_order_release);
    frames_asked.notify_one();
    agents_thread.join();
  }

  static physics::Profile checked_profile(const MatchConfig& config) {
    const std::vector<std::string> problems = match_config_problems(config);
    if (!problems.empty()) {
      std::string message = "the match cannot be played:";
      for (const std::string& problem : problems) message += "\n  " + problem;
      throw std::invalid_argument(message);
    }
    return *match_profile(config);
  }

  referee::RefereeConfig referee_config() const {
    referee::RefereeConfig r = config.referee;
    r.seed = Random::stream(config.seed, "match.referee").next_u64();
    return r;
  }

  std::size_t index(RobotId id) const {
    return static_cast<std::size_t>(id.team * profile.team_size + id.number - 1);
  }
  RobotId id_at(std::size_t i) const {
    const int n = profile.team_size;
    return RobotId{static_cast<int>(i) / n, static_cast<int>(i) % n + 1};
  }
  double now() const { return referee.match_time(); }

  // --- events --------------------------------------------------------------------------------

  LogEvent& add_event(double time, std::string_view kind) {
    if (event_count == events.size()) events.emplace_back();
    LogEvent& e = events[event_count++];
    e.time = time;
    e.kind.assign(kind);
    e.fields.clear();
    return e;
  }
  static void add(LogEvent& e, std::string_view key, LogValue value) {
    e.fields.push_back(LogField{std::string(key), std::move(value)});
  }
  static void add_robot(LogEvent& e, RobotId id) {
    add(e, "team", static_cast<std::int64_t>(id.team));
    add(e, "number", static_cast<std::int64_t>(id.number));
  }

  void coordination_event(RobotId id, const coord::CoordinationEvent& c, double time) {
    const ir::Playbook& playbook = agents[index(id)].playbook();
    LogEvent& e = add_event(time, event_kind(c.kind));
    add_robot(e, id);
    switch (c.kind) {
      case coord::EventKind::RoleChanged:
        add(e, "from", name_or_null(name_at(playbook.roles, c.from)));
        add(e, "to", name_or_null(name_at(playbook.roles, c.to)));
        break;
      case coord::EventKind::LeaderChanged:
        add(e, "from", robot_or_null(c.from));
        add(e, "to", robot_or_null(c.to));
        break;
      case coord::EventKind::PlayChanged:
      case coord::EventKind::FallbackEntered:
      case coord::EventKind::FallbackLeft:
      case coord::EventKind::ForbidHeld:
        add(e, "from", name_or_null(name_at(playbook.plays, c.from)));
        add(e, "to", name_or_null(name_at(playbook.plays, c.to)));
        break;
    }
    add(e, "reason", std::string(coord::name(c.reason)));
  }

  void referee_event(const referee::RefereeEvent& r) {
    using K = referee::RefereeEventKind;
    const double t = r.match_time;
    switch (r.kind) {
      case K::Goal: {
        LogEvent& e = add_event(t, "goal");
        add(e, "team", static_cast<std::int64_t>(r.team));
        const auto& score = referee.state().score;
        add(e, "score",
            std::vector<double>{static_cast<double>(score[0]), static_cast<double>(score[1])});
        add(e, "position", point(r.position));
        break;
      }
      case K::OutOfPlay: {
        LogEvent& e = add_event(t, "out_of_play");
        add(e, "last_touch", r.team < 0 ? LogValue{} : LogValue{std::int64_t{r.team}});
        add(e, "position", point(r.position));
        break;
      }
      case K::Restart: {
        LogEvent& e = add_event(t, "restart");
        add(e, "restart", std::string(referee::to_string(r.restart)));
        add(e, "team", r.team < 0 ? LogValue{} : LogValue{std::int64_t{r.team}});
        add(e, "position", point(r.position));
        break;
      }
      case K::BallDropped: {
        LogEvent& e = add_event(t, "ball_dropped");
        add(e, "position", point(r.position));
        break;
      }
      case K::PenaltyStart: {
        LogEvent& e = add_event(t, "penalty");
        add_robot(e, r.robot);
        add(e, "reason", std::string(referee::to_string(r.reason)));
        add(e, "until", r.until);
        break;
      }
      case K::PenaltyEnd: {
        LogEvent& e = add_event(t, "return");
        add_robot(e, r.robot);
        add(e, "position", point(r.position));
        break;
      }
      case K::Crash: {
        LogEvent& e = add_event(t, "crash");
        add_robot(e, r.robot);
        add(e, "reason", std::string(referee::to_string(r.reason)));
        break;
      }
      case K::HalfTime:
        add_event(t, "halftime");
        break;
      case K::SecondHalf:
        add_event(t, "second_half");
        break;
      case K::TimeoutStart: {
        LogEvent& e = add_event(t, "timeout");
        add(e, "team", static_cast<std::int64_t>(r.team));
        break;
      }
      case K::TimeoutEnd: {
        LogEvent& e = add_event(t, "resume");
        add(e, "team", static_cast<std::int64_t>(r.team));
        break;
      }
      case K::FullTime:
        add_event(t, "full_time");
        break;
      case K::LeaderCrashRequested:
        pending_leader_crashes.push_back(r.team);
        break;
      case K::NetworkOutageStart: {
        LogEvent& e = add_event(t, "network_outage_start");
        add(e, "team", static_cast<std::int64_t>(r.team));
        break;
      }
      case K::NetworkOutageEnd: {
        LogEvent& e = add_event(t, "network_outage_end");
        add(e, "team", static_cast<std::int64_t>(r.team));
        break;
      }
    }
  }

  // --- the tick ------------------------------------------------------------------------------

  bool active(const referee::GameState& game, std::size_t i) const { return game.robots[i].active; }

  // The lowest-numbered robot of `team` on the field whose agent believes it leads; -1: none.
  int believed_leader(int team) const {
    const referee::GameState& game = referee.state();
    for (int number = 1; number <= profile.team_size; ++number) {
      const std::size_t i = index(RobotId{team, number});
      if (active(game, i) && reports[i].status.leader == number) return number;
    }
    return -1;
  }

  void resolve_leader_crashes(double t) {
    for (int team : pending_leader_crashes) {
      int number = believed_leader(team);
      const char* rule = "believed_leader";
      if (number < 0) {
        rule = "lowest_active";
        const referee::GameState& game = referee.state();
        for (int n = 1; n <= profile.team_size; ++n) {
          if (active(game, index(RobotId{team, n}))) {
            number = n;
            break;
          }
        }
      }
      LogEvent& e = add_event(t, "leader_crash");
      add(e, "team", static_cast<std::int64_t>(team));
      add(e, "number", robot_or_null(number));
      add(e, "rule", number < 0 ? LogValue{} : LogValue{std::string(rule)});
      if (number > 0) referee.crash_robot(RobotId{team, number});
    }
    pending_leader_crashes.clear();
  }

  // The tick of camera frame `k` (match.h): floor(k x ticks per frame). The slack keeps a product
  // that should be whole (3 x 10/3) from rounding down a tick.
  std::int64_t frame_tick(std::int64_t k) const {
    return static_cast<std::int64_t>(std::floor(static_cast<double>(k) * ticks_per_frame + 1e-9));
  }

  void tick() {
    if (referee.finished()) return;
    // The coach's calls since the last tick lead this tick's events; the log has them already.
    event_count = 0;
    for (LogEvent& e : coach_events) add_event(e.time, e.kind).fields = std::move(e.fields);
    coach_events.clear();
    const std::size_t carried = event_count;

    const double t = now();
    const bool frame = tick_count == next_frame_tick;
    // 1. At a frame, what the agents decided at the previous one takes effect.
    if (frame) {
      observe_ahead(t);
      apply_decisions(t);
    }

    // 2. Leader crashes asked for by the fault script.
    resolve_leader_crashes(t);

    if (frame) {
      // 3. Their motion commands go to physics for every robot on the field; physics holds
      // them until the next frame.
      if (decided) {
        const referee::GameState& current = referee.state();
        for (std::size_t i = 0; i < agents.size(); ++i) {
          if (!active(current, i)) continue;
          world.set_command(id_at(i), decided_commands[i]);
        }
        decided = false;
      }
      // 4. The agents see this frame and decide, on their own thread while physics goes on.
      start_decisions(t);
      ++frame_count;
      next_frame_tick = std::max(tick_count + 1, frame_tick(frame_count));
    }

    // 5. The rules, and physics when the ball is in play.
    referee.step();
    ++tick_count;

    // 6. The referee's events; a state record when due.
    for (const referee::RefereeEvent& r : referee.poll_events()) referee_event(r);
    if (log) {
      flush_state();
      for (std::size_t e = carried; e < event_count; ++e) log->write_event(events[e]);
      if (tick_count % state_interval == 0) capture_state();
    }
  }

  // --- the agents' decisions ------------------------------------------------------------------

  // Step 4: the true state at `t` for the cameras, then decide() here or on the agents' thread.
  void start_decisions(double t) {
    if (observed_ahead_count > 0) {
      std::swap(observations, observations_ahead);
    } else {
      world.snapshot(truth);
      build_view(t, referee.state());
    }
    observed_ahead = std::exchange(observed_ahead_count, 0);
    decide_game = referee.state();
    decide_time = t;
    decided = true;
    if (!agents_thread.joinable()) {
      decide();
      return;
    }
    in_flight = true;
    frames_asked.fetch_add(1, std::memory_order_release);
    frames_asked.notify_one();
  }

  // Step 4b ahead of time, while this thread would only wait: when the agents' thread is still
  // on the last frame, the robots' observations of this frame are taken here, in robot order,
  // once that thread is past its cameras and until it is done; decide() takes the rest. Each
  // robot's observation depends only on the true state and its own camera stream, so who takes
  // it does not change it. Not with a leader crash pending: that changes the true state before
  // step 4. In a stoppage, with no physics to step, this thread reaches the frame while the
  // other is still at its cameras, and waits for them (a spin, kSpins at most) rather than give
  // up: some 4500 frames of a match are such, and there the agents' thread is the slower.
  void observe_ahead(double t) {
    if (!in_flight || !pending_leader_crashes.empty()) return;
    // A frame done is a frame past its cameras too (decide() marks 4b before it goes on).
    const std::uint32_t asked = frames_asked.load(std::memory_order_relaxed);
    for (int spin = 0; frames_observed.load(std::memory_order_acquire) != asked; ++spin) {
      if (spin == kSpins) return;
      spin_pause();
    }
    if (frames_done.load(std::memory_order_acquire) != frames_done_seen) return;
    world.snapshot(truth);
    build_view(t, referee.state());
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (frames_done.load(std::memory_order_acquire) != frames_done_seen) break;
      observe(i, observations_ahead[i]);
      observed_ahead_count = i + 1;
    }
  }

  // The cameras' view of the true state: the physics snapshot `truth` and who is on the field.
  void build_view(double t, const referee::GameState& game) {
    view.time = t;
    view.ball_position = truth.ball.position;
    view.ball_velocity = truth.ball.velocity;
    for (std::size_t i = 0; i < truth.robots.size(); ++i) {
      const physics::RobotState& r = truth.robots[i];
      perception::TrueRobot& v = view.robots[i];
      v.id = perception::RobotId{r.id.team, r.id.number};
      v.active = game.robots[i].active;
      v.pose = perception::Pose{r.pose.position, r.pose.heading};
    }
  }

  void observe(std::size_t i, perception::Observation& out) {
    const RobotId id = id_at(i);
    perception::observe(view, perception::RobotId{id.team, id.number}, camera, cameras[i], out);
  }

  // Waits until the agents' thread is idle (it has finished the frame it was given): from then
  // on this thread may touch the agents and their radios. Rethrows what decide() threw there.
  void await_decisions() {
    if (!in_flight) return;
    await_change(frames_done, frames_done_seen);
    frames_done_seen = frames_done.load(std::memory_order_acquire);
    in_flight = false;
    if (agents_error) std::rethrow_exception(std::exchange(agents_error, nullptr));
  }

  // Step 1: the decisions of the last frame take effect: their coordination events are logged,
  // stamped now, and the viewers' and log's view of every agent (its report) is brought up to
  // date, with the leaders' changes that follow. The motion commands go to physics in step 3.
  void apply_decisions(double t) {
    await_decisions();
    if (!decided) return;
    for (std::size_t i = 0; decided_any_event && i < agents.size(); ++i) {
      for (const coord::CoordinationEvent& c : outputs[i].events) {
        coordination_event(id_at(i), c, t);
      }
    }
    std::swap(reports, decided_reports);
    std::swap(network_stats, decided_network_stats);
    for (int team = 0; team < 2; ++team) {
      const int leader = believed_leader(team);
      int& last = leaders[static_cast<std::size_t>(team)];
      if (leader != last) {
        LogEvent& e = add_event(t, "team_leader_change");
        add(e, "team", static_cast<std::int64_t>(team));
        add(e, "from", robot_or_null(last));
        add(e, "to", robot_or_null(leader));
        last = leader;
      }
      report_split_leadership(team, t);
    }
  }

  // Two robots or more on the field that each believe they lead (a partition: each side elects
  // its own) are reported when it starts, with every such robot, and when one leader is left.
  void report_split_leadership(int team, double t) {
    const referee::GameState& game = referee.state();
    std::vector<double>& leading = leading_scratch;
    leading.clear();
    for (int number = 1; number <= profile.team_size; ++number) {
      const std::size_t i = index(RobotId{team, number});
      if (active(game, i) && reports[i].status.leader == number) {
        leading.push_back(static_cast<double>(number));
      }
    }
    bool& split = split_leadership[static_cast<std::size_t>(team)];
    if (leading.size() >= 2 && !split) {
      LogEvent& e = add_event(t, "leaders_split");
      add(e, "team", static_cast<std::int64_t>(team));
      add(e, "leaders", leading);
      split = true;
    } else if (leading.size() < 2 && split) {
      LogEvent& e = add_event(t, "leaders_merged");
      add(e, "team", static_cast<std::int64_t>(team));
      add(e, "leader", robot_or_null(believed_leader(team)));
      split = false;
    }
  }

  // What the log and the viewers read of each agent and radio, copied by whoever just touched
  // them (decide() at its end, a coach's call): between frames this thread reads the copies,
  // never the agents, which the agents' thread is changing. The copies of a frame wait in
  // decided_* until it takes effect. The agents' thread writes them, so that between frames no
  // line of an agent or a radio is read from the other core: on a virtual machine a cache line
  // crossing cores costs some 200 ns, and a frame's share of the agents is a few microseconds.
  void report_decisions() {
    for (std::size_t i = 0; i < agents.size(); ++i) {
      decided_reports[i].status = agents[i].status();
      decided_reports[i].playbook = &agents[i].playbook();
    }
    for (int team = 0; team < 2; ++team) {
      const auto tt = static_cast<std::size_t>(team);
      decided_network_stats[tt] = networks[tt]->stats(team);
    }
  }

  // After a coach's change, while the agents' thread is idle: the reports show the agents as
  // they are now, and so will the frame waiting to take effect.
  void refresh_reports() {
    report_decisions();
    reports = decided_reports;
    network_stats = decided_network_stats;
  }

  // The agents' thread: one decide() per frame asked for, until the match ends.
  void agents_loop() {
    std::uint32_t asked = 0;
    for (;;) {
      await_change(frames_asked, asked);
      asked = frames_asked.load(std::memory_order_acquire);
      if (stopping.load(std::memory_order_relaxed)) return;
      try {
        decide();
      } catch (...) {
        agents_error = std::current_exception();
      }
      frames_done.store(asked, std::memory_order_release);
      frames_done.notify_one();
    }
  }

  // How long a thread spins on the other's progress before it blocks or gives up: 4000 pause
  // instructions, some 70 us on this project's machines (a pause's length differs between
  // processors), several frames' share of either thread.
  static constexpr int kSpins = 4000;
  static void spin_pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  // Waits until `counter` is no longer `seen`: a short spin first, as the other thread's share
  // of a frame takes microseconds and a futex wake-up costs as much, then a blocking wait.
  static void await_change(const std::atomic<std::uint32_t>& counter, std::uint32_t seen) {
    for (int spin = 0; spin < kSpins; ++spin) {
      if (counter.load(std::memory_order_acquire) != seen) return;
      spin_pause();
    }
    while (counter.load(std::memory_order_acquire) == seen) {
      counter.wait(seen, std::memory_order_acquire);
    }
  }

  // Every robot sees the frame of decide_time, hears, decides and talks. Touches only the
  // agents, their cameras, observations and outputs and the radios: the physics world, the
  // referee and the log belong to the match's thread, which goes on stepping meanwhile.
  void decide() {
    const double t = decide_time;
    const referee::GameState& game = decide_game;

    // The game controller's information, per team.
    for (int team = 0; team < 2; ++team) {
      auto& numbers = active_numbers[static_cast<std::size_t>(team)];
      numbers.clear();
      for (int number = 1; number <= profile.team_size; ++number) {
        if (active(game, index(RobotId{team, number}))) numbers.push_back(number);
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
      g.our_active = active_numbers[tt];
      g.their_active = static_cast<int>(active_numbers[1 - tt].size());
    }

    // 4b. Every robot's own observation (those not taken ahead, observe_ahead()).
    for (std::size_t i = observed_ahead; i < agents.size(); ++i) observe(i, observations[i]);
    if (agents_thread.joinable()) {
      frames_observed.store(frames_asked.load(std::memory_order_relaxed),
                            std::memory_order_release);
    }

    // 4c. The radios deliver what is due.
    for (auto& network : networks) network->deliver(t);

    // 4d. The agents, in (team, number) order.
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const RobotId id = id_at(i);
      outputs[i] = agents[i].tick(
          t, observations[i],
          networks[static_cast<std::size_t>(id.team)]->inbox(net::RobotId{id.team, id.number}),
          info[static_cast<std::size_t>(id.team)]);
    }

    // 4e. Their messages go out.
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (!outputs[i].message) continue;
      const RobotId id = id_at(i);
      networks[static_cast<std::size_t>(id.team)]->send(net::RobotId{id.team, id.number},
                                                        *outputs[i].message, t);
    }
    // 4f. What the match thread reads of them, packed, so that few cache lines cross cores.
    decided_any_event = false;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      decided_commands[i] = outputs[i].command;
      decided_any_event = decided_any_event || !outputs[i].events.empty();
    }
    report_decisions();
  }

  // A state record is captured at its tick and formatted at the next log write (the next tick's,
  // a coach's, the end's), so the log's order is unchanged. Legged state records fall on the
  // last tick of a four-tick frame, the longest for this thread; formatted a tick later they
  // land in a three-tick frame, while the agents' thread is still deciding.
  void flush_state() {
    if (!state_pending) return;
    state_pending = false;
    log->write_state(state);
  }

  void capture_state() {
    const double t = now();
    const referee::GameState& game = referee.state();
    world.snapshot(state_truth);
    state.time = t;
    state.phase.assign(referee::to_string(game.phase));
    state.half = game.half;
    state.half_time_left = game.half_time_left;
    state.game_time_left = game.game_time_left;
    state.score = game.score;
    state.ball = LogPoint{state_truth.ball.position.x(), state_truth.ball.position.y()};
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const physics::RobotState& r = state_truth.robots[i];
      const agent::AgentStatus& s = reports[i].status;
      const ir::Playbook& playbook = *reports[i].playbook;
      LogRobot& out = state.robots[i];
      out.team = r.id.team;
      out.number = r.id.number;
      out.active = game.robots[i].active;
      out.pose = log_pose(r.pose.position, r.pose.heading);
      out.belief = log_pose(s.pose.position, s.pose.heading);
      if (s.ball_known) {
        out.ball_belief = LogPoint{s.ball.x(), s.ball.y()};
      } else {
        out.ball_belief.reset();
      }
      out.play.assign(name_at(playbook.plays, s.play));
      out.role.assign(name_at(playbook.roles, s.role));
      out.action.assign(behavior::name(s.action));
      out.fallback = s.fallback;
      out.leader = s.leader;
    }
    state_pending = true;
    last_state_time = t;
  }

  void finish() {
    await_decisions();  // the last frame's decisions never take effect
    if (finished_log) return;
    finished_log = true;
    if (!log) return;
    flush_state();
    if (now() != last_state_time) capture_state();
    flush_state();
    LogEnd end;
    end.time = now();
    end.score = referee.state().score;
    end.ticks = tick_count;
    end.physics_steps = world.steps();
    end.finished = referee.finished();
    for (int team = 0; team < 2; ++team) {
      const net::TeamNetworkStats& s = networks[static_cast<std::size_t>(team)]->stats(team);
      LogNetwork& n = end.network[static_cast<std::size_t>(team)];
      n.sent = static_cast<std::int64_t>(s.sent);
      n.rate_capped = static_cast<std::int64_t>(s.rate_capped);
      n.delivered = static_cast<std::int64_t>(s.delivered);
      n.lost = static_cast<std::int64_t>(s.lost);
      n.blacked_out = static_cast<std::int64_t>(s.blacked_out);
      n.overflowed = static_cast<std::int64_t>(s.overflowed);
      n.mean_latency = s.mean_latency();
    }
    log->write_end(end);
  }

  // --- the coach -----------------------------------------------------------------------------

  CoachResult coach(int team, std::string_view action, CoachResult result,
                    std::vector<LogField> details = {}) {
    LogEvent e;
    e.time = now();
    e.kind = "coach";
    add(e, "team", static_cast<std::int64_t>(team));
    add(e, "action", std::string(action));
    for (LogField& field : details) e.fields.push_back(std::move(field));
    add(e, "accepted", result.accepted);
    add(e, "reason", result.accepted ? LogValue{} : LogValue{result.reason});
    if (log) {
      flush_state();
      log->write_event(e);
    }
    coach_events.push_back(std::move(e));
    return result;
  }

  static bool valid_team(int team) { return team == 0 || team == 1; }

  CoachPermissions permissions(int team) const {
    CoachPermissions p;
    if (!valid_team(team)) return p;
    const referee::GameState& game = referee.state();
    const bool over = game.phase == referee::GamePhase::FullTime;
    p.timeout = !over && game.phase != referee::GamePhase::HalfTime &&
                game.phase != referee::GamePhase::Timeout &&
                !game.timeout_used[static_cast<std::size_t>(team)];
    p.resume = game.phase == referee::GamePhase::Timeout && game.timeout_team == team;
    p.change_strategy =
        game.phase == referee::GamePhase::HalfTime || game.phase == referee::GamePhase::Timeout;
    return p;
  }

  // Why a strategy change is refused now, or "" when it is allowed.
  std::string strategy_refusal(int team) const {
    if (!valid_team(team)) return "unknown team";
    if (permissions(team).change_strategy) return "";
    switch (referee.state().phase) {
      case referee::GamePhase::FullTime:
        return "the game is over";
      default:
        return "strategy changes are allowed only at halftime or during a timeout";
    }
  }

  MatchConfig config;
  physics::Profile profile;
  physics::PhysicsWorld world;
  referee::Referee referee;
  perception::CameraModel camera;
  std::optional<LogWriter> log;  // empty: no log
  std::array<std::shared_ptr<const ir::Playbook>, 2> playbooks;
  std::array<std::unique_ptr<net::Network<agent::TeamMessage>>, 2> networks;
  std::vector<agent::Agent> agents;  // (team, number) order
  std::vector<Random> cameras;       // each robot's perception stream
  std::vector<perception::Observation> observations;
  // This frame's first observations, taken by observe_ahead() while the agents' thread finished
  // the last frame: observed_ahead_count of them, this thread's until start_decisions() makes
  // them the frame's (observed_ahead, read by decide()).
  std::vector<perception::Observation> observations_ahead;
  std::size_t observed_ahead_count = 0;
  std::size_t observed_ahead = 0;
  std::vector<agent::AgentOutput> outputs;
  std::vector<MotionCommand> decided_commands;  // outputs' commands, side by side (4f)
  std::array<std::vector<int>, 2> active_numbers;
  physics::WorldSnapshot truth;    // the frame's, from which build_view() makes `view`
  referee::GameState decide_game;  // the frame's, for the game-controller information
  double decide_time = 0;
  perception::TrueWorldView view;
  // What the log and the viewers read of the agents and radios (report_decisions()).
  struct AgentReport {
    agent::AgentStatus status;
    const ir::Playbook* playbook = nullptr;  // the agent's; names status.play and status.role
  };
  std::vector<AgentReport> reports;
  std::array<net::TeamNetworkStats, 2> network_stats;
  std::vector<AgentReport> decided_reports;  // the last frame's, until it takes effect
  std::array<net::TeamNetworkStats, 2> decided_network_stats;
  physics::WorldSnapshot state_truth;  // capture_state()'s
  bool state_pending = false;          // `state` is captured and not yet written
  bool decided = false;                // a frame was decided and has not taken effect yet
  // The agents' thread (MatchConfig::agents_thread): frames_asked counts the frames handed to
  // it, frames_done those it finished. in_flight and frames_done_seen are the match thread's.
  // What each thread writes for the other has a cache line of its own, apart from the fields
  // that only this thread uses: a write to a line makes the other core fetch it again, and two
  // threads writing one line would fetch it to and fro.
  std::thread agents_thread;
  alignas(64) std::atomic<std::uint32_t> frames_asked{0};  // this thread's writes
  std::atomic<bool> stopping{false};
  alignas(64) std::atomic<std::uint32_t> frames_done{0};  // the agents' thread's writes
  std::atomic<std::uint32_t> frames_observed{0};  // the last frame whose 4b the agents' thread did
  bool decided_any_event = false;                 // has any of outputs a coordination event (4f)
  std::exception_ptr agents_error;
  alignas(64) bool in_flight = false;
  std::uint32_t frames_done_seen = 0;
  std::array<int, 2> leaders = {-1, -1};
  std::array<bool, 2> split_leadership = {false, false};  // per team: two leaders or more now
  std::vector<double> leading_scratch;  // report_split_leadership's, kept to spare allocations
  std::vector<int> pending_leader_crashes;
  std::vector<LogEvent> events;  // this tick's, the first event_count of them
  std::size_t event_count = 0;
  std::vector<LogEvent> coach_events;  // since the last tick
  LogState state;
  std::int64_t state_interval = 10;
  std::int64_t tick_count = 0;
  double ticks_per_frame = 1;        // physics ticks per camera frame, >= 1
  std::int64_t frame_count = 0;      // camera frames (decision ticks) so far
  std::int64_t next_frame_tick = 0;  // tick_count of the next frame
  double last_state_time = -1;
  bool finished_log = false;
};

Match::Match(MatchConfig config, LogSink* log, physics::PhysicsRecording* physics_recording)
    : impl_(std::make_unique<Impl>(std::move(config), log, physics_recording)) {}

Match::~Match() = default;

void Match::tick() { impl_->tick(); }

void Match::run() {
  while (!impl_->referee.finished()) impl_->tick();
  impl_->finish();
}

void Match::finish() { impl_->finish(); }

bool Match::finished() const { return impl_->referee.finished(); }
double Match::time() const { return impl_->now(); }
std::int64_t Match::ticks() const { return impl_->tick_count; }
std::int64_t Match::physics_steps() const { return impl_->world.steps(); }
std::int64_t Match::decisions() const { return impl_->frame_count; }
const referee::GameState& Match::game_state() const { return impl_->referee.state(); }

std::span<const LogEvent> Match::recent_events() const {
  return {impl_->events.data(), impl_->event_count};
}

MatchSnapshot Match::snapshot() const {
  impl_->await_decisions();
  const Impl& m = *impl_;
  MatchSnapshot s;
  s.time = m.now();
  s.ticks = m.tick_count;
  s.game = m.referee.state();
  const physics::WorldSnapshot truth = m.world.snapshot();
  s.ball = truth.ball;
  s.robots.reserve(m.agents.size());
  for (std::size_t i = 0; i < m.agents.size(); ++i) {
    RobotSnapshot r;
    r.id = truth.robots[i].id;
    r.active = s.game.robots[i].active;
    r.penalised = s.game.robots[i].penalised;
    r.crashed = s.game.robots[i].crashed;
    r.pose = truth.robots[i].pose;
    r.status = m.reports[i].status;
    const ir::Playbook& playbook = *m.reports[i].playbook;
    r.play = std::string(name_at(playbook.plays, r.status.play));
    r.role = std::string(name_at(playbook.roles, r.status.role));
    s.robots.push_back(std::move(r));
  }
  for (int team = 0; team < 2; ++team) {
    const auto t = static_cast<std::size_t>(team);
    s.leader[t] = m.believed_leader(team);
    s.network[t] = m.network_stats[t];
    s.playbook[t] = m.playbooks[t]->source;
  }
  return s;
}

CoachResult Match::request_timeout(int team) {
  if (!Impl::valid_team(team)) return impl_->coach(team, "timeout", {false, "unknown team"});
  const referee::RequestResult r = impl_->referee.request_timeout(team);
  return impl_->coach(team, "timeout", {r.accepted, r.reason});
}

CoachResult Match::resume(int team) {
  if (!Impl::valid_team(team)) return impl_->coach(team, "resume", {false, "unknown team"});
  const referee::RequestResult r = impl_->referee.resume(team);
  return impl_->coach(team, "resume", {r.accepted, r.reason});
}

CoachResult Match::force_play(int team, std::string_view play, double hold_seconds) {
  Impl& m = *impl_;
  m.await_decisions();
  std::vector<LogField> details;
  details.push_back({"play", std::string(play)});
  details.push_back({"hold", std::isfinite(hold_seconds) ? LogValue{hold_seconds} : LogValue{}});
  if (std::string refusal = m.strategy_refusal(team); !refusal.empty()) {
    return m.coach(team, "force_play", {false, refusal}, std::move(details));
  }
  if (!(hold_seconds >= 0)) {
    return m.coach(team, "force_play", {false, "the hold must be a number of seconds >= 0"},
                   std::move(details));
  }
  const ir::Playbook& playbook = *m.playbooks[static_cast<std::size_t>(team)];
  const auto it = std::find_if(playbook.plays.begin(), playbook.plays.end(),
                               [&](const ir::Play& p) { return p.name == play; });
  if (it == playbook.plays.end()) {
    return m.coach(team, "force_play",
                   {false, "no play `" + std::string(play) + "` in " + playbook.source},
                   std::move(details));
  }
  const auto index = static_cast<std::int32_t>(it - playbook.plays.begin());
  for (std::size_t i = 0; i < m.agents.size(); ++i) {
    if (m.id_at(i).team == team) m.agents[i].force_play(index, hold_seconds);
  }
  m.refresh_reports();
  return m.coach(team, "force_play", {true, ""}, std::move(details));
}

CoachResult Match::set_weights(int team, std::span<const double> weights) {
  Impl& m = *impl_;
  m.await_decisions();
  std::vector<LogField> details;
  details.push_back({"weights", std::vector<double>(weights.begin(), weights.end())});
  if (std::string refusal = m.strategy_refusal(team); !refusal.empty()) {
    return m.coach(team, "set_weights", {false, refusal}, std::move(details));
  }
  const ir::Playbook& playbook = *m.playbooks[static_cast<std::size_t>(team)];
  if (weights.size() != playbook.plays.size()) {
    return m.coach(team, "set_weights",
                   {false, std::to_string(playbook.plays.size()) + " weights needed (one per " +
                               "play), not " + std::to_string(weights.size())},
                   std::move(details));
  }
  for (double w : weights) {
    if (!std::isfinite(w)) {
      return m.coach(team, "set_weights", {false, "every weight must be a finite number"},
                     std::move(details));
    }
  }
  auto changed = std::make_shared<ir::Playbook>(playbook);
  for (std::size_t p = 0; p < weights.size(); ++p) changed->plays[p].weight = weights[p];
  for (std::size_t i = 0; i < m.agents.size(); ++i) {
    if (m.id_at(i).team == team) m.agents[i].set_weights(weights);
  }
  m.playbooks[static_cast<std::size_t>(team)] = std::move(changed);
  m.refresh_reports();  // the agents' playbooks changed: the reports must not name the old ones
  return m.coach(team, "set_weights", {true, ""}, std::move(details));
}

CoachResult Match::replace_playbook(int team, std::shared_ptr<const ir::Playbook> playbook) {
  Impl& m = *impl_;
  m.await_decisions();
  std::vector<LogField> details;
  if (playbook) {
    details.push_back({"playbook", playbook->source});
    details.push_back({"ir_hash", playbook_hash(*playbook)});
  }
  if (std::string refusal = m.strategy_refusal(team); !refusal.empty()) {
    return m.coach(team, "replace_playbook", {false, refusal}, std::move(details));
  }
  if (!playbook) return m.coach(team, "replace_playbook", {false, "no playbook given"});
  if (const auto errors = ir::validate(*playbook); !errors.empty()) {
    return m.coach(team, "replace_playbook",
                   {false, "the playbook is not a valid IR: " + errors.front().to_string()},
                   std::move(details));
  }
  if (playbook->team_size != m.profile.team_size) {
    return m.coach(
        team, "replace_playbook",
        {false, "the playbook fields TEAM " + std::to_string(playbook->team_size) +
                    "; this match plays " + std::to_string(m.profile.team_size) + " a side"},
        std::move(details));
  }
  try {
    for (std::size_t i = 0; i < m.agents.size(); ++i) {
      if (m.id_at(i).team == team) m.agents[i].replace_playbook(playbook);
    }
  } catch (const std::invalid_argument& e) {
    // Every robot checks the same playbook the same way, so the first one refuses it before
    // any has taken it.
    return m.coach(team, "replace_playbook", {false, e.what()}, std::move(details));
  }
  m.playbooks[static_cast<std::size_t>(team)] = std::move(playbook);
  m.refresh_reports();
  return m.coach(team, "replace_playbook", {true, ""}, std::move(details));
}

CoachPermissions Match::coach_permissions(int team) const { return impl_->permissions(team); }

const MatchConfig& Match::config() const { return impl_->config; }
const physics::Profile& Match::profile() const { return impl_->profile; }
const ir::Playbook& Match::playbook(int team) const {
  return *impl_->playbooks.at(static_cast<std::size_t>(team));
}
const agent::Agent& Match::agent(physics::RobotId id) const {
  if (id.team < 0 || id.team > 1 || id.number < 1 || id.number > impl_->profile.team_size) {
    throw std::out_of_range("no robot " + std::to_string(id.number) + " in team " +
                            std::to_string(id.team));
  }
  impl_->await_decisions();
  return impl_->agents[impl_->index(id)];
}

}  // namespace huddle::sim::match
