#include "sim/physics/physics_world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sim/physics/internal/box2d_bodies.h"

namespace huddle::sim::physics {

namespace {

using internal::FixtureKind;

// m, surface gap at which a dribbled ball is held: one Box2D linear slop, so robot and ball do not
// touch (no contact churn) yet look attached.
constexpr double kHoldGap = 0.005;
// Fraction of the distance to the hold point a dribbled ball covers per step: it settles in a few
// steps instead of jumping there.
constexpr double kHoldGain = 0.5;
// rad, a body's angle is folded back into (-pi, pi] beyond this, so float precision stays
// millimetric after hours of spinning.
constexpr double kAngleFoldLimit = 64.0;

double wrap_angle(double a) {
  // remainder is exact, and the identity for |a| < pi: skip the call there (bit for bit the same).
  if (std::abs(a) < std::numbers::pi) return a;
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

b2Vec2 to_b2(const Eigen::Vector2d& v) {
  return b2Vec2(static_cast<float>(v.x()), static_cast<float>(v.y()));
}

Eigen::Vector2d from_b2(const b2Vec2& v) { return Eigen::Vector2d(v.x, v.y); }

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

Eigen::Vector2d finite_or_zero(const Eigen::Vector2d& v) {
  return Eigen::Vector2d(finite_or_zero(v.x()), finite_or_zero(v.y()));
}

// v limited to length `limit`.
Eigen::Vector2d clamp_length(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit && n > 0 ? Eigen::Vector2d(v * (limit / n)) : v;
}

MotionCommand sanitised(const MotionCommand& c) {
  MotionCommand out = c;
  out.velocity = finite_or_zero(c.velocity);
  out.turn_rate = finite_or_zero(c.turn_rate);
  if (out.heading && !std::isfinite(*out.heading)) out.heading.reset();
  out.kick_direction = finite_or_zero(c.kick_direction);
  out.kick_speed = finite_or_zero(c.kick_speed);
  return out;
}

struct Robot {
  RobotId id;
  b2Body* body = nullptr;  // nullptr: not added
  const RobotSpec* spec = nullptr;
  MotionCommand command;
  bool active = false;
  bool dribbling = false;
  std::int64_t kicked_at_step = -1;  // the step of its last kick (-1: none yet)
};

}  // namespace

struct PhysicsWorld::Impl final : b2ContactListener {
  Impl(const Profile& p, BodyObserver* o) : profile(p), world(b2Vec2(0.0f, 0.0f)), observer(o) {
    if (profile.team_size < 1) throw std::invalid_argument("profile team_size must be at least 1");
    if (!(profile.step_seconds > 0)) throw std::invalid_argument("profile step must be positive");
    if (!(profile.field.margin > profile.field.goal_depth)) {
      throw std::invalid_argument("field margin must exceed the goal depth");
    }
    internal::configure_world(world);
    world.SetContactListener(this);
    internal::build_field(world, profile.field);
    ball = internal::make_ball(world, profile.ball, b2Vec2(0.0f, 0.0f));
    robots.resize(static_cast<std::size_t>(2 * profile.team_size));
    pending.reserve(64);
    polled.reserve(64);
    ids.reserve(robots.size());
  }

  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // The b2World (a member) destroys its bodies; the listener pointer it holds dies with it.
  ~Impl() override = default;

  std::size_t index_of(RobotId id) const {
    if ((id.team != kHome && id.team != kAway) || id.number < 1 || id.number > profile.team_size) {
      throw std::invalid_argument("no robot (" + std::to_string(id.team) + ", " +
                                  std::to_string(id.number) + ") in this profile");
    }
    return static_cast<std::size_t>(id.team * profile.team_size + id.number - 1);
  }

  // The dense index of a robot that was added; std::out_of_range otherwise.
  std::size_t added_index(RobotId id) const {
    const std::size_t index = index_of(id);
    if (robots[index].body == nullptr) {
      throw std::out_of_range("robot (" + std::to_string(id.team) + ", " +
                              std::to_string(id.number) + ") was never added");
    }
    return index;
  }
  Robot& robot(RobotId id) { return robots[added_index(id)]; }
  const Robot& robot(RobotId id) const { return robots[added_index(id)]; }

  RobotState state_of(const Robot& r) const {
    RobotState s;
    s.id = r.id;
    s.pose.position = from_b2(r.body->GetPosition());
    s.pose.heading = wrap_angle(r.body->GetAngle());
    s.active = r.active;
    s.dribbling = r.dribbling;
    if (r.active) {
      s.velocity = from_b2(r.body->GetLinearVelocity());
      s.turn_rate = r.body->GetAngularVelocity();
    }
    return s;
  }

