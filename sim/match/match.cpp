#include "sim/match/match.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "ir/ir_json.h"
#include "ir/names.h"
#include "ir/validate.h"
#include "sim/common/random.h"
#include "sim/coord/play_weights.h"
#include "sim/match/agent_pipeline.h"
#include "sim/match/match_events.h"
#include "sim/match/record_names.h"

namespace huddle::sim::match {

namespace {

using physics::RobotId;

Pose record_pose(const physics::Pose& pose) {
  return {pose.position.x(), pose.position.y(), pose.heading};
}

NetworkRecord network_record(const net::TeamNetworkStats& s) {
  NetworkRecord n;
  n.sent = static_cast<std::int64_t>(s.sent);
  n.rate_capped = static_cast<std::int64_t>(s.rate_capped);
  n.delivered = static_cast<std::int64_t>(s.delivered);
  n.lost = static_cast<std::int64_t>(s.lost);
  n.blacked_out = static_cast<std::int64_t>(s.blacked_out);
  n.overflowed = static_cast<std::int64_t>(s.overflowed);
  n.mean_latency = s.mean_latency();
  n.last_delivery = s.last_delivery;
  return n;
}

event::Coach coach_call(int team, CoachAction action, bool scheduled = false) {
  event::Coach call;
  call.team = team;
  call.action = action;
  call.scheduled = scheduled;
  return call;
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
    if (!setup.playbook || fielded_robots(config, team, 1) == 0) continue;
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
  Impl(MatchConfig c, LogSink* sink, RecordSink* records, physics::BodyObserver* body_observer)
      : config(std::move(c)),
        profile(checked_profile(config)),
        world(profile, body_observer),
        referee(world, referee_config(), config.trial),
        faults(config.faults, profile.step_seconds),
        playbooks{config.teams[0].playbook,
                  referee.fielded(1) > 0 ? config.teams[1].playbook : nullptr},
        agents(config, profile, playbooks, {referee.fielded(0), referee.fielded(1)}),
        writer(sink != nullptr ? std::optional<LogWriter>(std::in_place, *sink) : std::nullopt),
        log(records != nullptr ? records
            : writer           ? &*writer
                               : nullptr) {
    state_interval =
        std::max<std::int64_t>(1, std::llround(1.0 / (config.state_rate * profile.step_seconds)));
    // A camera faster than the physics step sees every tick.
    const double frame_step = agents.camera().frame_rate * profile.step_seconds;
    ticks_per_frame =
        std::isfinite(frame_step) && frame_step > 0 && frame_step < 1 ? 1.0 / frame_step : 1.0;
    // The schedule by time, equal times in the order given.
    schedule = config.coach_schedule;
    std::stable_sort(
        schedule.begin(), schedule.end(),
        [](const ScheduledCoachAction& a, const ScheduledCoachAction& b) { return a.at < b.at; });
    if (log) {
      log->write_header(match_log_header(config, profile));
      capture_state();
      flush_state();
    }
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

  std::size_t index(RobotId id) const { return agents.index(id); }
  int fielded(int team) const { return referee.fielded(team); }
  RobotId id_at(std::size_t i) const { return agents.id_at(i); }
  double now() const { return referee.match_time(); }

  // --- events --------------------------------------------------------------------------------

  void referee_event(const referee::RefereeEvent& r) {
    add_referee_event(events, r, referee.state().score);
  }

  // The events of the step just taken: the referee's, and the fault script's outages. The
  // script's removals lead the referee's events (it applies them before its rules), and the
  // outages follow them, all stamped with the step's end.
  void step_events(const FaultSchedule::Due& due) {
    const std::vector<referee::RefereeEvent>& polled = referee.poll_events();
    const auto scripted = [](const referee::RefereeEvent& e) {
      return (e.kind == referee::RefereeEventKind::PenaltyStart ||
              e.kind == referee::RefereeEventKind::Crash) &&
             e.reason == referee::RemovalReason::Scripted;
    };
    std::size_t i = 0;
    for (; i < polled.size() && scripted(polled[i]); ++i) referee_event(polled[i]);
    for (const FaultSchedule::OutageChange& change : due.outages) {
      if (change.start) {
        events.add<event::NetworkOutageStart>(now()).team = change.team;
      } else {
        events.add<event::NetworkOutageEnd>(now()).team = change.team;
      }
    }
    for (; i < polled.size(); ++i) referee_event(polled[i]);
  }

  // --- the tick ------------------------------------------------------------------------------

  bool active(const referee::GameState& game, std::size_t i) const { return game.robots[i].active; }

  // The lowest-numbered robot of `team` on the field whose agent believes it leads; -1: none.
  int believed_leader(int team) const {
    const referee::GameState& game = referee.state();
    for (int number = 1; number <= fielded(team); ++number) {
      const std::size_t i = index(RobotId{team, number});
      if (active(game, i) && agents.report(i).status.leader == number) return number;
    }
    return -1;
  }

  void resolve_leader_crashes(double t) {
    for (int team : pending_leader_crashes) {
      int number = believed_leader(team);
      CrashRule rule = CrashRule::BelievedLeader;
      if (number < 0) {
        rule = CrashRule::LowestActive;
        const referee::GameState& game = referee.state();
        for (int n = 1; n <= fielded(team); ++n) {
          if (active(game, index(RobotId{team, n}))) {
            number = n;
            break;
          }
        }
      }
      auto& e = events.add<event::LeaderCrash>(t);
      e.team = team;
      e.number = robot_or_none(number);
      if (number > 0) e.rule = rule;
      if (number > 0) referee.crash_robot(RobotId{team, number});
    }
    pending_leader_crashes.clear();
  }

  // The tick of camera frame `k` (match.h): floor(k x ticks per frame). The slack keeps a product
  // that should be whole (3 x 10/3) from rounding down a tick.
  std::int64_t frame_tick(std::int64_t k) const {
    return static_cast<std::int64_t>(std::floor(static_cast<double>(k) * ticks_per_frame + 1e-9));
  }

  // The schedule's actions due by the start of this tick: coach calls made between the ticks.
  void apply_schedule() {
    for (; next_scheduled < schedule.size(); ++next_scheduled) {
      const ScheduledCoachAction& action = schedule[next_scheduled];
      // The first tick starting at or after `at` (the slack keeps 5 s at tick 500).
      if (static_cast<double>(referee.steps()) < action.at / profile.step_seconds - 1e-9) break;
      switch (action.kind) {
        case ScheduledCoachAction::Kind::ForcePlay:
          force_play(action.team, action.play, action.hold_seconds, true);
          break;
        case ScheduledCoachAction::Kind::SetWeights:
          set_weights(action.team, action.weights, true);
          break;
      }
    }
  }

  void tick() {
    if (referee.finished()) return;
    apply_schedule();
    // The coach's calls since the last tick lead this tick's events; the log has them already.
    events.clear();
    for (EventRecord& e : coach_events) events.push_back(std::move(e));
    coach_events.clear();
    const std::size_t carried = events.size();

    const double t = now();
    const bool frame = tick_count == next_frame_tick;
    // 1. At a frame, what the agents decided at the previous one takes effect.
    if (frame) {
      if (pending_leader_crashes.empty()) agents.observe_ahead(t, world, referee.state());
      apply_decisions(t);
    }

    // 2. Leader crashes asked for by the fault script.
    resolve_leader_crashes(t);

    if (frame) {
      // 3. Their motion commands go to physics for every robot on the field; physics holds
      // them until the next frame.
      if (agents.commands_pending()) {
        const referee::GameState& current = referee.state();
        for (std::size_t i = 0; i < agents.size(); ++i) {
          if (!active(current, i)) continue;
          world.set_command(id_at(i), agents.command(i));
        }
        agents.commands_sent();
      }
      // 4. The agents see this frame and decide, on their own thread while physics goes on.
      agents.start(t, world, referee.state());
      ++frame_count;
      next_frame_tick = std::max(tick_count + 1, frame_tick(frame_count));
    }

    // 5. The rules, after what the fault script takes off in this step, and physics when the
    // ball is in play. A leader crash falling due is resolved at the next tick's step 2.
    const FaultSchedule::Due& due = faults.advance(referee.steps() + 1);
    pending_leader_crashes.insert(pending_leader_crashes.end(), due.leader_crashes.begin(),
                                  due.leader_crashes.end());
    referee.step(due.removals);
    ++tick_count;

    // 6. The step's events; a state record when due.
    step_events(due);
    if (log) {
      flush_state();
      for (const EventRecord& e : events.events_from(carried)) log->write_event(e);
      if (tick_count % state_interval == 0) capture_state();
    }
  }

  // --- the agents' decisions ------------------------------------------------------------------

  // Step 1: the decisions of the last frame take effect: their coordination events are logged,
  // stamped now, and the viewers' and log's view of every agent (its report) is brought up to
  // date, with the leaders' changes that follow. The motion commands go to physics in step 3.
  void apply_decisions(double t) {
    if (!agents.take_decisions()) return;
    const std::span<const agent::AgentOutput> decisions = agents.decisions();
    for (std::size_t i = 0; agents.any_event() && i < decisions.size(); ++i) {
      for (const coord::CoordinationEvent& c : decisions[i].events) {
        add_coordination_event(events, id_at(i), c, agents.agent(i).playbook(),
                               decisions[i].weights, t);
      }
    }
    for (int team = 0; team < 2; ++team) {
      const int leader = believed_leader(team);
      int& last = leaders[static_cast<std::size_t>(team)];
      if (leader != last) {
        auto& e = events.add<event::TeamLeaderChange>(t);
        e.team = team;
        e.from = robot_or_none(last);
        e.to = robot_or_none(leader);
        last = leader;
      }
      report_split_leadership(team, t);
    }
  }

  // Two robots or more on the field that each believe they lead (a partition: each side elects
  // its own) are reported when it starts, with every such robot, and when one leader is left.
  void report_split_leadership(int team, double t) {
    const referee::GameState& game = referee.state();
    std::vector<int>& leading = leading_scratch;
    leading.clear();
    for (int number = 1; number <= fielded(team); ++number) {
      const std::size_t i = index(RobotId{team, number});
      if (active(game, i) && agents.report(i).status.leader == number) leading.push_back(number);
    }
    bool& split = split_leadership[static_cast<std::size_t>(team)];
    if (leading.size() >= 2 && !split) {
      auto& e = events.add<event::LeadersSplit>(t);
      e.team = team;
      e.leaders = leading;
      split = true;
    } else if (leading.size() < 2 && split) {
      auto& e = events.add<event::LeadersMerged>(t);
      e.team = team;
      e.leader = robot_or_none(believed_leader(team));
      split = false;
    }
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
    capture(state);
    state_pending = true;
    last_state_time = state.time;
  }

  // The state record of now, into `out` (whose storage is reused: the log's capture allocates
  // nothing once its record has grown).
  void capture(StateRecord& out) const {
    const referee::GameState& game = referee.state();
    world.snapshot(state_truth);
    out.time = now();
    out.phase = game.phase;
    out.half = game.half;
    out.half_left = game.half_time_left;
    out.game_left = game.game_time_left;
    out.pause_left = game.pause_time_left;
    out.score = game.score;
    out.ball = Point{state_truth.ball.position.x(), state_truth.ball.position.y()};
    out.ball_velocity = Point{state_truth.ball.velocity.x(), state_truth.ball.velocity.y()};
    out.robots.resize(agents.size());
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const physics::RobotState& r = state_truth.robots[i];
      const agent::AgentStatus& s = agents.report(i).status;
      const ir::Playbook& playbook = *agents.report(i).playbook;
      RobotRecord& robot = out.robots[i];
      robot.team = r.id.team;
      robot.number = r.id.number;
      robot.active = game.robots[i].active;
      robot.penalised = game.robots[i].penalised;
      robot.crashed = game.robots[i].crashed;
      robot.pose = record_pose(r.pose);
      robot.belief = record_pose(s.pose);
      if (s.ball_known) {
        robot.ball_belief = Point{s.ball.x(), s.ball.y()};
      } else {
        robot.ball_belief.reset();
      }
      robot.play.assign(name_at(playbook.plays, s.play));
      robot.role.assign(name_at(playbook.roles, s.role));
      robot.action = s.action;
      robot.fallback = s.fallback;
      robot.leader = robot_or_none(s.leader);
    }
    for (int team = 0; team < 2; ++team) {
      const auto t = static_cast<std::size_t>(team);
      TeamRecord& summary = out.teams[t];
      summary.team = team;
      summary.playbook = playbooks[t] ? playbooks[t]->source : "";
      summary.leader = robot_or_none(believed_leader(team));
      summary.play.clear();
      summary.fallback.clear();
      for (const RobotRecord& r : out.robots) {
        if (r.team != team || !r.active) continue;
        if (r.fallback) summary.fallback.push_back(r.number);
        if (r.number == summary.leader) summary.play = r.play;
      }
      if (!summary.leader) {  // nobody leads: the play of the first robot on the field
        for (const RobotRecord& r : out.robots) {
          if (r.team == team && r.active && !r.play.empty()) {
            summary.play = r.play;
            break;
          }
        }
      }
      summary.timeout_used = game.timeout_used[t];
      summary.network = network_record(agents.network_stats(team));
      capture_adaptation(team, summary);
    }
  }

  // The robot whose weights are the team's under ADAPT: its leader, with nobody leading the
  // first robot on the field (whose play the state shows then), else its first robot.
  std::optional<std::size_t> weights_robot(int team) const {
    const int leader = believed_leader(team);
    const referee::GameState& game = referee.state();
    std::optional<std::size_t> chosen;
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (id_at(i).team != team) continue;
      if (!chosen) chosen = i;
      if (game.robots[i].active && (leader < 1 || id_at(i).number == leader)) return i;
    }
    return chosen;
  }

