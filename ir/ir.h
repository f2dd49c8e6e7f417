// The playbook IR: what the compiler produces and the simulator executes. Plain data with no
// behaviour; the single contract between compiler/ and sim/ (the simulator never sees a parse
// tree). Serialised by ir_json.h, documented in docs/ir.md. Bump kIrVersion on any change of
// meaning or shape.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace huddle::ir {

inline constexpr int kIrVersion = 3;

// ---------------------------------------------------------------------------------------------
// Expressions, lowered to a tape: nodes in evaluation order, each reading only earlier nodes,
// so evaluating is one forward loop with no recursion and no text. The result is the last node.

enum class ValueType : std::uint8_t { Number, Boolean, Possession, Point };

// World features an expression can read. Team features are known to every robot's world model;
// robot features (Self*, TimeToBall) describe the robot whose utility is being computed and are
// only allowed in a UTILITY. Units: metres, seconds; field coordinates have the origin at the
// centre, our goal at negative x.
enum class Feature : std::uint8_t {
  Half,           // number: 1 or 2
  TimeLeft,       // number, s: left in the game (both halves)
  HalfTimeLeft,   // number, s: left in the current half
  OurScore,       // number
  TheirScore,     // number
  GoalDiff,       // number: OurScore - TheirScore
  OurActive,      // number: our robots on the field (not penalised, not crashed)
  TheirActive,    // number
  Possession,     // possession
  BallX,          // number, m
  BallY,          // number, m
  FieldLength,    // number, m: goal line to goal line
  FieldWidth,     // number, m: touchline to touchline
  Ball,           // point: the ball
  OurGoal,        // point: centre of our goal mouth
  TheirGoal,      // point: centre of their goal mouth
  SelfX,          // number, m (robot)
  SelfY,          // number, m (robot)
  SelfNumber,     // number: 1..TEAM (robot)
  SelfHasBall,    // boolean: the robot controls the ball (robot)
  SelfHoldsRole,  // boolean: the robot already holds the role being assigned (robot) —
                  //   Spaan et al.'s "continuing in the same role" term
  TimeToBall,     // number, s: the robot's estimate of its time to reach the ball (robot)
  Self,           // point: the robot's own position (robot)
};

// Possession values, as Constant nodes of type Possession store them.
enum class PossessionValue : std::uint8_t { None = 0, Ours = 1, Theirs = 2 };

// The operators keep their groups.
// clang-format off
enum class Op : std::uint8_t {
  Constant,   // `constant` (a boolean is 0 or 1, a possession a PossessionValue)
  Feature,    // `feature`
  Predicate,  // the current value of predicates[index] (declared earlier in the IR)
  Not,        // !a
  Neg,        // -a
  And,        // a && b
  Or,         // a || b
  Add, Sub, Mul, Div,  // a op b; division by zero gives 0 (never inf or NaN)
  Lt, Le, Gt, Ge,      // a op b on numbers; with `band` > 0 a hysteretic comparison (below)
  Eq, Ne,              // a op b on numbers, booleans or possessions
  Abs,        // |a|
  Min, Max,   // of a and b
  Clamp,      // a limited to [b, c]
  If,         // a ? b : c
  MakePoint,  // point(a, b)
  Distance,   // Euclidean distance between points a and b, m
};
// clang-format on

// A hysteretic comparison (`band` > 0) remembers its last result in state slot `slot`: once
// true, `a < b` stays true until a >= b + band/2; once false, it becomes true only when
// a < b - band/2 (mirrored for >, >=). The first evaluation uses the plain comparison.
struct Node {
  Op op = Op::Constant;
  ValueType type = ValueType::Number;   // type of this node's value
  double constant = 0;                  // Constant
  Feature feature = Feature::Half;      // Feature
  std::int32_t index = -1;              // Predicate: index into Playbook::predicates
  std::int32_t a = -1, b = -1, c = -1;  // operands: indices of earlier nodes
  double band = 0;                      // Lt/Le/Gt/Ge: hysteresis band, in the operands' unit
  std::int32_t slot = -1;               // Lt/Le/Gt/Ge with band > 0: index into the state slots
};

