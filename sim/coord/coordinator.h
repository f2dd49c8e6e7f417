// The coordination schemes of the two papers as pure, deterministic, per-agent logic. What one
// agent knows goes in (its belief, the game controller's list of robots on the field, what it
// heard from its teammates); its play, its role, and what it wants to broadcast come out. No
// physics, no network, no clock but the match time it is handed: the same inputs give the same
// outputs, byte for byte.
//
// The agent calls step() once per tick, after updating its PredicateEvaluator for the tick, and
// puts the output's `broadcast` (when set) and `utilities` (when not empty) into its radio
// message. Three schemes (ir::Scheme):
//
//  - PlayBased (McMillen & Veloso §3): a leader (elected, or robot n under the playbook's
//    LEADER n) runs SELECT_PLAY (Fig. 3) continuously, allocates roles role-preservingly only
//    when a play is newly selected or the team changes, and broadcasts play + assignment; the
//    others follow the newest broadcast, and fall back to the default play by a pre-agreed rule
//    when they hear none within COMM_TIMEOUT.
//  - UtilityBased (Spaan, Vlassis & Groen §3.1): every robot selects the play itself, reports its
//    utility for every role, and assigns the play's role sequence M' to the robots it hears.
//  - Greedy: the baseline McMillen & Veloso improve on: Attacker, Defender, Supporter recomputed
//    every tick.
//
// Steady-state steps never allocate: every buffer is sized at construction (the server runs
// 8 agents x 100 ticks/s x 20 min, about a million steps per match).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "ir/eval.h"
#include "ir/ir.h"
#include "sim/common/random.h"
#include "sim/coord/events.h"
#include "sim/coord/outcome_watch.h"
#include "sim/coord/play_selector.h"
#include "sim/coord/play_weights.h"
#include "sim/coord/robot_set.h"