  // The weights the team selects with now: its robot's (weights_robot) under ADAPT, else the
  // playbook's.
  std::vector<double> team_weights(int team) const {
    const ir::Playbook& playbook = *playbooks[static_cast<std::size_t>(team)];
    const std::optional<std::size_t> robot = weights_robot(team);
    if (playbook.adaptation.enabled && robot) {
      const agent::AgentStatus& s = agents.report(*robot).status;
      return {s.weights.begin(), s.weights.begin() + playbook.plays.size()};
    }
    return coord::declared_weights(playbook);
  }

  void capture_adaptation(int team, TeamRecord& summary) const {
    const ir::Playbook* playbook = playbooks[static_cast<std::size_t>(team)].get();
    const std::optional<std::size_t> robot =
        playbook != nullptr && playbook->adaptation.enabled ? weights_robot(team) : std::nullopt;
    if (!robot) {
      summary.adaptation.reset();
      return;
    }
    const agent::AgentStatus& s = agents.report(*robot).status;
    if (!summary.adaptation) summary.adaptation.emplace();  // reused: a capture allocates nothing
    AdaptationRecord& record = *summary.adaptation;
    record.weights.assign(s.weights.begin(), s.weights.begin() + playbook->plays.size());
    record.version = static_cast<int>(s.weights_version);
    record.frozen = s.weights_frozen;
  }