  void emit(PhysicsEvent e) {
    e.time = event_time;
    pending.push_back(e);
  }

  void PreSolve(b2Contact* contact, const b2Manifold* /*old_manifold*/) override {
    internal::set_contact_materials(contact);
  }

  // Box2D reports a contact that begins during Step; we only record it.
  void BeginContact(b2Contact* contact) override {
    const std::uintptr_t a = contact->GetFixtureA()->GetUserData().pointer;
    const std::uintptr_t b = contact->GetFixtureB()->GetUserData().pointer;
    std::uintptr_t other = 0;
    if (internal::fixture_kind(a) == FixtureKind::Ball) {
      other = b;
    } else if (internal::fixture_kind(b) == FixtureKind::Ball) {
      other = a;
    } else {
      return;
    }
    const std::uint32_t payload = internal::fixture_payload(other);
    switch (internal::fixture_kind(other)) {
      case FixtureKind::Post: {
        PhysicsEvent e;
        e.kind = PhysicsEventKind::BallHitPost;
        e.goal_team = static_cast<int>(payload / 2);
        e.point =
            from_b2(internal::post_centre(profile.field, e.goal_team, payload % 2 == 0 ? -1 : 1));
        emit(e);
        break;
      }
      case FixtureKind::Robot: {
        PhysicsEvent e;
        e.kind = PhysicsEventKind::BallTouched;
        e.robot = robots[payload].id;
        emit(e);
        break;
      }
      default:
        break;
    }
  }

  // What robot `r` could do with the ball this step: kick it (1), hold it (2), neither (0).
  enum BallAction { kNoAction = 0, kKick = 1, kHold = 2 };
  BallAction ball_action(const Robot& r, const Eigen::Vector2d& ball_pos, double& gap) const {
    const RobotSpec& spec = *r.spec;
    const Eigen::Vector2d pos = from_b2(r.body->GetPosition());
    const Eigen::Vector2d to_ball = ball_pos - pos;
    const double distance = to_ball.norm();
    gap = distance - spec.radius - profile.ball.radius;
    // Out of reach for either action: most robots, most steps; spares the trigonometry.
    if (gap > spec.kick_reach && gap > spec.dribble_distance) return kNoAction;
    const double heading = r.body->GetAngle();
    const Eigen::Vector2d facing(std::cos(heading), std::sin(heading));
    const bool in_front =
        distance > 0 && to_ball.dot(facing) >= distance * std::cos(spec.kick_half_angle);
    if (!in_front) return kNoAction;
    const MotionCommand& cmd = r.command;
    const double since_kick = static_cast<double>(steps - r.kicked_at_step) * profile.step_seconds;
    const bool recovered = r.kicked_at_step < 0 || since_kick >= spec.kick_recovery;
    if (cmd.kick && recovered && gap <= spec.kick_reach && cmd.kick_direction.norm() > 0 &&
        cmd.kick_direction.dot(to_ball) > 0) {
      return kKick;
    }
    // A robot already holding the ball keeps it; one taking hold needs it to come slowly enough.
    if (cmd.dribble && gap <= spec.dribble_distance) {
      const Eigen::Vector2d relative =
          from_b2(ball->GetLinearVelocity()) - from_b2(r.body->GetLinearVelocity());
      if (r.dribbling || relative.norm() <= spec.trap_speed()) return kHold;
    }
    return kNoAction;
  }

  // The one robot that acts on the ball this step, or robots.size(): of those that could kick or
  // hold it, the nearest. An exact tie goes to the lower index on even steps and the higher on
  // odd ones, so neither team wins ties by the order robots are stored in.
  std::size_t ball_controller(const Eigen::Vector2d& ball_pos) const {
    std::size_t best = robots.size();
    double best_gap = 0;
    const bool later_wins_ties = steps % 2 == 1;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      const Robot& r = robots[i];
      if (r.body == nullptr || !r.active) continue;
      double gap = 0;
      if (ball_action(r, ball_pos, gap) == kNoAction) continue;
      if (best == robots.size() || gap < best_gap || (gap == best_gap && later_wins_ties)) {
        best = i;
        best_gap = gap;
      }
    }
    return best;
  }