namespace huddle::sim::coord {

inline constexpr double kNever = -std::numeric_limits<double>::infinity();

// A teammate as this agent last heard it. Entries for this robot itself, for numbers outside the
// team, and repeats of a number (all but the most recently heard) are ignored.
struct TeammateView {
  int number = 0;  // 1..team_size
  // s, match clock: when the last message of any kind from it arrived; kNever if none did. A
  // teammate is "heard" when now - last_heard <= COMM_TIMEOUT.
  double last_heard = kNever;
  // Its pose, ball control and time to the ball from its last report (metres, seconds, as in
  // ir::RobotFeatures). `number` and `holds_role` are set by the coordinator when it evaluates a
  // utility, so the agent need not fill them.
  ir::RobotFeatures features;
  // Its utility for each role of the playbook (index = role index), from its last report under
  // the utility scheme; empty when it reported none. The storage belongs to the agent and must
  // stay valid during step().
  std::span<const double> utilities;
};

// The leader's play broadcast (play-based scheme). Trivially copyable and small (about 180
// bytes), so the network can copy it into every receiver's inbox.
struct PlayBroadcast {
  int leader = 0;          // the sender, which believed itself the leader
  std::int32_t play = -1;  // index into the playbook's plays
  // role_of_robot[n-1]: the role index robot n holds in the assignment, -1 for a robot that is
  // not on the field. FIXED robots are listed with their fixed role; entries past team_size
  // are -1.
  std::array<std::int16_t, kMaxRobots> role_of_robot{};
  // The assignment's version: +1 whenever the leader changes the play or the roles. A new leader
  // continues from the highest epoch it has seen, so epochs keep growing across takeovers.
  std::uint32_t epoch = 0;
  double sent_at = 0;  // s, match clock, when the leader produced it
  // ADAPT: the leader's weights (PlayWeights), one per play, and their version; unused (0)
  // for a playbook that does not adapt.
  std::array<double, ir::kMaxAdaptivePlays> weights{};
  std::uint32_t weights_version = 0;
  friend bool operator==(const PlayBroadcast&, const PlayBroadcast&) = default;
};

struct CoordinationInput {
  double now = 0;  // s, match clock; must not run backwards
  // The game controller's phase is Playing: outcomes other than goals are watched, and a play's
  // DURATION runs, only then.
  bool playing = true;
  // Robot numbers of this team on the field (not penalised, not crashed), from the game
  // controller: robots know who is penalised, as real ones do. May include this robot.
  std::span<const int> active;
  ir::TeamFeatures team;   // this robot's own belief about the match
  ir::RobotFeatures self;  // this robot, live (its `number` is set by the coordinator)
  std::span<const TeammateView> teammates;
  // Every play broadcast received since the previous step, in any order; old, repeated and
  // out-of-order ones are sorted out by the coordinator. Ignored by the utility and greedy
  // schemes.
  std::span<const PlayBroadcast> broadcasts;
  // Utility scheme: whether the output's `utilities` must hold every role's utility (the robot
  // reports them to its teammates after this step). When false, only the utilities this step's
  // own assignment reads are computed, the others read NaN: the assignment is the same, and a
  // robot that reports at 10 Hz but decides at 30 Hz evaluates a third of the utilities.
  bool report_utilities = true;
};

struct CoordinationOutput {
  std::int32_t play = -1;  // the play this robot runs (greedy: the default play, for logs)
  // The role this robot runs, -1 when it has none (it is not on the field, or a utility-based
  // role sequence ran out before it).
  std::int32_t role = -1;
  bool fallback = false;  // play-based: running the default play because no broadcast came
  // The robot whose assignment this robot runs: itself when it leads, the sender of the
  // broadcast it follows, -1 in fallback and under the utility and greedy schemes.
  int leader = -1;
  // Set when this robot leads and its broadcast is due: the step it took over, every change of
  // play or roles, and every CoordinatorOptions::broadcast_period in between. Send it now.
  std::optional<PlayBroadcast> broadcast;
  // Utility scheme: this robot's utility for every role of the playbook (index = role index), to
  // report to its teammates (NaN for the roles left out when the input did not ask to report
  // them); empty under the other schemes. Valid until the next step().
  std::span<const double> utilities;
  // What changed in this step, in the order it happened. Valid until the next step().
  std::span<const CoordinationEvent> events;
};

struct CoordinatorOptions {
  std::optional<ir::Scheme> scheme;  // the scheme to run; unset: the playbook's COORDINATION
  // s, how often a leader repeats its broadcast when nothing changes. 0.25 s is 4 Hz: a
  // follower survives three lost broadcasts in a row before a 1 s COMM_TIMEOUT runs out.
  double broadcast_period = 0.25;
  // s, the greedy attacker's hysteresis; unset: the playbook's greedy_hysteresis.
  std::optional<double> greedy_hysteresis;
  // The seed of this robot's stream for SELECTION weighted's draws (the match derives one per
  // robot from its own seed); only a leader draws.
  std::uint64_t seed = 0;
};

class Coordinator {
 public:
  // A coordinator for robot `self` (1..team_size) running `playbook`, which it shares, read
  // only, with its teammates' coordinators and agents (one playbook per team). Throws
  // std::invalid_argument when the playbook is null or fails ir::validate, `self` is out of
  // range, an option is negative or not finite, or the greedy scheme is asked of a playbook
  // without the prelude roles Attacker, Defender and Supporter.
  static std::unique_ptr<Coordinator> make(std::shared_ptr<const ir::Playbook> playbook, int self,
                                           const CoordinatorOptions& options = {});
  // The same with a copy of `playbook` of its own (tests, tools).
  static std::unique_ptr<Coordinator> make(const ir::Playbook& playbook, int self,
                                           const CoordinatorOptions& options = {});

  virtual ~Coordinator() = default;
  Coordinator(const Coordinator&) = delete;
  Coordinator& operator=(const Coordinator&) = delete;

  // One tick. `evaluator` is this robot's, for the same playbook, already updated for `input.now`
  // (it is not const because evaluating a utility uses its scratch memory). The output's spans
  // point into this coordinator and stay valid until the next call.
  CoordinationOutput step(const CoordinationInput& input, ir::PredicateEvaluator& evaluator);

  // The coach's override at a timeout or halftime (McMillen & Veloso §5: "we could manually
  // change the team's strategy at halftime or during a timeout"). Give it to every robot of the
  // team; it takes effect through whoever decides:
  //  - play-based: the robot that leads at a step before `until` (s, match clock) runs `play`
  //    instead of SELECT_PLAY, allocating roles role-preservingly and broadcasting at once; a
  //    robot that takes over during the hold keeps it. A follower's copy only waits in case it
  //    becomes the leader.
  //  - utility-based: every robot runs `play` until `until`.
  //  - greedy: no effect (the scheme has a single formation).
  // The override ends at the first step at or after `until`: that step still runs `play` (so
  // `until` <= now means "select it once"), and from the next one ordinary selection resumes,
  // starting from `play`, with its FORBIDs: the team stays in it only while Fig. 3 keeps it.
  // A later call replaces an earlier one. Throws std::out_of_range for a play index outside the
  // playbook.
  void force_play(std::int32_t play, double until);
  // Ends an override now: the next step selects as usual.
  void release_play();
  // The coach's new play weights: `reweighted` is the team's playbook with other weights and
  // nothing else changed (the caller checks it). Selection uses them from the next step, and
  // everything else carries on as it was, the leader, the assignment and a coach override
  // included.
  // With ADAPT, the learnt weights become the reweighted playbook's too (a new version).
  void set_weights(std::shared_ptr<const ir::Playbook> reweighted);
  // The coach's freeze (ADAPT stops updating the weights; selection goes on with them) and
  // reset (the weights go back to the playbook's, what was learnt is forgotten). Give them to
  // every robot of the team, as set_weights.
  void freeze_weights(bool frozen) { weights_.freeze(frozen); }
  void reset_weights();
  // Weights learnt in an earlier match, one per play, to start this one from (before the first
  // step; the caller checks them against the playbook's bounds).
  void start_from_weights(std::span<const double> weights) { weights_.set(weights); }
  // The weights this robot selects with, or would if it led: its own as leader, its leader's
  // as last heard otherwise.
  const PlayWeights& weights() const { return weights_; }