  void finish() {
    agents.await();  // the last frame's decisions never take effect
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
      end.network[static_cast<std::size_t>(team)] = network_record(agents.radio_stats(team));
    }
    log->write_end(end);
  }

  // --- the coach -----------------------------------------------------------------------------

  // Logs the call `details` (its action and what it asked for) with the answer, and returns it.
  CoachResult coach(event::Coach details, CoachResult result) {
    details.accepted = result.accepted;
    if (!result.accepted) details.refusal = result.refusal;
    details.reason = result.reason;
    EventRecord e{now(), std::move(details)};
    // After full time the log is complete (its end record is its last line): a call then, always
    // refused, is answered but not logged.
    if (log && !finished_log) {
      flush_state();
      log->write_event(e);
    }
    coach_events.push_back(std::move(e));
    return result;
  }

  static bool valid_team(int team) { return team == 0 || team == 1; }

  // Why a call for `team` is refused whatever it asks: no such team, or a trial's absent
  // opponents; nullopt when the team plays.
  std::optional<CoachResult> team_refusal(int team) const {
    if (!valid_team(team)) return refused(CoachRefusal::NotAllowed, "unknown team");
    if (fielded(team) == 0) {
      return refused(CoachRefusal::NotAllowed, "the team fields no robot in this trial");
    }
    return std::nullopt;
  }

