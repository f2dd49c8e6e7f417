#include "sim/physics/internal/box2d_bodies.h"

#include <array>
#include <bit>
#include <numbers>

namespace huddle::sim::physics::internal {

void configure_world(b2World& world) {
  world.SetGravity(b2Vec2(0.0f, 0.0f));
  world.SetAllowSleeping(false);
  world.SetContinuousPhysics(true);
}

b2Vec2 post_centre(const FieldSpec& field, int goal_team, int side) {
  const double x = (goal_team == 0 ? -0.5 : 0.5) * field.length;
  const double y = side * (0.5 * field.goal_width + field.post_radius);
  return b2Vec2(static_cast<float>(x), static_cast<float>(y));
}

namespace {

b2Vec2 vec(double x, double y) { return b2Vec2(static_cast<float>(x), static_cast<float>(y)); }

void add_two_sided_edge(b2Body* body, b2Vec2 a, b2Vec2 b, std::uintptr_t tag) {
  b2EdgeShape edge;
  edge.SetTwoSided(a, b);
  b2FixtureDef def;
  def.shape = &edge;
  def.friction = 0.3f;
  def.restitution = 0.1f;  // a net absorbs a shot (PhysicsWorld also sets it per contact)
  def.userData.pointer = tag;
  body->CreateFixture(&def);
}

}  // namespace

b2Body* build_field(b2World& world, const FieldSpec& field) {
  b2BodyDef body_def;  // static at the origin
  b2Body* ground = world.CreateBody(&body_def);

  // Outer walls. A chain collides on the right of its direction only, so the loop runs clockwise
  // to face inwards.
  const double wx = 0.5 * field.length + field.margin;
  const double wy = 0.5 * field.width + field.margin;
  const std::array<b2Vec2, 4> corners = {vec(-wx, -wy), vec(-wx, wy), vec(wx, wy), vec(wx, -wy)};
  b2ChainShape walls;
  walls.CreateLoop(corners.data(), static_cast<int32>(corners.size()));
  b2FixtureDef wall_def;
  wall_def.shape = &walls;
  wall_def.friction = 0.3f;
  wall_def.restitution = 0.5f;
  wall_def.userData.pointer = fixture_tag(FixtureKind::Wall, 0);
  ground->CreateFixture(&wall_def);

  for (int goal_team = 0; goal_team < 2; ++goal_team) {
    const double s = goal_team == 0 ? -1.0 : 1.0;  // the goal's side of the field in x
    const double line_x = s * 0.5 * field.length;
    const double back_x = s * (0.5 * field.length + field.goal_depth);
    const double half_mouth = 0.5 * field.goal_width + field.post_radius;  // post centres
    const std::uintptr_t net =
        fixture_tag(FixtureKind::GoalNet, static_cast<std::uint32_t>(goal_team));
    add_two_sided_edge(ground, vec(line_x, -half_mouth), vec(back_x, -half_mouth), net);
    add_two_sided_edge(ground, vec(line_x, half_mouth), vec(back_x, half_mouth), net);
    add_two_sided_edge(ground, vec(back_x, -half_mouth), vec(back_x, half_mouth), net);

    for (int side_index = 0; side_index < 2; ++side_index) {
      b2CircleShape post;
      post.m_radius = static_cast<float>(field.post_radius);
      post.m_p = post_centre(field, goal_team, side_index == 0 ? -1 : 1);
      b2FixtureDef post_def;
      post_def.shape = &post;
      post_def.friction = 0.2f;
      post_def.restitution = 0.7f;  // a metal post rings the ball back out
      post_def.userData.pointer =
          fixture_tag(FixtureKind::Post, static_cast<std::uint32_t>(goal_team * 2 + side_index));
      ground->CreateFixture(&post_def);
    }
  }
  return ground;
}

namespace {

float density_for(double mass, double radius) {
  return static_cast<float>(mass / (std::numbers::pi * radius * radius));
}

}  // namespace

b2Body* make_robot(b2World& world, const RobotSpec& spec, b2Vec2 position, float heading,
                   std::uintptr_t tag) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position = position;
  def.angle = heading;
  def.fixedRotation = true;
  def.allowSleep = false;
  b2Body* body = world.CreateBody(&def);

  b2CircleShape circle;
  circle.m_radius = static_cast<float>(spec.radius);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  fixture.density = density_for(spec.mass, spec.radius);
  fixture.friction = 0.3f;
  fixture.restitution = 0.2f;
  fixture.userData.pointer = tag;
  body->CreateFixture(&fixture);
  return body;
}

b2Body* make_ball(b2World& world, const BallSpec& spec, b2Vec2 position) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position = position;
  def.bullet = true;
  def.allowSleep = false;
  def.linearDamping = static_cast<float>(spec.linear_damping);
  def.angularDamping = 5.0f;  // a top-down ball's spin plays no part; let it die out
  b2Body* body = world.CreateBody(&def);

  b2CircleShape circle;
  circle.m_radius = static_cast<float>(spec.radius);
  b2FixtureDef fixture;
  fixture.shape = &circle;
  fixture.density = density_for(spec.mass, spec.radius);
  fixture.friction = 0.2f;
  fixture.restitution = static_cast<float>(spec.restitution);
  // Box2D drops bounces below 1 m/s by default; an AIBO-league ball rarely moves faster, and a
  // ball that stops dead on a wall looks wrong. Below 0.2 m/s contacts stay inelastic, which
  // keeps resting contacts stable.
  fixture.restitutionThreshold = 0.2f;
  fixture.userData.pointer = fixture_tag(FixtureKind::Ball, 0);
  body->CreateFixture(&fixture);
  return body;
}

// 0..1, the bounce of the ball off a goal's net.
constexpr float kNetRestitution = 0.1f;

void set_contact_materials(b2Contact* contact) {
  const FixtureKind a = fixture_kind(contact->GetFixtureA()->GetUserData().pointer);
  const FixtureKind b = fixture_kind(contact->GetFixtureB()->GetUserData().pointer);
  if ((a == FixtureKind::GoalNet && b == FixtureKind::Ball) ||
      (a == FixtureKind::Ball && b == FixtureKind::GoalNet)) {
    contact->SetRestitution(kNetRestitution);
  }
}

namespace {

struct Fnv {
  std::uint64_t h = 14695981039346656037ULL;
  void add(float v) {
    std::uint32_t bits = std::bit_cast<std::uint32_t>(v);
    for (int i = 0; i < 4; ++i) {
      h ^= bits & 0xffU;
      h *= 1099511628211ULL;
      bits >>= 8;
    }
  }
  void add(const b2Body* body) {
    add(body->GetPosition().x);
    add(body->GetPosition().y);
    add(body->GetAngle());
    add(body->GetLinearVelocity().x);
    add(body->GetLinearVelocity().y);
    add(body->GetAngularVelocity());
  }
};

}  // namespace

std::uint64_t body_state_hash(const b2Body* ball, std::span<const b2Body* const> robots) {
  Fnv fnv;
  fnv.add(ball);
  for (const b2Body* robot : robots) {
    if (robot != nullptr) fnv.add(robot);
  }
  return fnv.h;
}

std::uint32_t touching_contacts(const b2World& world) {
  std::uint32_t n = 0;
  for (const b2Contact* c = world.GetContactList(); c != nullptr; c = c->GetNext()) {
    if (c->IsTouching()) ++n;
  }
  return n;
}

}  // namespace huddle::sim::physics::internal