  ir::Scheme scheme() const { return scheme_; }
  int self() const { return self_; }
  const ir::Playbook& playbook() const { return *playbook_; }

 protected:
  Coordinator(std::shared_ptr<const ir::Playbook> playbook, int self, ir::Scheme scheme,
              const CoordinatorOptions& options);

  // The scheme's decision for this tick: sets the output state through set_play, set_role,
  // set_leader and set_fallback (which record the events), and may set broadcast_.
  virtual void run(const CoordinationInput& input, ir::PredicateEvaluator& evaluator) = 0;

  // --- Per-step views, built by step() before run() ----------------------------------------
  double now_ = 0;       // s
  RobotSet active_;      // on the field (game controller)
  RobotSet assignable_;  // on the field and not FIXED
  RobotSet heard_;       // teammates on the field heard within COMM_TIMEOUT (never self)
  // The teammate entry for each number (index = number), null when none; valid during run().
  std::array<const TeammateView*, kMaxRobots + 1> views_{};
  // A robot's features for evaluating utilities: the live self, a teammate's last report (with
  // `number` set); null for a teammate never reported.
  const ir::RobotFeatures* features_of(int number) const;
  ir::RobotFeatures self_features_;

  // --- Output state, kept across steps ------------------------------------------------------
  void set_play(std::int32_t play, Reason reason);
  void set_role(std::int32_t role, Reason reason);
  void set_leader(int leader, Reason reason);
  // Call before set_play: the event names the play left and `play`, the one run from now on.
  void set_fallback(bool fallback, Reason reason, std::int32_t play);
  void add_event(EventKind kind, Reason reason, std::int32_t from, std::int32_t to);
  // This step's play, from `current`: the coach's override while one is in force, else the
  // playbook's SELECTION: Fig. 3 every step, or, weighted, a draw when `current` has `ended`
  // (an outcome, its DURATION), is no longer applicable or is none yet. Reports a FORBID block
  // once when it starts, not every tick.
  Selection select_play(const ir::PredicateEvaluator& evaluator, std::int32_t current,
                        bool ended = false);
  // Whether the coach's override decides this step's play.
  bool current_forced() const { return forced_play_ >= 0; }
  std::int32_t play_ = -1;
  std::int32_t role_ = -1;
  int leader_ = -1;
  bool fallback_ = false;
  std::optional<PlayBroadcast> broadcast_;
  std::vector<double> utilities_;  // the utility scheme sizes it to the roles once

  // The FIXED role of robot `number`, -1 when it is not FIXED.
  std::int32_t fixed_role(int number) const {
    return number >= 1 && number <= kMaxRobots ? fixed_role_[static_cast<std::size_t>(number)] : -1;
  }

  std::shared_ptr<const ir::Playbook> playbook_;  // never null; replaced only by set_weights
  const int self_;
  const ir::Scheme scheme_;
  const CoordinatorOptions options_;
  const PlaySelector selector_;
  PlayWeights weights_;    // what selection reads (play_weights.h)
  OutcomeWatch outcomes_;  // what the play-based leader learns from
  Random draws_;           // SELECTION weighted's draws
  RobotSet fixed_;         // FIXED robots

 private:
  std::array<std::int32_t, kMaxRobots + 1> fixed_role_{};
  std::int32_t forced_play_ = -1;
  double forced_until_ = 0;
  std::int32_t forbid_blocked_ = -1;  // the play a running FORBID block keeps the team from
  // This step's events; a step records at most a handful (one of each kind), so a fixed array
  // holds them without allocating.
  std::array<CoordinationEvent, 16> events_{};
  std::size_t event_count_ = 0;
};

}  // namespace huddle::sim::coord