struct Expr {
  std::vector<Node> nodes;  // never empty in a valid IR; the last node is the result
  ValueType type = ValueType::Number;
  std::int32_t state_slots = 0;  // hysteresis slots this expression needs
};

// ---------------------------------------------------------------------------------------------
// Declarations

struct Predicate {
  std::string name;
  Expr expr;              // boolean
  double hysteresis = 0;  // band given by HYSTERESIS, 0 when none (already applied to `expr`)
  double hold = 0;        // s: a change of value counts only once it has persisted this long
};

// What a robot in a role does; implemented by the simulator's behaviours (docs/language.md).
enum class Behavior : std::uint8_t {
  KeepGoal,   // stay on the own goal line between ball and goal; clear the ball in the region
  Defend,     // stand between the ball and the own goal; chase when the ball is in the region
  Guard,      // wait in front of the own goal; engage only a ball deep in the region
  Support,    // stay behind and beside the ball, ready for a loose ball; chase in the region
  Roam,       // cover the region where the ball is likeliest to come; chase in the region
  Attack,     // push forward; chase, dribble and shoot when the ball is in the region
  Intercept,  // go for the ball wherever it is in the region to gain control
  Dribble,    // with the ball: dribble towards their goal, then shoot
  Advance,    // move up towards their goal alongside the attack, without chasing
};

// Field-relative rectangle: x from -1 (our goal line) to 1 (theirs), y from -1 to 1 (the
// touchlines); the simulator scales it to the profile's field. x0 < x1, y0 < y1.
struct Region {
  double x0 = -1, y0 = -1, x1 = 1, y1 = 1;
};

struct Role {
  std::string name;
  Behavior behavior = Behavior::Roam;
  Region region;
  Expr utility;  // number, Spaan et al.'s F_m: larger is more suited
};

// A predicate or its negation, in an APPLICABLE conjunction.
struct Literal {
  std::int32_t predicate = -1;  // index into Playbook::predicates
  bool negated = false;
};

enum class RoleForm : std::uint8_t { Roles, Order };

struct Play {
  std::string name;
  double weight = 0;
  // Disjunction of conjunctions; empty means always applicable.
  std::vector<std::vector<Literal>> applicable;
  RoleForm form = RoleForm::Roles;
  std::vector<std::int32_t> order;  // Order form: the priority sequence M' (role indices)
  // roles_for_count[k-1]: the k roles (role indices, in priority order) for k assignable robots,
  // k = 1..assignable robots (TEAM minus FIXED). Filled for both forms (Order: its prefixes).
  std::vector<std::vector<std::int32_t>> roles_for_count;
  // s, DURATION: the play ends once it has run this long (outcome Timeout; under weighted
  // selection the leader then draws again). 0: no limit.
  double duration = 0;
};

struct Fixed {
  std::int32_t robot = 0;  // robot number, 1..team_size
  std::int32_t role = -1;  // index into Playbook::roles
};

struct Forbid {
  std::int32_t from = -1, to = -1;  // play indices: never switch directly from `from` to `to`
};

enum class Scheme : std::uint8_t {
  PlayBased,     // McMillen–Veloso: a leader selects plays and allocates roles
  UtilityBased,  // Spaan–Vlassis–Groen: every robot assigns roles by broadcast utilities
  Greedy,        // the baseline: attacker/defender/supporter recomputed continuously
};

// How the leader chooses among the applicable plays (SELECTION).
enum class Selection : std::uint8_t {
  Best,      // Fig. 3: the heaviest applicable play, re-selected every tick (the default)
  Weighted,  // a draw with probability proportional to weight, again whenever the play ends
};