  // The strategy changes (match.h), for the coach and, `scheduled`, for the schedule.
  CoachResult force_play(int team, std::string_view play, double hold_seconds, bool scheduled) {
    agents.await();
    event::Coach call = coach_call(team, CoachAction::ForcePlay, scheduled);
    call.play = clip_text(play);  // kept whole below when the playbook has it
    if (std::isfinite(hold_seconds)) call.hold = hold_seconds;
    if (auto refusal = strategy_refusal(team, scheduled)) return coach(std::move(call), *refusal);
    if (!(hold_seconds >= 0)) {
      return coach(std::move(call),
                   refused(CoachRefusal::BadValue, "the hold must be a number of seconds >= 0"));
    }
    const ir::Playbook& playbook = *playbooks[static_cast<std::size_t>(team)];
    const auto it = std::find_if(playbook.plays.begin(), playbook.plays.end(),
                                 [&](const ir::Play& p) { return p.name == play; });
    if (it == playbook.plays.end()) {
      std::string reason = "no play `" + call.play + "` in " + playbook.source;
      return coach(std::move(call), refused(CoachRefusal::UnknownPlay, std::move(reason)));
    }
    call.play = it->name;
    const auto index = static_cast<std::int32_t>(it - playbook.plays.begin());
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (id_at(i).team == team) agents.agent(i).force_play(index, hold_seconds);
    }
    agents.refresh_reports();
    return coach(std::move(call), accepted());
  }

  CoachResult set_weights(int team, std::span<const PlayWeight> weights, bool scheduled) {
    agents.await();
    event::Coach call = coach_call(team, CoachAction::SetWeights, scheduled);
    if (auto refusal = team_refusal(team)) return coach(std::move(call), *refusal);
    // The weights logged are the team's (the playbook's, or under ADAPT the learnt ones) with
    // the named ones applied, in playbook order.
    const ir::Playbook& playbook = *playbooks[static_cast<std::size_t>(team)];
    call.weights = team_weights(team);
    std::optional<CoachResult> refusal = strategy_refusal(team, scheduled);
    const ir::Adaptation& adaptation = playbook.adaptation;
    for (const PlayWeight& w : weights) {
      const auto it = std::find_if(playbook.plays.begin(), playbook.plays.end(),
                                   [&](const ir::Play& p) { return p.name == w.play; });
      if (it == playbook.plays.end()) {
        if (!refusal) {
          refusal = refused(CoachRefusal::UnknownPlay,
                            "no play `" + clip_text(w.play) + "` in " + playbook.source);
        }
        continue;
      }
      call.weights[static_cast<std::size_t>(it - playbook.plays.begin())] = w.weight;
      if (!std::isfinite(w.weight) && !refusal) {
        refusal = refused(CoachRefusal::BadValue, "every weight must be a finite number");
      }
      if (adaptation.enabled && !ir::within_bounds(adaptation, w.weight) && !refusal) {
        refusal = refused(CoachRefusal::BadValue,
                          "every weight must lie within the " + bounds_text(adaptation));
      }
    }
    if (refusal) return coach(std::move(call), *refusal);
    // One new playbook for the team, shared by its robots.
    std::shared_ptr<const ir::Playbook> reweighted = agent::with_weights(playbook, call.weights);
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (id_at(i).team == team) agents.agent(i).set_weights(reweighted);
    }
    playbooks[static_cast<std::size_t>(team)] = std::move(reweighted);
    // The agents' playbooks changed: the reports must not name the old ones.
    agents.refresh_reports();
    return coach(std::move(call), accepted());
  }

  // ADAPT's freeze and reset (match.h), for the coach and the schedule.
  CoachResult adapt_call(int team, CoachAction action, bool frozen, bool scheduled) {
    agents.await();
    event::Coach call = coach_call(team, action, scheduled);
    call.frozen = frozen;
    if (auto refusal = strategy_refusal(team, scheduled)) return coach(std::move(call), *refusal);
    const ir::Playbook& playbook = *playbooks[static_cast<std::size_t>(team)];
    if (!playbook.adaptation.enabled) {
      return coach(std::move(call), refused(CoachRefusal::NotAllowed,
                                            playbook.source + " does not adapt (no ADAPT line)"));
    }
    for (std::size_t i = 0; i < agents.size(); ++i) {
      if (id_at(i).team != team) continue;
      if (action == CoachAction::FreezeWeights) {
        agents.agent(i).freeze_weights(frozen);
      } else {
        agents.agent(i).reset_weights();
      }
    }
    agents.refresh_reports();
    return coach(std::move(call), accepted());
  }

  CoachPermissions permissions(int team) const {
    CoachPermissions p;
    if (!valid_team(team)) return p;
    const referee::GameState& game = referee.state();
    const bool over = game.phase == referee::GamePhase::FullTime;
    if (fielded(team) == 0) return p;
    p.timeout = !over && game.phase != referee::GamePhase::HalfTime &&
                game.phase != referee::GamePhase::Timeout &&
                !game.timeout_used[static_cast<std::size_t>(team)];
    p.resume = game.phase == referee::GamePhase::Timeout && game.timeout_team == team;
    p.change_strategy =
        game.phase == referee::GamePhase::HalfTime || game.phase == referee::GamePhase::Timeout;
    return p;
  }

  // Why a strategy change is refused now; nullopt when it is allowed. The schedule's changes are
  // allowed whatever the phase.
  std::optional<CoachResult> strategy_refusal(int team, bool scheduled = false) const {
    if (auto refusal = team_refusal(team)) return refusal;
    if (scheduled || permissions(team).change_strategy) return std::nullopt;
    if (referee.state().phase == referee::GamePhase::FullTime) {
      return refused(CoachRefusal::NotAllowed, "the game is over");
    }
    return refused(CoachRefusal::NotAllowed,
                   "strategy changes are allowed only at halftime or during a timeout");
  }

  static CoachResult refused(CoachRefusal refusal, std::string reason) {
    return {false, refusal, std::move(reason)};
  }
  static CoachResult accepted() { return {true, CoachRefusal::NotAllowed, ""}; }
  // A referee's answer (timeouts): its refusals are the rules'.
  static CoachResult ruled(const referee::RequestResult& r) {
    return r.accepted ? accepted() : refused(CoachRefusal::NotAllowed, r.reason);
  }

  MatchConfig config;
  physics::Profile profile;
  physics::PhysicsWorld world;
  referee::Referee referee;
  FaultSchedule faults;  // the match's fault script, step by step
  std::array<std::shared_ptr<const ir::Playbook>, 2> playbooks;  // each team's, as now
  AgentPipeline agents;  // declared after the world: its thread stops before the world goes
  std::optional<LogWriter> writer;  // the log's, when the match writes one
  RecordSink* log = nullptr;        // where the records go: the writer, a recorder, or nowhere
  mutable physics::WorldSnapshot state_truth;  // capture()'s, kept to spare allocations
  bool state_pending = false;                  // `state` is captured and not yet written
  std::array<int, 2> leaders = {-1, -1};
  std::array<bool, 2> split_leadership = {false, false};  // per team: two leaders or more now
  std::vector<int> leading_scratch;  // report_split_leadership's, kept to spare allocations
  std::vector<int> pending_leader_crashes;
  EventList events;                            // this tick's
  std::vector<EventRecord> coach_events;       // since the last tick
  std::vector<ScheduledCoachAction> schedule;  // the coach schedule, by time
  std::size_t next_scheduled = 0;              // the first action not yet applied
  StateRecord state;                           // the log's, captured and not yet written
  std::int64_t state_interval = 10;
  std::int64_t tick_count = 0;
  double ticks_per_frame = 1;        // physics ticks per camera frame, >= 1
  std::int64_t frame_count = 0;      // camera frames (decision ticks) so far
  std::int64_t next_frame_tick = 0;  // tick_count of the next frame
  double last_state_time = -1;
  bool finished_log = false;
};

