// McMillen & Veloso's distributed play-based role assignment (§3), for one robot.
//
// Leader (`LEADER lowest`, the default; `LEADER n` is below). The lowest-numbered robot on the
// field among this robot and the teammates it has heard from within COMM_TIMEOUT, provided this
// robot hears at least one teammate on the field (or is alone on it). The proviso is ours:
// without it a network outage would make every robot its own leader and the default play,
// "triggered by a failure of the leader or a network problem" (§3.2), would never run; with it a
// cut-off robot knows it is cut off and falls back.
//
// The leader runs SELECT_PLAY every tick on its own belief and allocates roles only when a play
// is newly selected or the set of active assignable robots changes (then ROLES k of the same
// play applies, for the new k), role-preservingly (allocation.h), each remaining role to the
// robot of highest UTILITY, evaluated on the leader's evaluator with the robot's features (its
// own live, a teammate's from its last report; a robot never reported ranks last). It
// broadcasts the play and the assignment when it takes over, at every change, and every
// broadcast_period in between.
//
// Takeover. A robot that becomes the leader (the old one not heard within COMM_TIMEOUT, or off
// the field) starts from the last assignment it knew: the newest broadcast it adopted, or, if it
// was in fallback, the fallback assignment every cut-off robot is running. It then re-selects, so
// roles survive the takeover; a changed team reallocates role-preservingly from there.
//
// Follower. It adopts the newest broadcast: one from the robot it would elect as leader beats one
// from anybody else (two robots can both believe they lead while a link is down); among equals
// the later sent_at, then the higher epoch, wins; older, repeated and malformed ones are ignored,
// and so are those from a robot off the field (a crashed robot's radio still repeats its last).
// It runs the adopted play and takes its role from it while the broadcast's robots are those
// the game controller lists. When they are not (a robot is out or back, and the leader's
// reallocation is still in the air), it runs at once the role that reallocation will give it:
// the same role-preserving allocation of ROLES k from the broadcast's assignment, on its own
// evaluator and its teammates' reports, so the team re-forms without a message (McMillen &
// Veloso §3: the ROLES k lines let a team "adapt to the loss of team members without the need
// for additional communication"). Every robot keeps its role if the new ROLES k still has it,
// so the prediction is exact whenever that leaves one role for one robot, and otherwise
// whenever the leader's utilities agree; the leader's next broadcast confirms or corrects it.
//
// Fallback. A robot that is not the leader and has adopted no broadcast within COMM_TIMEOUT, or
// hears no teammate on the field at all, runs the default play with the role the pre-agreed rule
// gives it (rule_role: rank by number among the active assignable robots of the game
// controller's list), so all cut-off robots derive one consistent assignment without messages.
// It leaves fallback at the next broadcast it adopts, or by becoming the leader.
//
// Two refinements keep a takeover seamless. A broadcast counts as heard while its leader is
// still heard (until the robot is in fallback: from there only a broadcast brings it back): the
// leader repeats it only every broadcast_period, so the last broadcast of a lost
// leader is older than its last message, and by the literal rule its followers (the successor
// among them) would fall back up to one period before the successor takes over, and the
// successor would start from the fallback assignment instead of the leader's. And when the leader
// a robot follows is replaced by another it hears, the robot keeps the assignment for up to
// COMM_TIMEOUT while the successor's first broadcast, built from that same assignment, is in the
// air. So a follower keeps its leader's last broadcast as long as it hears that leader at all;
// a leader whose broadcasts are lost while its other messages arrive is not detected, which is
// why the agent should put the leader's newest broadcast into every message it sends.
//
// Fixed leader (`LEADER n`, ir::Playbook::fixed_leader; McMillen & Veloso's literal scheme: the
// play selector runs "on one robot that is arbitrarily chosen to be the leader"). Robot n leads
// whenever it is on the field, whether or not it hears anyone, and no other robot ever leads or
// takes over. The others follow its broadcasts only, as above, and fall back when they have
// adopted none within COMM_TIMEOUT (or while n's messages keep arriving, its last broadcast
// still stands), until its next broadcast brings them back. So a crashed or penalised leader, or
// a radio partition, leaves the robots that do not hear it in the default play instead of
// electing a second leader. Everything else is as for the election.
//
// FIXED robots always hold their role and are never assigned; a robot off the field holds none.
//
// Weighted selection and adaptation (SELECTION weighted, ADAPT, OUTCOME; docs/language.md). Only
// the leader draws and learns. Every robot watches the playbook's outcomes every step
// (outcome_watch.h); when one happens to the play the leader runs, the play ends: with ADAPT the
// leader updates its weight (play_weights.h), and under SELECTION weighted it draws the next
// play from its own seeded stream (Fig. 3's rule otherwise, every step, on the current weights).
// A play's DURATION counts the time of play since the leader selected it (or took over). The
// leader broadcasts its weights with the play, at once when they change; a follower takes them
// from the broadcast it adopts, so a new leader continues from the weights it last heard, and a
// robot in fallback keeps them while it runs the default play.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "sim/coord/coordinator.h"

