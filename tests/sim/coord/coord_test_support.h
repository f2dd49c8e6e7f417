// Shared by the coordination tests: playbooks built by hand as IR (checked with ir::validate, so
// the tests need no compiler), and a team of coordinators joined by an ideal radio that delivers
// every message one tick later unless the test cuts the link.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ir/eval.h"
#include "ir/ir.h"
#include "ir/validate.h"
#include "sim/coord/coordinator.h"

namespace huddle::sim::coord::testing {

constexpr double kTick = 0.01;  // s, the simulator's step

// --- Expressions ---------------------------------------------------------------------------

class ExprBuilder {
 public:
  int feature(ir::Feature feature, ir::ValueType type = ir::ValueType::Number) {
    ir::Node node;
    node.op = ir::Op::Feature;
    node.feature = feature;
    node.type = type;
    return add(node);
  }
  int constant(double value, ir::ValueType type = ir::ValueType::Number) {
    ir::Node node;
    node.op = ir::Op::Constant;
    node.constant = value;
    node.type = type;
    return add(node);
  }
  int op(ir::Op op, ir::ValueType type, int a, int b = -1) {
    ir::Node node;
    node.op = op;
    node.type = type;
    node.a = a;
    node.b = b;
    return add(node);
  }
  ir::Expr done() {
    expr_.type = expr_.nodes.back().type;
    return std::move(expr_);
  }

 private:
  int add(const ir::Node& node) {
    expr_.nodes.push_back(node);
    return static_cast<int>(expr_.nodes.size()) - 1;
  }
  ir::Expr expr_;
};

// A number feature of the robot as its utility: `self.x`, `timeToBall`, …
inline ir::Expr utility_of(ir::Feature feature) {
  ExprBuilder b;
  b.feature(feature);
  return b.done();
}

// -feature: `-timeToBall`.
inline ir::Expr minus(ir::Feature feature) {
  ExprBuilder b;
  b.op(ir::Op::Neg, ir::ValueType::Number, b.feature(feature));
  return b.done();
}

// -distance(self, ourGoal).
inline ir::Expr minus_distance_to_our_goal() {
  ExprBuilder b;
  const int self = b.feature(ir::Feature::Self, ir::ValueType::Point);
  const int goal = b.feature(ir::Feature::OurGoal, ir::ValueType::Point);
  const int distance = b.op(ir::Op::Distance, ir::ValueType::Number, self, goal);
  b.op(ir::Op::Neg, ir::ValueType::Number, distance);
  return b.done();
}

// possession == value.
inline ir::Expr possession_is(ir::PossessionValue value) {
  ExprBuilder b;
  const int possession = b.feature(ir::Feature::Possession, ir::ValueType::Possession);
  const int constant = b.constant(static_cast<double>(value), ir::ValueType::Possession);
  b.op(ir::Op::Eq, ir::ValueType::Boolean, possession, constant);
  return b.done();
}

// ourScore >= 1: a switch a test flips through TeamFeatures::our_score.
inline ir::Expr scored() {
  ExprBuilder b;
  const int score = b.feature(ir::Feature::OurScore);
  const int one = b.constant(1);
  b.op(ir::Op::Ge, ir::ValueType::Boolean, score, one);
  return b.done();
}

// --- Playbooks -----------------------------------------------------------------------------

class PlaybookBuilder {
 public:
  PlaybookBuilder(int team_size, ir::Scheme scheme) {
    playbook_.team_size = team_size;
    playbook_.scheme = scheme;
    playbook_.source = "test.play";
  }

