// The match's records: the state of a match and each kind of event, one definition each. The
// match fills them; the log writes them as its `state` and `event` lines (docs/log.md) and the
// server sends the same objects on the WebSocket (docs/protocol.md), both through the one codec
// of record_json.h; metrics read them typed. Plain data: no JSON here.
//
// Each record lists its members for the codec in `fields(record, io)`: one `io(key, member)` per
// member, in the order they are written. The codec's writer and reader both walk that list, so a
// member added to a record and to its list is written, read back and sent with nothing else to
// change. How a member's type is written (a name of an enumeration, null for "none") is the
// codec's, once per type: record_json.h.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sim/behavior/behavior.h"
#include "sim/coord/events.h"
#include "sim/referee/referee.h"

namespace huddle::sim::match {

// World coordinates (docs/log.md): written [x, y] and [x, y, heading].
struct Point {
  double x = 0;  // m
  double y = 0;  // m
  friend bool operator==(const Point&, const Point&) = default;
};
struct Pose {
  double x = 0;        // m
  double y = 0;        // m
  double heading = 0;  // rad
  friend bool operator==(const Pose&, const Pose&) = default;
};

// Conventions of the members, which the codec keeps for every record: a std::string that is a
// name (a play, a role, a playbook) is "" for none and written null; a std::optional is written
// null when empty; a double is written rounded to 1 µs (times), a Point or Pose to 0.1 mm and
// 0.1 mrad, a std::vector<double> to 4 decimals.

// --- the state ---------------------------------------------------------------------------------

// One team's radio (net::TeamNetworkStats): counts of per-receiver copies, but `sent` and
// `rate_capped`, which count broadcasts.
struct NetworkRecord {
  std::int64_t sent = 0;                // broadcasts accepted
  std::int64_t rate_capped = 0;         // broadcasts refused by the sender's rate cap
  std::int64_t delivered = 0;           // copies delivered
  std::int64_t lost = 0;                // copies lost at random
  std::int64_t blacked_out = 0;         // copies lost to a scripted outage
  std::int64_t overflowed = 0;          // copies dropped for want of room in flight
  double mean_latency = 0;              // s, of delivered copies
  std::optional<double> last_delivery;  // s, match time of the last copy delivered; none yet

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("sent", r.sent);
    io("rate_capped", r.rate_capped);
    io("delivered", r.delivered);
    io("lost", r.lost);
    io("blacked_out", r.blacked_out);
    io("overflowed", r.overflowed);
    io("mean_latency", r.mean_latency);
    io("last_delivery", r.last_delivery);
  }
};

// One robot: the truth, and what its agent believes and does.
struct RobotRecord {
  int team = 0;
  int number = 1;
  bool active = true;  // on the field: neither penalised nor crashed
  bool penalised = false;
  bool crashed = false;              // off for good
  Pose pose;                         // the true pose
  Pose belief;                       // the agent's own pose estimate
  std::optional<Point> ball_belief;  // the agent's fused ball estimate; none: not known
  std::string play;                  // the play it runs ("": none)
  std::string role;                  // its role ("": none)
  behavior::ActionType action = behavior::ActionType::Stand;  // the behaviour's, this frame
  bool fallback = false;      // running the default play for want of a broadcast
  std::optional<int> leader;  // the robot whose assignment it runs; none: nobody's

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("active", r.active);
    io("penalised", r.penalised);
    io("crashed", r.crashed);
    io("pose", r.pose);
    io("belief", r.belief);
    io("ball_belief", r.ball_belief);
    io("play", r.play);
    io("role", r.role);
    io("action", r.action);
    io("fallback", r.fallback);
    io("leader", r.leader);
  }
};

// A team's play weights under ADAPT, as its leader holds them (with nobody leading, the first
// robot's on the field; coord::PlayWeights).
struct AdaptationRecord {
  std::vector<double> weights;  // one per play, in playbook order
  int version = 0;              // how many times they changed (updates, the coach's calls)
  bool frozen = false;          // the coach froze them

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("weights", r.weights);
    io("version", r.version);
    io("frozen", r.frozen);
  }
};

