// One robot as an independent agent (ARCHITECTURE.md: agents know only what they perceive and
// hear): observation + messages in, command + messages out. It holds only its own belief (a
// world::WorldModel), its PredicateEvaluator, its coordinator (sim/coord) and what it last heard
// from each teammate. It never sees the true world, the referee's internals or another agent's
// memory: tick() takes exactly the robot's Observation, the envelopes its radio received and the
// game controller's information, and a test checks both the signature and the includes of this
// folder.
//
// Frames. World (field) coordinates: the home team (team 0) defends negative x, the away team
// (team 1) positive x, for the whole match. The IR's features say "our goal at negative x", so
// the agent works in its *team frame*: world coordinates turned half a circle for team 1 (x and
// y negated, heading + pi), unchanged for team 0. The turn is a rotation, not a reflection, so
// covariances, bearings and turn rates are unchanged by it. The observation is turned into the
// team frame on the way in, the command back into world coordinates on the way out. Team
// messages are in the team frame (sender and receivers share it). AgentStatus is in world
// coordinates, for the log and the viewer.
//
// Not thread-safe; agents share no mutable state, so different agents may tick on different
// threads.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "ir/eval.h"
#include "ir/ir.h"
#include "sim/behavior/behavior.h"
#include "sim/coord/coordinator.h"
#include "sim/net/network.h"
#include "sim/perception/observation.h"
#include "sim/perception/pose.h"
#include "sim/physics/profile.h"
#include "sim/world/world_model.h"

namespace huddle::sim::agent {

using behavior::ActionType;
using behavior::MotionCommand;

// A robot's utility for every role of its playbook (index = role index), as a TeamMessage
// carries it: inline for up to kInline roles, so that making, sending (one copy per teammate)
// and delivering a message allocates nothing; a larger playbook's utilities go to the heap.
// kInline: the prelude has 12 roles and the playbooks in plays/ at most 14.
class RoleUtilities {
 public:
  static constexpr std::size_t kInline = 24;

  void assign(std::span<const double> values) {
    size_ = values.size();
    if (size_ <= kInline) {
      spill_.clear();
      std::copy(values.begin(), values.end(), inline_.begin());
    } else {
      spill_.assign(values.begin(), values.end());
    }
  }
  void clear() {
    size_ = 0;
    spill_.clear();
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const double* data() const { return size_ <= kInline ? inline_.data() : spill_.data(); }
  const double* begin() const { return data(); }
  const double* end() const { return data() + size_; }
  double operator[](std::size_t i) const { return data()[i]; }

 private:
  std::size_t size_ = 0;
  std::array<double, kInline> inline_{};
  std::vector<double> spill_;  // only beyond kInline roles
};

// The radio payload: what one robot tells its teammates. Team frame.
struct TeamMessage {
  world::TeammateReport report;           // own pose, own-camera ball estimate, possession evidence
  std::int32_t role = -1;                 // role index in the team's playbook, -1: none
  ActionType action = ActionType::Stand;  // what it did at the tick it sent this
  // s, its own estimate of its time to reach the ball (ir::RobotFeatures::time_to_ball), to
  // where it believes the ball is (or was last believed to be, when it has lost it).
  double time_to_ball = 0;
  // How many times the sender's playbook has been replaced (replace_playbook; new weights keep
  // the plays and roles, so they do not count). Every robot of a team gets the same
  // replacements, so a receiver whose count differs takes only the report from the message:
  // role, play and utilities index another playbook.
  std::uint32_t playbook_epoch = 0;
  // Play-based scheme, from the leader: its newest play broadcast, carried in every message it
  // sends while it leads (sim/coord/play_based.h asks for this).
  std::optional<coord::PlayBroadcast> play;
  // Utility-based scheme: its utility for every role of the playbook (index = role index);
  // empty under the other schemes.
  RoleUtilities utilities;
};

using Envelope = net::Envelope<TeamMessage>;

// The game controller's phases, as referee::GamePhase names them (the match runner maps them one
// to one). Agents play only in Playing.
enum class GamePhase : std::uint8_t { Kickoff, Playing, GoalScored, HalfTime, Timeout, FullTime };

// What a real robot learns from the game controller, in this team's terms (ours/theirs). Filled
// by the match runner from the referee's GameState.
struct GameControllerInfo {
  GamePhase phase = GamePhase::Kickoff;
  int half = 1;               // 1 or 2
  double game_time_left = 0;  // s of play left in the game
  double half_time_left = 0;  // s of play left in this half
  int our_score = 0;
  int their_score = 0;
  // Numbers of our robots on the field (not penalised, not crashed), this robot included when it
  // is on. The storage is the caller's; it must stay valid during tick().
  std::span<const int> our_active;
  int their_active = 0;  // how many of theirs are on the field
};

struct AgentConfig {
  int team = 0;              // 0: home, defends negative x; 1: away, defends positive x
  int number = 1;            // 1..the playbook's TEAM
  physics::RobotSpec robot;  // this robot's hardware (physics::robot_spec(profile, number))
  physics::FieldSpec field;  // the field, from the rules
  physics::BallSpec ball;    // the ball, from the rules (its radius)
  // The coordinator's options; `scheme` unset runs the playbook's COORDINATION.
  coord::CoordinatorOptions coordination;
  // The belief's tunables. The agent sets team, number, team_size (the playbook's TEAM),
  // field_size (from `field`), robot_radius and ball_radius (from `robot` and `ball`: the ball
  // control distances follow them) and teammate_timeout (the playbook's COMM_TIMEOUT at
  // construction: a replaced playbook keeps the belief, and with it this timeout) itself.
  world::WorldModelConfig world;
  behavior::BehaviorParams behavior;
  // Hz, how often the agent broadcasts its TeamMessage: the radio's 10 Hz rate cap
  // (net::NetworkConfig::rate_cap). The first tick always sends.
  double message_rate = 10.0;
};

// What one tick decided. Valid until the next tick.
struct AgentOutput {
  MotionCommand command;               // world coordinates, within the robot's limits
  std::optional<TeamMessage> message;  // to broadcast now (rate-limited to message_rate)
  ActionType action = ActionType::Stand;
  // What the coordinator reports changed this tick (play, role, leader, fallback, FORBID
  // blocks, outcomes), in order. Usually empty.
  std::vector<coord::CoordinationEvent> events;
  // ADAPT, at a tick with an outcome among the events: the weights after it, one per play;
  // empty otherwise.
  std::vector<double> weights;
};

// The agent's state for the match log and the viewer. World coordinates.
struct AgentStatus {
  double time = 0;         // s, match time of the last tick
  std::int32_t play = -1;  // index into the playbook's plays
  std::int32_t role = -1;  // index into the playbook's roles, -1: none
  bool fallback = false;   // play-based: running the default play for lack of broadcasts
  int leader = -1;         // whose assignment it runs, -1: none (fallback, utility, greedy)
  ActionType action = ActionType::Stand;
  bool yielded = false;   // backed off the ball for a teammate (non-interference)
  perception::Pose pose;  // believed own pose
  bool ball_known = false;
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();  // m, believed (last believed when unknown)
  bool has_ball = false;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  // m, where the behaviour is heading
  std::uint32_t playbook_epoch = 0;
  // ADAPT (zero otherwise): the weights this robot selects with or would (coord::PlayWeights),
  // one per play, their version and the coach's freeze.
  std::array<double, ir::kMaxAdaptivePlays> weights{};
  std::uint32_t weights_version = 0;
  bool weights_frozen = false;
};

// `playbook` with the play weights `weights` (one per play, in playbook order), and nothing else
// changed: what a coach's set_weights gives every robot of the team. Throws
// std::invalid_argument for a count other than the number of plays or a weight that is not
// finite.
std::shared_ptr<const ir::Playbook> with_weights(const ir::Playbook& playbook,
                                                 std::span<const double> weights);

class Agent {
 public:
  // Throws std::invalid_argument for a null or invalid playbook (ir::validate), a team other
  // than 0 or 1, a number outside 1..TEAM, a message_rate that is not a positive number, or
  // coordinator options the coordinator refuses.
  Agent(const AgentConfig& config, std::shared_ptr<const ir::Playbook> playbook);
  Agent(Agent&&) noexcept;
  Agent& operator=(Agent&&) noexcept;
  Agent(const Agent&) = delete;
  Agent& operator=(const Agent&) = delete;
  ~Agent();