Match::Match(MatchConfig config, LogSink* log, physics::BodyObserver* body_observer)
    : impl_(std::make_unique<Impl>(std::move(config), log, nullptr, body_observer)) {}

Match::Match(MatchConfig config, RecordSink& records)
    : impl_(std::make_unique<Impl>(std::move(config), nullptr, &records, nullptr)) {}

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

std::span<const EventRecord> Match::recent_events() const { return impl_->events.events(); }

StateRecord Match::state() const {
  impl_->agents.await();
  StateRecord record;
  impl_->capture(record);
  return record;
}

CoachResult Match::request_timeout(int team) {
  const event::Coach call = coach_call(team, CoachAction::Timeout);
  if (auto refusal = impl_->team_refusal(team)) return impl_->coach(call, *refusal);
  return impl_->coach(call, Impl::ruled(impl_->referee.request_timeout(team)));
}

CoachResult Match::resume(int team) {
  const event::Coach call = coach_call(team, CoachAction::Resume);
  if (auto refusal = impl_->team_refusal(team)) return impl_->coach(call, *refusal);
  return impl_->coach(call, Impl::ruled(impl_->referee.resume(team)));
}

CoachResult Match::force_play(int team, std::string_view play, double hold_seconds) {
  return impl_->force_play(team, play, hold_seconds, false);
}