  // One robot's drive for the coming step. The ball controller may kick or hold the ball: then
  // `ball_velocity` is set and `ball_driven` becomes true.
  void drive(Robot& r, bool controls_ball, const Eigen::Vector2d& ball_pos,
             Eigen::Vector2d& ball_velocity, bool& ball_driven) {
    const RobotSpec& spec = *r.spec;
    const double dt = profile.step_seconds;
    const Eigen::Vector2d pos = from_b2(r.body->GetPosition());
    const double heading = r.body->GetAngle();
    MotionCommand& cmd = r.command;
    double gap = 0;
    const BallAction action = controls_ball ? ball_action(r, ball_pos, gap) : kNoAction;

    const bool kicked = action == kKick;
    if (kicked) {
      const double speed = std::clamp(cmd.kick_speed, 0.0, spec.kick_speed);
      ball_velocity = cmd.kick_direction * (speed / cmd.kick_direction.norm());
      ball_driven = true;
      cmd.kick = false;
      r.kicked_at_step = steps;
      PhysicsEvent e;
      e.kind = PhysicsEventKind::BallKicked;
      e.robot = r.id;
      emit(e);
    }

    const bool holding = action == kHold;
    const double speed_cap =
        holding ? std::min(spec.dribble_speed, spec.max_speed) : spec.max_speed;

    double turn = cmd.heading ? wrap_angle(*cmd.heading - heading) / dt : cmd.turn_rate;
    turn = std::clamp(turn, -spec.max_turn_rate, spec.max_turn_rate);

    const Eigen::Vector2d current = from_b2(r.body->GetLinearVelocity());
    const Eigen::Vector2d desired = clamp_length(cmd.velocity, speed_cap);
    const Eigen::Vector2d change = clamp_length(desired - current, spec.max_acceleration * dt);
    const Eigen::Vector2d velocity = current + change;
    r.body->SetLinearVelocity(to_b2(velocity));
    r.body->SetAngularVelocity(static_cast<float>(turn));

    if (holding) {
      if (!r.dribbling) {  // taking control is a touch, though the bodies never meet
        PhysicsEvent e;
        e.kind = PhysicsEventKind::BallTouched;
        e.robot = r.id;
        emit(e);
      }
      const double next_heading = heading + turn * dt;
      const Eigen::Vector2d hold = pos + velocity * dt +
                                   Eigen::Vector2d(std::cos(next_heading), std::sin(next_heading)) *
                                       (spec.radius + profile.ball.radius + kHoldGap);
      const Eigen::Vector2d catch_up =
          clamp_length((hold - ball_pos) * (kHoldGain / dt) - velocity, 2.0 * spec.dribble_speed);
      ball_velocity = velocity + catch_up;
      ball_driven = true;
    }
    r.dribbling = holding;
  }

  // After a step: did the whole ball cross a line since `before`?
  void detect_crossing(const Eigen::Vector2d& before, const Eigen::Vector2d& after) {
    const FieldSpec& f = profile.field;
    const double r = profile.ball.radius;
    if (ball_over_line) {
      if (std::abs(after.x()) <= 0.5 * f.length && std::abs(after.y()) <= 0.5 * f.width) {
        ball_over_line = false;  // back in by itself (bounced out of a goal, off a wall)
      }
      return;
    }
    const double hx = 0.5 * f.length + r;
    const double hy = 0.5 * f.width + r;
    const bool over_goal_line = std::abs(after.x()) > hx;
    const bool over_touchline = std::abs(after.y()) > hy;
    if (!over_goal_line && !over_touchline) return;

    // Fraction of the step's path at which each threshold was passed.
    auto fraction = [](double from, double to, double threshold) {
      const double d = to - from;
      return d == 0 ? 0.0 : std::clamp((threshold - from) / d, 0.0, 1.0);
    };
    const double sx = after.x() < 0 ? -1.0 : 1.0;
    const double sy = after.y() < 0 ? -1.0 : 1.0;
    const double tx = over_goal_line ? fraction(before.x(), after.x(), sx * hx) : 2.0;
    const double ty = over_touchline ? fraction(before.y(), after.y(), sy * hy) : 2.0;

    PhysicsEvent e;
    if (tx <= ty) {
      const double y = before.y() + tx * (after.y() - before.y());
      e.goal_team = sx < 0 ? kHome : kAway;
      e.point = Eigen::Vector2d(sx * 0.5 * f.length, y);
      if (std::abs(y) < 0.5 * f.goal_width + f.post_radius) {
        e.kind = PhysicsEventKind::BallInGoal;
      } else {
        e.kind = PhysicsEventKind::BallOut;
        e.line = BoundaryLine::GoalLine;
      }
    } else {
      const double x = before.x() + ty * (after.x() - before.x());
      e.kind = PhysicsEventKind::BallOut;
      e.line = BoundaryLine::Touchline;
      e.point = Eigen::Vector2d(x, sy * 0.5 * f.width);
    }
    emit(e);
    ball_over_line = true;
  }

