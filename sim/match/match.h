// A whole match: physics, referee, both teams' radios, every robot's camera and one Agent per
// robot, stepped together in a fixed order, with the match log written as it goes.
//
// The tick (Profile::step_seconds, 10 ms), at match time `now`. Physics steps every tick, but the
// robots see and decide only at their camera's frames (CameraModel::frame_rate: legged 30 Hz,
// middle-size 25 Hz), as a real robot does (an AIBO decides once per camera frame): frame k is
// taken at tick floor(k x step_rate / frame_rate) (legged: ticks 0, 3, 6, 10, 13, 16, 20, ...,
// exactly 30 frames a second with gaps of 3 or 4 ticks; middle-size: every 4th tick). A camera
// at least as fast as the step sees every tick. A robot thinks for one frame: what it decides on
// the image of frame k (its motion, its role and play, what the log and the viewers see of it)
// takes effect at frame k+1; its radio message leaves at once. In between, physics holds each
// robot's last motion command (an armed kick stays armed until it fires,
// physics::MotionCommand), messages in the air wait for the next frame's delivery, and the
// agents' 10 Hz message cap is kept by the agents themselves.
// At frame ticks:
//   1. the decisions of the previous frame take effect: the agents' coordination events (in
//      agent order) and the team leaders' changes are collected, stamped `now`, and the agents'
//      reports of that frame (4f) become those that the log and state() read;
// Every tick:
//   2. the fault script's leader crashes that fell due in the previous tick's step are
//      resolved: the lowest-numbered robot on the field whose agent believes it leads (its
//      report names itself as leader), else the lowest-numbered robot on the field, is crashed
//      through referee.crash_robot;
// At frame ticks:
//   3. the previous frame's motion commands go to physics for every robot on the field;
//   4. the robots decide on this frame:
//      a. the true state: the referee's GameState and the physics snapshot at `now`, as one
//         TrueWorldView shared by the cameras;
//      b. each robot's Observation: perception::observe on its own seeded stream;
//      c. each team's network delivers what is due by `now` into the robots' inboxes;
//      d. each agent ticks in (team, number) order on its Observation, its inbox and its team's
//         game-controller information, and nothing else: no agent is handed the true state;
//      e. the messages the agents emitted are sent on their team's network (scripted outages
//         are part of each network's configuration), after every agent has ticked, so no agent
//         hears a teammate's message of the same frame;
//      f. the agents' motion commands, side by side, and their reports (status, believed leader,
//         radio figures) are copied for step 1 and 3 of the next frame;
//      With MatchConfig::agents_thread, 4b-4f run on a second thread while this one goes on
//      with the frame's physics, and step 1 of the next frame waits for them. They touch only
//      the agents, their cameras and the radios, and nothing else reads those meanwhile (every
//      call below that does waits first), so the match is the same bit for bit. When this
//      thread reaches the next frame first, it takes the robots' observations of that frame
//      (4b, in robot order) while it waits, from when the other thread is past its cameras,
//      and the other thread the rest: each depends only on the true state and the robot's own
//      camera stream, so who takes it changes nothing.
// Every tick:
//   5. referee.step(): the robots the fault script (fault_script.h, which the match owns) takes
//      off in this step, then the rules, and a physics step when the ball is in play;
//   6. the referee's events and the fault script's outages are collected, stamped when they
//      happened (the script's removals first, then its outages, then the rules'); the tick's
//      events go to the log, then a state record if one is due (every 1/state_rate seconds of match
//      time, whatever the frame rate).
// The coach's calls between ticks (request_timeout, resume, force_play, set_weights,
// replace_playbook) act at once and are logged as `coach` events at the current match time. So do
// the coach schedule's actions (MatchConfig::coach_schedule), each before the first tick that
// starts at or after its time, whatever the phase of play, marked `scheduled`.
//
// A trial (MatchConfig::trial, the rules in sim/referee/referee.h) starts in play at tick 0 and
// finishes at its ending, which the referee reports in the tick's step events (`trial_end`);
// the away team of a trial without opponents has no robot: no agent, no state record's robot,
// no coach (its calls are refused), and its TeamRecord names no playbook.
//
// Where each part lives: the tick order, the leaders' bookkeeping, the state records and the
// coach's calls here (match.cpp); steps 4a-4f and the hand-off to the agents' thread in
// AgentPipeline (agent_pipeline.h); the records themselves in records.h, and the translation of
// the agents' and the referee's reports into event records in match_events.h.
//
// Deterministic: the same configuration (seed included) and playbooks give the same ticks, the
// same events and a byte-identical log. Nothing reads a clock; every container is iterated in a
// fixed order.
//
// Not thread-safe: a server runs a match on the match runner's own thread and calls everything
// from it (server/match_runner.h); the agents' thread is the match's own business.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ir/ir.h"
#include "sim/agent/agent.h"
#include "sim/match/match_config.h"
#include "sim/match/match_log.h"
#include "sim/match/records.h"
#include "sim/net/network.h"
#include "sim/physics/physics_world.h"
#include "sim/referee/referee.h"