  PlaybookBuilder& predicate(const std::string& name, ir::Expr expr) {
    playbook_.predicates.push_back({name, std::move(expr), 0, 0});
    return *this;
  }
  PlaybookBuilder& role(const std::string& name, ir::Expr utility,
                        ir::Behavior behavior = ir::Behavior::Roam) {
    ir::Role role;
    role.name = name;
    role.behavior = behavior;
    role.utility = std::move(utility);
    playbook_.roles.push_back(std::move(role));
    return *this;
  }
  // `applicable`: one conjunction per entry, each of predicate names ("!p" negates).
  PlaybookBuilder& play_roles(const std::string& name, double weight,
                              const std::vector<std::vector<std::string>>& applicable,
                              const std::vector<std::vector<std::string>>& roles_for_count) {
    ir::Play play = new_play(name, weight, applicable);
    play.form = ir::RoleForm::Roles;
    for (const auto& row : roles_for_count) play.roles_for_count.push_back(role_indices(row));
    playbook_.plays.push_back(std::move(play));
    return *this;
  }
  // ORDER: roles_for_count are the prefixes for k = 1..assignable robots.
  PlaybookBuilder& play_order(const std::string& name, double weight,
                              const std::vector<std::vector<std::string>>& applicable,
                              const std::vector<std::string>& order) {
    ir::Play play = new_play(name, weight, applicable);
    play.form = ir::RoleForm::Order;
    play.order = role_indices(order);
    const int assignable = playbook_.team_size - static_cast<int>(fixed_count_);
    for (int k = 1; k <= assignable; ++k) {
      play.roles_for_count.emplace_back(play.order.begin(), play.order.begin() + k);
    }
    playbook_.plays.push_back(std::move(play));
    return *this;
  }
  // Declare before the plays, so that ORDER prefixes know the assignable robots.
  PlaybookBuilder& fixed(int robot, const std::string& role) {
    playbook_.fixed.push_back({robot, role_index(role)});
    ++fixed_count_;
    return *this;
  }
  PlaybookBuilder& forbid(const std::string& from, const std::string& to) {
    playbook_.forbidden.push_back({play_index(from), play_index(to)});
    return *this;
  }
  PlaybookBuilder& default_play(const std::string& name) {
    playbook_.default_play = play_index(name);
    return *this;
  }
  PlaybookBuilder& comm_timeout(double seconds) {
    playbook_.comm_timeout = seconds;
    return *this;
  }
  PlaybookBuilder& greedy_hysteresis(double seconds) {
    playbook_.greedy_hysteresis = seconds;
    return *this;
  }

  // The playbook; throws when it fails ir::validate (a bug in the test).
  ir::Playbook build() const {
    const auto errors = ir::validate(playbook_);
    if (!errors.empty())
      throw std::logic_error("test playbook invalid: " + errors.front().to_string());
    return playbook_;
  }

  std::int32_t role_index(const std::string& name) const {
    for (std::size_t r = 0; r < playbook_.roles.size(); ++r) {
      if (playbook_.roles[r].name == name) return static_cast<std::int32_t>(r);
    }
    throw std::logic_error("no role " + name);
  }
  std::int32_t play_index(const std::string& name) const {
    for (std::size_t p = 0; p < playbook_.plays.size(); ++p) {
      if (playbook_.plays[p].name == name) return static_cast<std::int32_t>(p);
    }
    throw std::logic_error("no play " + name);
  }

 private:
  std::int32_t predicate_index(const std::string& name) const {
    for (std::size_t p = 0; p < playbook_.predicates.size(); ++p) {
      if (playbook_.predicates[p].name == name) return static_cast<std::int32_t>(p);
    }
    throw std::logic_error("no predicate " + name);
  }
  std::vector<std::int32_t> role_indices(const std::vector<std::string>& names) const {
    std::vector<std::int32_t> indices;
    for (const auto& name : names) indices.push_back(role_index(name));
    return indices;
  }
  ir::Play new_play(const std::string& name, double weight,
                    const std::vector<std::vector<std::string>>& applicable) const {
    ir::Play play;
    play.name = name;
    play.weight = weight;
    for (const auto& conjunction : applicable) {
      std::vector<ir::Literal> literals;
      for (const auto& literal : conjunction) {
        const bool negated = !literal.empty() && literal[0] == '!';
        literals.push_back({predicate_index(negated ? literal.substr(1) : literal), negated});
      }
      play.applicable.push_back(std::move(literals));
    }
    return play;
  }