  // --- the observer (body_observer.h); every helper is called only with one -----------------

  static std::uint8_t op_body(std::size_t robot_index) {
    return static_cast<std::uint8_t>(robot_index);
  }
  void observe_moved(std::uint8_t body, const b2Body* b) {
    observer->moved(body, b->GetPosition().x, b->GetPosition().y, b->GetAngle());
  }
  // Every body's velocity: the robots made, in order, then the ball.
  std::span<const BodyObserver::Motion> motions() {
    const auto motion = [](std::uint8_t body, const b2Body* b) {
      return BodyObserver::Motion{body, b->GetLinearVelocity().x, b->GetLinearVelocity().y,
                                  b->GetAngularVelocity()};
    };
    motion_scratch.clear();
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (robots[i].body != nullptr) motion_scratch.push_back(motion(op_body(i), robots[i].body));
    }
    motion_scratch.push_back(motion(BodyObserver::kBall, ball));
    return motion_scratch;
  }
  void observe_stepped() {
    check_bodies.clear();
    for (const Robot& r : robots) check_bodies.push_back(r.body);
    observer->stepped(internal::body_state_hash(ball, check_bodies),
                      internal::touching_contacts(world), motions());
  }

  void step() {
    const double dt = profile.step_seconds;
    event_time = static_cast<double>(steps + 1) * dt;
    const Eigen::Vector2d ball_before = from_b2(ball->GetPosition());
    Eigen::Vector2d ball_velocity = from_b2(ball->GetLinearVelocity());
    bool ball_driven = false;
    const std::size_t controller = ball_controller(ball_before);
    for (std::size_t i = 0; i < robots.size(); ++i) {
      Robot& r = robots[i];
      if (r.body != nullptr && r.active) {
        drive(r, i == controller, ball_before, ball_velocity, ball_driven);
      }
    }
    if (!ball_driven) {
      // Rolling friction: a constant deceleration that brings the ball exactly to rest (Box2D's
      // damping alone only ever halves its speed).
      const double speed = ball_velocity.norm();
      const double slow = profile.ball.rolling_deceleration * dt;
      ball_velocity = speed <= slow ? Eigen::Vector2d::Zero()
                                    : Eigen::Vector2d(ball_velocity * ((speed - slow) / speed));
    }
    ball->SetLinearVelocity(to_b2(ball_velocity));

    if (observer != nullptr) observer->stepping(motions());
    world.Step(static_cast<float>(dt), profile.velocity_iterations, profile.position_iterations);
    ++steps;

    for (std::size_t i = 0; i < robots.size(); ++i) {
      b2Body* body = robots[i].body;
      if (body == nullptr) continue;
      const double a = body->GetAngle();
      if (std::abs(a) > kAngleFoldLimit) {
        body->SetTransform(body->GetPosition(), static_cast<float>(wrap_angle(a)));
        if (observer != nullptr) observe_moved(op_body(i), body);
      }
    }
    if (observer != nullptr) observe_stepped();
    detect_crossing(ball_before, from_b2(ball->GetPosition()));
  }

  Profile profile;
  b2World world;
  b2Body* ball = nullptr;
  std::vector<Robot> robots;  // dense: team * team_size + number - 1
  std::vector<RobotId> ids;   // the robots added, sorted
  std::vector<PhysicsEvent> pending;
  std::vector<PhysicsEvent> polled;
  std::int64_t steps = 0;
  double event_time = 0;
  // The ball is wholly over a line and that was reported; no new crossing until it is back in.
  bool ball_over_line = false;
  BodyObserver* observer = nullptr;                  // not owned; null: nobody watches
  std::vector<BodyObserver::Motion> motion_scratch;  // observed: motions()'
  std::vector<const b2Body*> check_bodies;           // observed: scratch for the state hash
};

PhysicsWorld::PhysicsWorld(const Profile& profile, BodyObserver* observer)
    : impl_(std::make_unique<Impl>(profile, observer)) {}
PhysicsWorld::~PhysicsWorld() = default;
PhysicsWorld::PhysicsWorld(PhysicsWorld&&) noexcept = default;
PhysicsWorld& PhysicsWorld::operator=(PhysicsWorld&&) noexcept = default;

const Profile& PhysicsWorld::profile() const { return impl_->profile; }