namespace huddle::sim::match {

// The answer to a coach's call: refused calls say why.
struct CoachResult {
  bool accepted = false;
  CoachRefusal refusal = CoachRefusal::NotAllowed;  // when refused: the kind of refusal
  std::string reason;                               // when refused: why, in words; else ""
};

// What a team's coach may do now (the server greys out the rest).
struct CoachPermissions {
  bool timeout = false;          // request_timeout
  bool resume = false;           // resume: the team's own timeout is running
  bool change_strategy = false;  // force_play, set_weights, replace_playbook: halftime or a timeout
};

class Match {
 public:
  // Builds the world, the referee, the radios and the agents, and writes the log's header to
  // `log` (which must outlive the match; null: no log). Throws std::invalid_argument listing
  // match_config_problems() when the configuration cannot be played. With a `body_observer`
  // (which must outlive the match), the physics world reports what the match does to its bodies
  // (physics/body_observer.h: the match benchmark records them to replay); the match is the
  // same.
  explicit Match(MatchConfig config, LogSink* log = nullptr,
                 physics::BodyObserver* body_observer = nullptr);
  // The same match with its records handed to `records` (which must outlive the match) as they
  // would be written, typed: a MatchRecorder keeps them for the metrics without the log's text.
  Match(MatchConfig config, RecordSink& records);
  ~Match();
  Match(const Match&) = delete;
  Match& operator=(const Match&) = delete;

  // One tick (see the header comment). Does nothing once finished.
  void tick();
  // Ticks until full time (a trial: its end), then writes the end record.
  void run();
  // Writes the end record (once; later calls do nothing). run() calls it at full time; a server
  // stopping a match early calls it so that the log is complete.
  void finish();

  bool finished() const;  // full time reached, or the trial ended
  // How the trial ended; nullopt while it runs, or when the match is not a trial.
  std::optional<TrialEnding> trial_ending() const;
  double time() const;  // s, match time
  std::int64_t ticks() const;
  std::int64_t physics_steps() const;  // ticks in which physics stepped
  std::int64_t decisions() const;      // camera-frame ticks: those at which the agents decided

  const referee::GameState& game_state() const;
  // The match as it stands, as a state record (records.h): what a viewer is sent, and what the
  // log writes every 1/state_rate s.
  StateRecord state() const;
  // The events of the last tick (and of coach calls made before it), as the log records them.
  // Valid until the next tick.
  std::span<const EventRecord> recent_events() const;

  // --- coach hooks: each call is checked here, once (the referee's rules, the playbook's
  // plays, the values), carried out or refused with a CoachResult, and logged either way ------
  // The team's one timeout of the game (referee rules).
  CoachResult request_timeout(int team);
  // Ends the team's own timeout.
  CoachResult resume(int team);
  // At halftime or during a timeout: the team runs `play` (a play of its current playbook)
  // through the stoppage and `hold_seconds` of match time after play resumes (default: until
  // another forced play or a new playbook; new weights keep it), then selects as usual,
  // starting from it (agent::Agent::force_play).
  CoachResult force_play(int team, std::string_view play,
                         double hold_seconds = std::numeric_limits<double>::infinity());
  // At halftime or during a timeout: new weights for the plays named (the others keep theirs:
  // under ADAPT, what was learnt). The team's one playbook is replaced by a copy with the new
  // weights, shared by its robots; under ADAPT they must lie within the BOUNDS, and the robots
  // continue learning from them.
  CoachResult set_weights(int team, std::span<const PlayWeight> weights);
  // ADAPT, at halftime or during a timeout: freeze the weights (selection goes on with them,
  // outcomes no longer change them) or thaw them; reset them to the playbook's (its WEIGHT
  // lines, or the coach's last set_weights), forgetting what was learnt. Refused for a playbook
  // without ADAPT.
  CoachResult freeze_weights(int team, bool frozen);
  CoachResult reset_weights(int team);
  // The weights the team selects with now, one per play: under ADAPT its leader's (with nobody
  // leading, the first robot's on the field), else the playbook's. What `huddle run` carries to
  // the next match. std::out_of_range for a team that fields no robot.
  std::vector<double> team_weights(int team) const;
  // At halftime or during a timeout: a new playbook for the team (valid, same TEAM). The log
  // records its name and IR hash; names in later records come from it.
  CoachResult replace_playbook(int team, std::shared_ptr<const ir::Playbook> playbook);
  CoachPermissions coach_permissions(int team) const;

  const MatchConfig& config() const;
  // The profile as played (half_seconds and team_size applied).
  const physics::Profile& profile() const;
  // The team's current playbook; std::out_of_range for a team that fields no robot.
  const ir::Playbook& playbook(int team) const;
  // A robot's agent, read-only (tests, the viewer's debug view); std::out_of_range for a robot
  // the match does not field.
  const agent::Agent& agent(physics::RobotId id) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The header a match with `config` writes: profile, seed, halves, the teams' names, schemes,
// plays, roles and IR hashes, and the configuration. Exposed for tools that write logs of
// their own.
LogHeader match_log_header(const MatchConfig& config, const physics::Profile& profile);

// FNV-1a 64 of ir::to_json_text(playbook), hex: the header's ir_hash.
std::string playbook_hash(const ir::Playbook& playbook);

// The profile a configuration plays on: the named profile with half_seconds and team_size
// applied. nullopt for an unknown profile name.
std::optional<physics::Profile> match_profile(const MatchConfig& config);

}  // namespace huddle::sim::match