  ir::Playbook playbook_;
  std::size_t fixed_count_ = 0;
};

// Clockwork Orange (Spaan et al. Table 1, plays/clockwork_orange_200{1,2}.play): TEAM 4,
// COORDINATION utility, FIXED 1 Goalkeeper, the strategy by ball possession, Intercept the
// default; `german_open_2002` adds FORBID Defend -> Intercept. Utilities as in the prelude,
// without the holds-role bonus so that tests can reason about exact numbers.
inline ir::Playbook clockwork_orange(bool german_open_2002) {
  PlaybookBuilder b(4, ir::Scheme::UtilityBased);
  b.predicate("possessionOurs", possession_is(ir::PossessionValue::Ours))
      .predicate("possessionTheirs", possession_is(ir::PossessionValue::Theirs))
      .role("Goalkeeper", minus_distance_to_our_goal(), ir::Behavior::KeepGoal)
      .role("PassiveDefend", minus_distance_to_our_goal(), ir::Behavior::Guard)
      .role("ActiveDefend", minus(ir::Feature::TimeToBall), ir::Behavior::Defend)
      .role("InterceptBall", minus(ir::Feature::TimeToBall), ir::Behavior::Intercept)
      .role("AttackWithBall", minus(ir::Feature::TimeToBall), ir::Behavior::Dribble)
      .role("AttackWithoutBall", utility_of(ir::Feature::SelfX), ir::Behavior::Advance)
      .fixed(1, "Goalkeeper")
      .play_order("Attack", 3, {{"possessionOurs"}},
                  {"AttackWithBall", "PassiveDefend", "AttackWithoutBall"})
      .play_order("Defend", 2, {{"possessionTheirs"}},
                  {"ActiveDefend", "PassiveDefend", "ActiveDefend"})
      .play_order("Intercept", 1, {}, {"InterceptBall", "PassiveDefend", "InterceptBall"})
      .default_play("Intercept");
  if (german_open_2002) b.forbid("Defend", "Intercept");
  return b.build();
}

// A four-robot play-based playbook in the spirit of plays/cmpack_legged.play: Balanced is the
// default (weight 1); Pressure (weight 2) applies once we have scored (`scored`), and shares the
// Goalkeeper, Midfielder and Striker with Balanced. Utilities: Goalkeeper and Defender prefer the
// robot nearest our goal, Striker the one furthest up (self.x), Midfielder and Independent the
// fastest to the ball.
inline ir::Playbook legged(ir::Scheme scheme = ir::Scheme::PlayBased) {
  PlaybookBuilder b(4, scheme);
  b.predicate("scored", scored())
      .role("Goalkeeper", minus_distance_to_our_goal(), ir::Behavior::KeepGoal)
      .role("Defender", minus_distance_to_our_goal(), ir::Behavior::Defend)
      .role("Midfielder", minus(ir::Feature::TimeToBall), ir::Behavior::Support)
      .role("Striker", utility_of(ir::Feature::SelfX), ir::Behavior::Attack)
      .role("Independent", minus(ir::Feature::TimeToBall), ir::Behavior::Roam)
      .play_roles("Balanced", 1, {},
                  {{"Independent"},
                   {"Goalkeeper", "Independent"},
                   {"Goalkeeper", "Defender", "Striker"},
                   {"Goalkeeper", "Defender", "Midfielder", "Striker"}})
      .play_roles("Pressure", 2, {{"scored"}},
                  {{"Striker"},
                   {"Goalkeeper", "Striker"},
                   {"Goalkeeper", "Midfielder", "Striker"},
                   {"Goalkeeper", "Midfielder", "Striker", "Independent"}})
      .default_play("Balanced");
  return b.build();
}

// plays/greedy_baseline.play: FIXED 1 Goalkeeper, one play, the prelude's greedy roles, the
// Attacker kept within `hysteresis` seconds to the ball.
inline ir::Playbook greedy_baseline(double hysteresis) {
  PlaybookBuilder b(4, ir::Scheme::Greedy);
  b.role("Goalkeeper", minus_distance_to_our_goal(), ir::Behavior::KeepGoal)
      .role("Attacker", minus(ir::Feature::TimeToBall), ir::Behavior::Attack)
      .role("Defender", minus_distance_to_our_goal(), ir::Behavior::Defend)
      .role("Supporter", minus(ir::Feature::TimeToBall), ir::Behavior::Support)
      .fixed(1, "Goalkeeper")
      .play_order("Greedy", 1, {}, {"Attacker", "Defender", "Supporter"})
      .default_play("Greedy")
      .greedy_hysteresis(hysteresis);
  return b.build();
}

// --- A team on an ideal radio --------------------------------------------------------------

// One step's output, copied out of the coordinator (whose spans last only until its next step).
struct Snapshot {
  std::int32_t play = -1;
  std::int32_t role = -1;
  bool fallback = false;
  int leader = -1;
  std::optional<PlayBroadcast> broadcast;
  std::vector<double> utilities;
  std::vector<CoordinationEvent> events;

  bool has(EventKind kind) const {
    for (const auto& event : events) {
      if (event.kind == kind) return true;
    }
    return false;
  }
};

// Robots 1..team_size, each with its own coordinator, evaluator and belief. Every tick each robot
// steps on what reached it, then sends one message (its features, its reported utilities, and its
// broadcast when it has one) that every teammate on an open link receives at the next tick, 10 ms
// later. Robots off the field keep their radio, as penalised robots do; whether they count is the
// coordinator's business (they are not in `active`).
class TeamHarness {
 public:
  explicit TeamHarness(const ir::Playbook& playbook, const CoordinatorOptions& options = {})
      : playbook_(playbook), size_(playbook.team_size) {
    for (int r = 1; r <= size_; ++r) {
      Robot robot;
      robot.coordinator = Coordinator::make(playbook_, r, options);
      robot.evaluator = std::make_unique<ir::PredicateEvaluator>(playbook_);
      robot.features.number = r;
      robot.features.position = {-2.5 + r, 0};
      robot.features.time_to_ball = r;
      robot.belief.field_length = 6;
      robot.belief.field_width = 4;
      robot.belief.our_active = size_;
      robot.belief.their_active = size_;
      robots_.push_back(std::move(robot));
      active_.push_back(r);
    }
    for (auto& row : link_) row.fill(true);
  }

