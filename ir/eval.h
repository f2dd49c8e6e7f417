// The evaluator the simulator runs every tick for every agent: predicates with their hysteresis
// and HOLD state, applicability of plays, and role utilities. Cheap by construction: one forward
// loop over a tape, no recursion, no strings, no allocation once constructed, and a predicate
// whose inputs did not change since the last update is not evaluated again.
//
// Everything here trusts its playbook to be valid (load_ir, or validate() with no errors): that
// is what lets it run without bounds checks. docs/ir.md gives the exact semantics.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ir/ir.h"

namespace huddle::ir {

// A field position or vector, m: origin at the centre, our goal at negative x.
struct Point {
  double x = 0;
  double y = 0;
};

// The team features, as one robot's world model has them (the agent fills these from what it saw
// and heard, never from the true world state). Our goal is at (-field_length/2, 0), theirs at
// (+field_length/2, 0).
struct TeamFeatures {
  int half = 1;               // 1 or 2
  double time_left = 0;       // s, left in the game (both halves)
  double half_time_left = 0;  // s, left in the current half
  int our_score = 0;
  int their_score = 0;
  int our_active = 0;    // our robots on the field (not penalised, not crashed)
  int their_active = 0;  // theirs
  PossessionValue possession = PossessionValue::None;
  Point ball;               // m
  double field_length = 0;  // m, goal line to goal line
  double field_width = 0;   // m, touchline to touchline
};

// The robot whose utility for a role is being computed (its own, or a teammate's as reported).
struct RobotFeatures {
  Point position;           // m
  int number = 1;           // 1..team_size
  bool has_ball = false;    // it controls the ball
  bool holds_role = false;  // it already holds the role whose utility is computed
  double time_to_ball = 0;  // s, its estimate of its time to reach the ball
};

// Working memory for evaluate_number: one value per node of the largest expression evaluated so
// far. Keep one per thread or agent; it allocates only when an expression outgrows it.
class EvalScratch {
 public:
  EvalScratch() = default;
  // Room for the playbook's largest expression, so that evaluating it never allocates.
  explicit EvalScratch(const Playbook& playbook);

  // Room for `nodes` values; allocates only past the largest size asked for so far.
  Point* values(std::size_t nodes);

 private:
  std::vector<Point> values_;
};

class PredicateEvaluator;

// The value of a number expression (a role's utility). `robot` may be null when the expression
// reads no robot feature (they read as a default RobotFeatures then); `predicates` gives the
// current values of Predicate nodes (null: every predicate reads false). A hysteretic comparison
// is not allowed here (the loader rejects one outside a predicate). A boolean expression gives 0
// or 1. Division by zero gives 0.
double evaluate_number(const Expr& expr, const TeamFeatures& team, const RobotFeatures* robot,
                       const PredicateEvaluator* predicates, EvalScratch& scratch);

// One agent's predicates: the hysteresis slots of every predicate's expression, and the HOLD
// state. It copies the predicates' tapes at construction (the only allocation), so the playbook
// need not outlive it; the Play and Role passed to its methods must come from the same playbook.
class PredicateEvaluator {
 public:
  explicit PredicateEvaluator(const Playbook& playbook);

  // Evaluates every predicate in order, at time `now_seconds` (the match clock; it must not go
  // backwards between resets). A Predicate node reads the already-updated value of the earlier
  // predicate it names. Each value then follows its raw value through HOLD: it changes only after
  // the raw value has differed from it in every update for at least `hold` seconds (from the
  // first update that saw the difference to the current one); the first update after
  // construction or reset() adopts the raw values as they are.
  void update(const TeamFeatures& team, double now_seconds);

  // The value after HOLD (what plays and other predicates see); false before the first update.
  bool value(std::int32_t predicate) const {
    return values_[static_cast<std::size_t>(predicate)] != 0;
  }
  // The value before HOLD, from the last update.
  bool raw_value(std::int32_t predicate) const {
    return raw_[static_cast<std::size_t>(predicate)] != 0;
  }
  std::size_t predicate_count() const { return values_.size(); }

  // Whether `play` (of the same playbook) is applicable: one of its conjunctions has every literal
  // true; a play without conjunctions always is.
  bool applicable(const Play& play) const;

  // A role's utility for `robot`, reading this agent's predicate values. Never allocates.
  double utility(const Role& role, const TeamFeatures& team, const RobotFeatures& robot);

  // Forgets all state: hysteresis slots, HOLD timers, values. The next update is a first update.
  void reset();

 private:
  std::vector<Node> nodes_;                // every predicate's tape, one after the other
  std::vector<std::uint32_t> node_begin_;  // predicate i's tape: nodes_[node_begin_[i] .. [i+1])
  std::vector<std::uint32_t> slot_begin_;  // predicate i's slots: slots_[slot_begin_[i] ..)
  std::vector<double> hold_;               // s, per predicate
  std::vector<std::int8_t> slots_;         // -1 before the first evaluation, else 0 or 1
  std::vector<std::uint8_t> values_;       // after HOLD
  std::vector<std::uint8_t> raw_;          // before HOLD
  std::vector<std::uint8_t> pending_;      // raw has differed from value since pending_since_
  std::vector<double> pending_since_;      // s
  // What lets update() skip a predicate whose inputs did not change (see update()):
  std::vector<std::uint32_t> fields_read_;  // per predicate: the team fields its tape reads
  std::vector<std::uint32_t> reads_;        // the predicates each one reads, one after the other
  std::vector<std::uint32_t> read_begin_;   // predicate i's: reads_[read_begin_[i] .. [i+1])
  std::vector<std::uint8_t> changed_;       // values_[i] changed in the last update
  TeamFeatures last_team_;                  // the last update's features
  bool started_ = false;
  EvalScratch scratch_;

  friend double evaluate_number(const Expr&, const TeamFeatures&, const RobotFeatures*,
                                const PredicateEvaluator*, EvalScratch&);
};

}  // namespace huddle::ir