// One team as the viewers' scoreboard shows it, computed once here from its robots.
struct TeamRecord {
  int team = 0;
  std::string playbook;  // the current playbook's file name
  // The team's play: its leader's (the leader below), or with nobody leading the first robot's
  // on the field that runs one; "" for none.
  std::string play;
  std::optional<int> leader;  // the lowest-numbered robot on the field that believes it leads
  std::vector<int> fallback;  // the robots on the field running the default play for want of a
                              // broadcast, in number order
  bool timeout_used = false;  // the team's one timeout of the game
  NetworkRecord network;
  // ADAPT: the weights the team selects with (AdaptationRecord); none for a playbook without.
  std::optional<AdaptationRecord> adaptation;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("playbook", r.playbook);
    io("play", r.play);
    io("leader", r.leader);
    io("fallback", r.fallback);
    io("timeout_used", r.timeout_used);
    io("network", r.network);
    io("adaptation", r.adaptation);
  }
};

struct StateRecord {
  double time = 0;  // s, match time
  referee::GamePhase phase = referee::GamePhase::Kickoff;
  int half = 1;
  double half_left = 0;   // s of play left in the half
  double game_left = 0;   // s of play left in the game
  double pause_left = 0;  // s left of the current pause (0 while playing)
  std::array<int, 2> score = {0, 0};
  Point ball;                       // the true ball
  Point ball_velocity;              // m/s, the true ball's
  std::vector<RobotRecord> robots;  // (team, number) order
  std::array<TeamRecord, 2> teams;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("t", r.time);
    io("phase", r.phase);
    io("half", r.half);
    io("half_left", r.half_left);
    io("game_left", r.game_left);
    io("pause_left", r.pause_left);
    io("score", r.score);
    io("ball", r.ball);
    io("ball_velocity", r.ball_velocity);
    io("robots", r.robots);
    io("teams", r.teams);
  }
};

// --- events ------------------------------------------------------------------------------------

// Every kind of event, in the order of EventBody's alternatives (docs/log.md lists each). The
// names are record_names.h's.
enum class EventKind : std::uint8_t {
  // From the agents: each robot reports its own.
  PlayChange,
  RoleChange,
  LeaderChange,
  FallbackEntered,
  FallbackLeft,
  ForbidHeld,
  Outcome,
  // From the match.
  TeamLeaderChange,
  LeadersSplit,
  LeadersMerged,
  LeaderCrash,
  Coach,
  // From the referee.
  Goal,
  OutOfPlay,
  Restart,
  BallDropped,
  Penalty,
  Return,
  Crash,
  Timeout,
  Resume,
  HalfTime,
  SecondHalf,
  FullTime,
  NetworkOutageStart,
  NetworkOutageEnd,
  TrialEnd,
};

// What a coach's call asked for.
enum class CoachAction : std::uint8_t {
  Timeout,
  Resume,
  ForcePlay,
  SetWeights,
  ReplacePlaybook,
  FreezeWeights,
  ResetWeights,
};

// Why a coach's call was refused: the log's `refusal`, and the protocol's error code.
enum class CoachRefusal : std::uint8_t {
  NotAllowed,   // not now (the referee's rules, the game over), or no such team
  UnknownPlay,  // a play the team's playbook lacks
  BadValue,     // a hold below 0, a weight that is not finite, no playbook given
  BadPlaybook,  // not a valid IR, or a playbook for another team size
};

// How the fault script's "the leader crashes" chose its robot.
enum class CrashRule : std::uint8_t {
  BelievedLeader,  // the team's leader: the lowest-numbered robot on the field that leads
  LowestActive,    // nobody led: the lowest-numbered robot on the field
};

namespace event {

// A robot's play or role changed, it fell back to the default play or left it, or FORBID held
// it: `from` and `to` are names of its playbook's plays (roles for RoleChange), "" for none.
template <EventKind K>
struct AgentChange {
  static constexpr EventKind kind = K;
  int team = 0;
  int number = 1;
  std::string from;
  std::string to;
  coord::Reason reason = coord::Reason::Selected;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("from", r.from);
    io("to", r.to);
    io("reason", r.reason);
  }
};
using PlayChange = AgentChange<EventKind::PlayChange>;
using RoleChange = AgentChange<EventKind::RoleChange>;
using FallbackEntered = AgentChange<EventKind::FallbackEntered>;
using FallbackLeft = AgentChange<EventKind::FallbackLeft>;
using ForbidHeld = AgentChange<EventKind::ForbidHeld>;