CoachResult Match::set_weights(int team, std::span<const PlayWeight> weights) {
  return impl_->set_weights(team, weights, false);
}

CoachResult Match::freeze_weights(int team, bool frozen) {
  return impl_->adapt_call(team, CoachAction::FreezeWeights, frozen, false);
}

CoachResult Match::reset_weights(int team) {
  return impl_->adapt_call(team, CoachAction::ResetWeights, false, false);
}

std::vector<double> Match::team_weights(int team) const {
  if (!Impl::valid_team(team) || impl_->fielded(team) == 0) {
    throw std::out_of_range("team_weights: the match fields no team " + std::to_string(team));
  }
  return impl_->team_weights(team);
}

CoachResult Match::replace_playbook(int team, std::shared_ptr<const ir::Playbook> playbook) {
  Impl& m = *impl_;
  m.agents.await();
  event::Coach call = coach_call(team, CoachAction::ReplacePlaybook);
  if (playbook) {
    call.playbook = playbook->source;
    call.ir_hash = playbook_hash(*playbook);
  }
  if (auto refusal = m.strategy_refusal(team)) return m.coach(std::move(call), *refusal);
  if (!playbook) {
    return m.coach(std::move(call), Impl::refused(CoachRefusal::BadValue, "no playbook given"));
  }
  if (const auto errors = ir::validate(*playbook); !errors.empty()) {
    return m.coach(std::move(call),
                   Impl::refused(CoachRefusal::BadPlaybook,
                                 "the playbook is not a valid IR: " + errors.front().to_string()));
  }
  if (playbook->team_size != m.profile.team_size) {
    return m.coach(
        std::move(call),
        Impl::refused(CoachRefusal::BadPlaybook,
                      "the playbook fields TEAM " + std::to_string(playbook->team_size) +
                          "; this match plays " + std::to_string(m.profile.team_size) + " a side"));
  }
  try {
    for (std::size_t i = 0; i < m.agents.size(); ++i) {
      if (m.id_at(i).team == team) m.agents.agent(i).replace_playbook(playbook);
    }
  } catch (const std::invalid_argument& e) {
    // Every robot checks the same playbook the same way, so the first one refuses it before
    // any has taken it.
    return m.coach(std::move(call), Impl::refused(CoachRefusal::BadPlaybook, e.what()));
  }
  m.playbooks[static_cast<std::size_t>(team)] = std::move(playbook);
  m.agents.refresh_reports();
  return m.coach(std::move(call), Impl::accepted());
}

CoachPermissions Match::coach_permissions(int team) const { return impl_->permissions(team); }

const MatchConfig& Match::config() const { return impl_->config; }
const physics::Profile& Match::profile() const { return impl_->profile; }
const ir::Playbook& Match::playbook(int team) const {
  const std::shared_ptr<const ir::Playbook>& playbook =
      impl_->playbooks.at(static_cast<std::size_t>(team));
  if (!playbook) throw std::out_of_range("the team fields no robot in this trial");
  return *playbook;
}
std::optional<TrialEnding> Match::trial_ending() const { return impl_->referee.trial_ending(); }
const agent::Agent& Match::agent(physics::RobotId id) const {
  if (id.team < 0 || id.team > 1 || id.number < 1 || id.number > impl_->fielded(id.team)) {
    throw std::out_of_range("no robot " + std::to_string(id.number) + " in team " +
                            std::to_string(id.team));
  }
  impl_->agents.await();
  return impl_->agents.agent(impl_->index(id));
}

}  // namespace huddle::sim::match