namespace huddle::sim::coord {

class PlayBasedCoordinator final : public Coordinator {
 public:
  PlayBasedCoordinator(std::shared_ptr<const ir::Playbook> playbook, int self,
                       const CoordinatorOptions& options);

 private:
  void run(const CoordinationInput& input, ir::PredicateEvaluator& evaluator) override;

  void lead(const CoordinationInput& input, ir::PredicateEvaluator& evaluator,
            std::span<const std::int32_t> outcomes);
  // The leader's lesson from this step's outcomes for the play it runs: events, weight updates.
  // Returns whether the play ended.
  bool learn(std::span<const std::int32_t> outcomes, std::int32_t play);
  void follow(bool connected, const CoordinationInput& input, ir::PredicateEvaluator& evaluator);
  void take_broadcasts(std::span<const PlayBroadcast> broadcasts, int elected);
  bool valid(const PlayBroadcast& broadcast) const;
  // Whether the known assignment still stands: adopted within COMM_TIMEOUT, or, unless this robot
  // is in fallback, its leader is still heard (see the header comment).
  bool known_fresh() const;
  // Reallocates `assignment` for `play` over the active assignable robots, role-preservingly
  // from the roles it gives now.
  void allocate_roles(PlayBroadcast& assignment, std::int32_t play, const ir::TeamFeatures& team,
                      ir::PredicateEvaluator& evaluator);
  // The default play with the rule roles over the active assignable robots.
  PlayBroadcast fallback_assignment() const;
  // This robot's role under `assignment` (see the header comment).
  std::int32_t own_role_in(const PlayBroadcast& assignment, const ir::TeamFeatures& team,
                           ir::PredicateEvaluator& evaluator);
  // The robots other than FIXED ones that `assignment` gives a role.
  RobotSet assigned_robots(const PlayBroadcast& assignment) const;

  bool leading_ = false;
  bool was_active_ = true;  // on the field at the previous step (a robot starts on it)
  PlayBroadcast own_;       // while leading: the assignment in force
  // The newest assignment this robot knows (adopted, or its own while leading) and when it was
  // heard (s; for its own, the last step it led).
  std::optional<PlayBroadcast> known_;
  double known_heard_at_ = kNever;
  int elected_ = -1;              // the leader this robot would have elected at the previous step
  std::uint32_t epoch_seen_ = 0;  // the highest epoch of any assignment seen or made
  double last_sent_ = kNever;     // s
  // Outcomes and DURATION (see the header comment), s.
  double playing_time_ = 0;    // of play (the game controller's Playing) this robot has seen
  double last_step_ = kNever;  // the previous step's now
  double play_began_at_ = 0;   // playing_time_ when the leader's current play began
  // The probabilities of the draw that chose the leader's current play (Selection), empty when
  // it was not drawn.
  std::vector<double> drawn_with_;

  // Allocation scratch, sized for the largest team.
  std::array<std::int32_t, kMaxRobots> robots_{};
  std::array<std::int32_t, kMaxRobots> previous_{};
  std::array<std::int32_t, kMaxRobots> assigned_{};
  std::array<double, kMaxRobots * kMaxRobots> matrix_{};
};

}  // namespace huddle::sim::coord