// The leader saw one of its playbook's OUTCOME lines happen to the play it runs, which ends the
// play; with ADAPT it updated the play's weight (unless the coach froze them or forced the play).
struct Outcome {
  static constexpr EventKind kind = EventKind::Outcome;
  int team = 0;
  int number = 1;               // the leader
  std::string play;             // the play it happened to
  std::string outcome;          // as the playbook writes it: goalFor, ..., timeout, a predicate
  double reward = 0;            // the OUTCOME line's
  std::vector<double> weights;  // ADAPT: every play's weight after it; empty without ADAPT

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("play", r.play);
    io("outcome", r.outcome);
    io("reward", r.reward);
    io("weights", r.weights);
  }
};

// Whose assignment a robot runs changed: robot numbers, none for nobody's.
struct LeaderChange {
  static constexpr EventKind kind = EventKind::LeaderChange;
  int team = 0;
  int number = 1;
  std::optional<int> from;
  std::optional<int> to;
  coord::Reason reason = coord::Reason::Broadcast;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("from", r.from);
    io("to", r.to);
    io("reason", r.reason);
  }
};

// The team's leader changed (TeamRecord::leader's rule); none: nobody leads.
struct TeamLeaderChange {
  static constexpr EventKind kind = EventKind::TeamLeaderChange;
  int team = 0;
  std::optional<int> from;
  std::optional<int> to;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("from", r.from);
    io("to", r.to);
  }
};

// Two robots or more on the field each believe they lead (a partition of the radio).
struct LeadersSplit {
  static constexpr EventKind kind = EventKind::LeadersSplit;
  int team = 0;
  std::vector<int> leaders;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("leaders", r.leaders);
  }
};

// One leader is left again after a split (none: nobody leads).
struct LeadersMerged {
  static constexpr EventKind kind = EventKind::LeadersMerged;
  int team = 0;
  std::optional<int> leader;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("leader", r.leader);
  }
};

// The fault script's "the leader crashes", resolved: the robot chosen and by which rule (none:
// the team had nobody on the field).
struct LeaderCrash {
  static constexpr EventKind kind = EventKind::LeaderCrash;
  int team = 0;
  std::optional<int> number;
  std::optional<CrashRule> rule;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("rule", r.rule);
  }
};

// A coach's call, accepted or refused (`refusal` and `reason` say why; none and "" when
// accepted), with the details of its action.
struct Coach {
  static constexpr EventKind kind = EventKind::Coach;
  int team = 0;
  CoachAction action = CoachAction::Timeout;
  std::string play;             // ForcePlay: the play asked for
  std::optional<double> hold;   // ForcePlay: s after play resumes; none: until another one
  std::vector<double> weights;  // SetWeights: one per play, in playbook order
  std::string playbook;         // ReplacePlaybook: its file name ("": none given)
  std::string ir_hash;          // ReplacePlaybook: playbook_hash()
  bool frozen = false;          // FreezeWeights: frozen (true) or thawed (false)
  bool scheduled = false;       // the experiment's coach schedule, not a live coach, made it
  bool accepted = false;
  std::optional<CoachRefusal> refusal;
  std::string reason;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("action", r.action);
    switch (r.action) {
      case CoachAction::ForcePlay:
        io("play", r.play);
        io("hold", r.hold);
        break;
      case CoachAction::SetWeights:
        io("weights", r.weights);
        break;
      case CoachAction::ReplacePlaybook:
        io("playbook", r.playbook);
        io("ir_hash", r.ir_hash);
        break;
      case CoachAction::FreezeWeights:
        io("frozen", r.frozen);
        break;
      case CoachAction::Timeout:
      case CoachAction::Resume:
      case CoachAction::ResetWeights:
        break;
    }
    io("scheduled", r.scheduled);
    io("accepted", r.accepted);
    io("refusal", r.refusal);
    io("reason", r.reason);
  }
};

struct Goal {
  static constexpr EventKind kind = EventKind::Goal;
  int team = 0;                       // the scorer
  std::array<int, 2> score = {0, 0};  // after it
  Point position;                     // the ball where it crossed the line

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("score", r.score);
    io("position", r.position);
  }
};