// What can happen to the play being run, for ADAPT's weight update (OUTCOME lines). Each
// ends the play it happens to.
enum class OutcomeKind : std::uint8_t {
  GoalFor,         // we scored (the game controller's score)
  GoalAgainst,     // they scored
  TheirHalf,       // the ball crossed the centre line into their half (the leader's belief)
  PossessionWon,   // the team's possession belief became ours
  PossessionLost,  // it became theirs, from ours
  Timeout,         // the play ran its DURATION
  Predicate,       // a predicate of the playbook became true
};

struct Outcome {
  OutcomeKind kind = OutcomeKind::GoalFor;
  std::int32_t predicate = -1;  // Predicate: index into Playbook::predicates; -1 otherwise
  double reward = 0;            // signed; what the update multiplies in, scaled by the rate
};

// The weight update rule (ADAPT), after Bowling, Browning & Veloso's experts-style selection:
// on an outcome of reward r while play p runs,
//   Hedge: w_p <- w_p * exp(rate * r)
//   Exp3:  w_p <- w_p * exp(rate * r / P(p)), P(p) the probability p had when it was drawn
//   Gradient: w_q <- w_q * exp(rate * r * ([q = p] - P(q))) for every play q, P(q) its
//          probability in the draw that chose p (REINFORCE, Williams 1992, for a draw by weight;
//          nothing when p was not drawn)
// then every weight w set to clamp(w * s, min_weight, max_weight) for the one scale s that keeps
// their sum what it was before (only their ratios matter to selection).
enum class UpdateRule : std::uint8_t { Hedge, Exp3, Gradient };

// The largest number of plays an adaptive playbook may have: the leader broadcasts every
// play's weight with the play, in a fixed-size message.
inline constexpr int kMaxAdaptivePlays = 16;

struct Adaptation {
  bool enabled = false;  // ADAPT given
  UpdateRule rule = UpdateRule::Hedge;
  double rate = 0.1;  // RATE, 0 < rate <= 1
  // BOUNDS min max, 0 < min < max; every play's WEIGHT lies within them.
  double min_weight = 0.01;
  double max_weight = 100;
  std::vector<Outcome> outcomes;  // in source order, at most one per kind (per predicate)
};

// Whether `weight` lies within the BOUNDS (false for NaN): a play's WEIGHT, a broadcast's, a
// carried or a coach's weight alike.
inline bool within_bounds(const Adaptation& adaptation, double weight) {
  return weight >= adaptation.min_weight && weight <= adaptation.max_weight;
}

// The largest TEAM the language allows and the IR describes: a human football team's eleven,
// well above both leagues' four. A match fields fewer (referee::kMaxTeamSize, the formations).
inline constexpr int kMaxTeamSize = 11;

struct Playbook {
  int ir_version = kIrVersion;
  std::string source;             // file name the playbook was compiled from (no folders)
  int team_size = 4;              // TEAM: robots per team, 1..kMaxTeamSize
  std::int32_t default_play = 0;  // index into plays
  double comm_timeout = 1.0;      // s, COMM_TIMEOUT
  // LEADER (play-based scheme): 0 for `lowest`, the election with takeover; n for `LEADER n`,
  // robot n always leads and nobody takes over (McMillen & Veloso's literal scheme).
  std::int32_t fixed_leader = 0;
  Scheme scheme = Scheme::PlayBased;  // COORDINATION
  double greedy_hysteresis = 0;       // s of time-to-ball advantage a greedy switch needs
  // Play-based scheme only (the compiler refuses both under the others).
  Selection selection = Selection::Best;  // SELECTION
  Adaptation adaptation;                  // ADAPT and its OUTCOME lines
  std::vector<Fixed> fixed;               // sorted by robot
  std::vector<Forbid> forbidden;          // sorted by (from, to)
  // Every predicate and role of the prelude and the playbook (a playbook's declaration replaces
  // the prelude's of the same name), prelude first, then in source order; predicates in an order
  // where each refers only to earlier ones.
  std::vector<Predicate> predicates;
  std::vector<Role> roles;
  std::vector<Play> plays;  // in source order
};

}  // namespace huddle::ir