  // One decision at match time `now` (s, never decreasing): advance the belief, take in the
  // observation (world coordinates, of this robot) and each message of the inbox (envelopes
  // from other teams or from this robot itself are ignored), build the team features from the
  // belief and the game controller, update the predicates, run the coordinator, run the
  // behaviour of its role, and emit a message when one is due. Outside Playing, and while this
  // robot is not on the field, it stands still (the referee places robots for kickoffs) but keeps
  // believing, coordinating and talking.
  AgentOutput tick(double now, const perception::Observation& observation,
                   std::span<const Envelope> inbox, const GameControllerInfo& game);

  const AgentStatus& status() const;
  const AgentConfig& config() const;
  const ir::Playbook& playbook() const;
  // The belief, team frame (for tests and the viewer's debug view).
  const world::WorldModel& world_model() const;

  // The coach's play override (at a timeout or halftime; give it to every robot of the team).
  // The team runs `play` through the stoppage and for `hold_seconds` of match time after play
  // resumes (default: until release_play() or another override), then selects as usual,
  // starting from it. Throws std::out_of_range for a play index outside the playbook.
  void force_play(std::int32_t play, double hold_seconds = std::numeric_limits<double>::infinity());
  void release_play();

  // The coach's new play weights, used from the next tick: `reweighted` is the team's playbook
  // with other weights (with_weights below; one for the whole team, shared). Unlike
  // replace_playbook, everything else carries on: the coordinator's state (leader, assignment,
  // a coach override waiting or running) and the predicates. Throws std::invalid_argument for a
  // null playbook or one whose plays differ from the current one's in number.
  void set_weights(std::shared_ptr<const ir::Playbook> reweighted);
  // The coach's freeze and reset of ADAPT's weights (coord::Coordinator's; give them to every
  // robot of the team).
  void freeze_weights(bool frozen);
  void reset_weights();
  // Weights learnt in an earlier match, one per play, to start from (before the first tick).
  // Throws std::invalid_argument for a count other than the number of plays.
  void start_from_weights(std::span<const double> weights);

  // The coach's new playbook (compiled and validated by the server; give it to every robot of
  // the team at the same stoppage). The belief, the message schedule and the behaviour's memory
  // carry over; the predicates and the coordinator start afresh on the new playbook, and a coach
  // override ends. Messages still in the air from before the change carry the old epoch, so
  // their roles, plays and utilities are not read against the new playbook.
  // Roles by name: status() and what this robot knows of its teammates' roles are translated at
  // once to the play and roles of the same name in the new playbook (-1 where it has none). The
  // coordinator's first step on the new playbook then assigns roles itself (play-based: the
  // leader starts from the default play's rule roles and allocates role-preservingly from
  // there; utility-based and greedy recompute as every tick), because sim/coord takes no
  // starting assignment. Throws std::invalid_argument for a playbook the constructor would
  // refuse or one for another team size, and then keeps the old playbook.
  void replace_playbook(std::shared_ptr<const ir::Playbook> playbook);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace huddle::sim::agent