struct OutOfPlay {
  static constexpr EventKind kind = EventKind::OutOfPlay;
  std::optional<int> last_touch;  // the team that touched it last; none: nobody
  Point position;                 // where it crossed the line

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("last_touch", r.last_touch);
    io("position", r.position);
  }
};

struct Restart {
  static constexpr EventKind kind = EventKind::Restart;
  referee::RestartKind restart = referee::RestartKind::Kickoff;
  std::optional<int> team;  // who takes it; none: neutral
  Point position;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("restart", r.restart);
    io("team", r.team);
    io("position", r.position);
  }
};

struct BallDropped {
  static constexpr EventKind kind = EventKind::BallDropped;
  Point position;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("position", r.position);
  }
};

struct Penalty {
  static constexpr EventKind kind = EventKind::Penalty;
  int team = 0;
  int number = 1;
  referee::RemovalReason reason = referee::RemovalReason::Scripted;
  double until = 0;  // s, match time of its return

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("reason", r.reason);
    io("until", r.until);
  }
};

// A penalised robot came back on.
struct Return {
  static constexpr EventKind kind = EventKind::Return;
  int team = 0;
  int number = 1;
  Point position;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("position", r.position);
  }
};

// A robot left for good.
struct Crash {
  static constexpr EventKind kind = EventKind::Crash;
  int team = 0;
  int number = 1;
  referee::RemovalReason reason = referee::RemovalReason::Scripted;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
    io("number", r.number);
    io("reason", r.reason);
  }
};

// An event of a team alone: its timeout began or ended, its radio's scripted outage.
template <EventKind K>
struct TeamEvent {
  static constexpr EventKind kind = K;
  int team = 0;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("team", r.team);
  }
};
using Timeout = TeamEvent<EventKind::Timeout>;
using Resume = TeamEvent<EventKind::Resume>;
using NetworkOutageStart = TeamEvent<EventKind::NetworkOutageStart>;
using NetworkOutageEnd = TeamEvent<EventKind::NetworkOutageEnd>;

// An event of the game's clock alone.
template <EventKind K>
struct GameEvent {
  static constexpr EventKind kind = K;

  template <class R, class Io>
  static void fields(R&, Io&) {}
};
using HalfTime = GameEvent<EventKind::HalfTime>;
using SecondHalf = GameEvent<EventKind::SecondHalf>;
using FullTime = GameEvent<EventKind::FullTime>;

// A trial ended (MatchConfig::trial), at the event's time: the match is over, and no
// `full_time` follows.
struct TrialEnd {
  static constexpr EventKind kind = EventKind::TrialEnd;
  referee::TrialEndingKind ending = referee::TrialEndingKind::TimeLimit;

  template <class R, class Io>
  static void fields(R& r, Io& io) {
    io("ending", r.ending);
  }
};

}  // namespace event

// One event's kind and fields: the alternative of index k is the kind EventKind(k).
using EventBody =
    std::variant<event::PlayChange, event::RoleChange, event::LeaderChange, event::FallbackEntered,
                 event::FallbackLeft, event::ForbidHeld, event::Outcome, event::TeamLeaderChange,
                 event::LeadersSplit, event::LeadersMerged, event::LeaderCrash, event::Coach,
                 event::Goal, event::OutOfPlay, event::Restart, event::BallDropped, event::Penalty,
                 event::Return, event::Crash, event::Timeout, event::Resume, event::HalfTime,
                 event::SecondHalf, event::FullTime, event::NetworkOutageStart,
                 event::NetworkOutageEnd, event::TrialEnd>;

struct EventRecord {
  double time = 0;  // s, match time
  EventBody body;

  EventKind kind() const { return static_cast<EventKind>(body.index()); }
  // The event as that kind, or nullptr when it is another.
  template <class Event>
  const Event* as() const {
    return std::get_if<Event>(&body);
  }
};

namespace detail {
template <std::size_t... I>
constexpr bool kinds_in_order(std::index_sequence<I...>) {
  return ((static_cast<std::size_t>(std::variant_alternative_t<I, EventBody>::kind) == I) && ...);
}
}  // namespace detail
static_assert(detail::kinds_in_order(std::make_index_sequence<std::variant_size_v<EventBody>>()),
              "EventBody's alternatives must follow EventKind's order");

}  // namespace huddle::sim::match