void PhysicsWorld::add_robot(RobotId id, const Pose& pose) {
  Impl& m = *impl_;
  const std::size_t index = m.index_of(id);
  Robot& r = m.robots[index];
  if (r.body != nullptr) {
    throw std::invalid_argument("robot (" + std::to_string(id.team) + ", " +
                                std::to_string(id.number) + ") added twice");
  }
  r.id = id;
  r.spec = &robot_spec(m.profile, id.number);
  r.body = internal::make_robot(
      m.world, *r.spec, to_b2(pose.position), static_cast<float>(wrap_angle(pose.heading)),
      internal::fixture_tag(FixtureKind::Robot, static_cast<std::uint32_t>(index)));
  r.active = true;
  m.ids.insert(std::upper_bound(m.ids.begin(), m.ids.end(), id), id);
  if (m.observer != nullptr) {
    m.observer->robot_added(Impl::op_body(index), r.body->GetPosition().x, r.body->GetPosition().y,
                            r.body->GetAngle());
  }
}

bool PhysicsWorld::has_robot(RobotId id) const {
  if ((id.team != kHome && id.team != kAway) || id.number < 1 ||
      id.number > impl_->profile.team_size) {
    return false;
  }
  return impl_->robots[impl_->index_of(id)].body != nullptr;
}

std::span<const RobotId> PhysicsWorld::robots() const { return impl_->ids; }

void PhysicsWorld::set_command(RobotId id, const MotionCommand& command) {
  Robot& r = impl_->robot(id);
  if (r.active) r.command = sanitised(command);
}

void PhysicsWorld::step() { impl_->step(); }

RobotState PhysicsWorld::robot_state(RobotId id) const { return impl_->state_of(impl_->robot(id)); }

Eigen::Vector2d PhysicsWorld::robot_position(RobotId id) const {
  return from_b2(impl_->robot(id).body->GetPosition());
}

BallState PhysicsWorld::ball_state() const {
  return BallState{from_b2(impl_->ball->GetPosition()), from_b2(impl_->ball->GetLinearVelocity())};
}

void PhysicsWorld::snapshot(WorldSnapshot& out) const {
  const Impl& m = *impl_;
  out.time = time();
  out.ball = ball_state();
  out.robots.resize(m.ids.size());
  for (std::size_t i = 0; i < m.ids.size(); ++i) out.robots[i] = m.state_of(m.robot(m.ids[i]));
}

WorldSnapshot PhysicsWorld::snapshot() const {
  WorldSnapshot out;
  snapshot(out);
  return out;
}

void PhysicsWorld::place_ball(const Eigen::Vector2d& position, const Eigen::Vector2d& velocity) {
  Impl& m = *impl_;
  m.ball->SetTransform(to_b2(finite_or_zero(position)), 0.0f);
  if (m.observer != nullptr) m.observe_moved(BodyObserver::kBall, m.ball);
  m.ball->SetLinearVelocity(to_b2(finite_or_zero(velocity)));
  m.ball->SetAngularVelocity(0.0f);
  m.ball_over_line = false;
  for (Robot& r : m.robots) r.dribbling = false;
}

void PhysicsWorld::place_robot(RobotId id, const Pose& pose) {
  Impl& m = *impl_;
  const std::size_t index = m.added_index(id);
  Robot& r = m.robots[index];
  r.body->SetTransform(to_b2(finite_or_zero(pose.position)),
                       static_cast<float>(wrap_angle(finite_or_zero(pose.heading))));
  if (m.observer != nullptr) m.observe_moved(Impl::op_body(index), r.body);
  r.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  r.body->SetAngularVelocity(0.0f);
  r.dribbling = false;
}

void PhysicsWorld::set_robot_active(RobotId id, bool active) {
  Impl& m = *impl_;
  const std::size_t index = m.added_index(id);
  Robot& r = m.robots[index];
  if (r.active == active) return;
  r.active = active;
  r.command = MotionCommand{};
  r.dribbling = false;
  r.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
  r.body->SetAngularVelocity(0.0f);
  r.body->SetEnabled(active);
  if (m.observer != nullptr) m.observer->robot_active(Impl::op_body(index), active);
}

double PhysicsWorld::time() const {
  return static_cast<double>(impl_->steps) * impl_->profile.step_seconds;
}

std::int64_t PhysicsWorld::steps() const { return impl_->steps; }

const std::vector<PhysicsEvent>& PhysicsWorld::poll_events() {
  Impl& m = *impl_;
  m.polled.swap(m.pending);
  m.pending.clear();
  return m.polled;
}

}  // namespace huddle::sim::physics