  int size() const { return size_; }
  double now() const { return now_; }
  const ir::Playbook& playbook() const { return playbook_; }
  Coordinator& coordinator(int r) { return *robot(r).coordinator; }
  ir::RobotFeatures& features(int r) { return robot(r).features; }
  ir::TeamFeatures& belief(int r) { return robot(r).belief; }
  const Snapshot& out(int r) const { return robots_[static_cast<std::size_t>(r - 1)].out; }

  // Every robot's belief at once.
  template <class Change>
  void change_beliefs(Change change) {
    for (auto& r : robots_) change(r.belief);
  }

  void set_active(std::vector<int> active) { active_ = std::move(active); }
  const std::vector<int>& active() const { return active_; }
  void set_link(int from, int to, bool up) {
    link_[static_cast<std::size_t>(from)][static_cast<std::size_t>(to)] = up;
  }
  // Cuts (or restores) every link to and from robot `r`.
  void isolate(int r, bool isolated = true) {
    for (int other = 1; other <= size_; ++other) {
      set_link(r, other, !isolated);
      set_link(other, r, !isolated);
    }
  }
  void set_all_links(bool up) {
    for (auto& row : link_) row.fill(up);
  }

  void tick() {
    for (int r = 1; r <= size_; ++r) step(r);
    // Send: every message reaches every teammate on an open link at the next tick.
    for (int from = 1; from <= size_; ++from) {
      const Message& message = robot(from).outgoing;
      for (int to = 1; to <= size_; ++to) {
        if (to != from && link_[static_cast<std::size_t>(from)][static_cast<std::size_t>(to)]) {
          robot(to).next_inbox.push_back(message);
        }
      }
    }
    for (auto& r : robots_) {
      r.inbox.swap(r.next_inbox);
      r.next_inbox.clear();
    }
    now_ += kTick;
  }

  // Ticks for `seconds` (rounded to whole ticks).
  void run(double seconds) {
    const int ticks = static_cast<int>(seconds / kTick + 0.5);
    for (int i = 0; i < ticks; ++i) tick();
  }

  // The role of every robot (index r-1) at the last tick.
  std::vector<std::int32_t> roles() const {
    std::vector<std::int32_t> roles;
    for (const auto& r : robots_) roles.push_back(r.out.role);
    return roles;
  }

 private:
  struct Message {
    int sender = 0;
    ir::RobotFeatures features;
    std::vector<double> utilities;
    std::optional<PlayBroadcast> broadcast;
  };
  struct Heard {
    bool ever = false;
    double at = 0;
    ir::RobotFeatures features;
    std::vector<double> utilities;
  };
  struct Robot {
    std::unique_ptr<Coordinator> coordinator;
    std::unique_ptr<ir::PredicateEvaluator> evaluator;
    ir::RobotFeatures features;
    ir::TeamFeatures belief;
    std::vector<Message> inbox, next_inbox;
    std::array<Heard, kMaxRobots + 1> heard{};
    Message outgoing;
    Snapshot out;
  };

  Robot& robot(int r) { return robots_.at(static_cast<std::size_t>(r - 1)); }

  void step(int r) {
    Robot& self = robot(r);
    std::vector<PlayBroadcast> broadcasts;
    for (const Message& message : self.inbox) {
      Heard& heard = self.heard[static_cast<std::size_t>(message.sender)];
      heard.ever = true;
      heard.at = now_;
      heard.features = message.features;
      heard.utilities = message.utilities;
      if (message.broadcast) broadcasts.push_back(*message.broadcast);
    }
    std::vector<TeammateView> views;
    for (int other = 1; other <= size_; ++other) {
      const Heard& heard = self.heard[static_cast<std::size_t>(other)];
      if (other == r || !heard.ever) continue;
      views.push_back({other, heard.at, heard.features, heard.utilities});
    }
    self.evaluator->update(self.belief, now_);
    CoordinationInput input;
    input.now = now_;
    input.active = active_;
    input.team = self.belief;
    input.self = self.features;
    input.teammates = views;
    input.broadcasts = broadcasts;
    const CoordinationOutput output = self.coordinator->step(input, *self.evaluator);
    self.out.play = output.play;
    self.out.role = output.role;
    self.out.fallback = output.fallback;
    self.out.leader = output.leader;
    self.out.broadcast = output.broadcast;
    self.out.utilities.assign(output.utilities.begin(), output.utilities.end());
    self.out.events.assign(output.events.begin(), output.events.end());
    self.outgoing = Message{r, self.features, self.out.utilities, output.broadcast};
  }

  ir::Playbook playbook_;
  int size_;
  double now_ = 0;
  std::vector<Robot> robots_;
  std::vector<int> active_;
  std::array<std::array<bool, kMaxRobots + 1>, kMaxRobots + 1> link_{};
};

}  // namespace huddle::sim::coord::testing
