// Internal to sim/physics: how our field, robots and ball become Box2D bodies. Shared by
// PhysicsWorld and the raw-Box2D benchmark so both step exactly the same bodies. Never include
// this from a public header: it is the one place besides the .cpp files that names Box2D.
#pragma once

#include <box2d/box2d.h>

#include <cstdint>
#include <span>

#include "sim/physics/profile.h"

namespace huddle::sim::physics::internal {

// What a fixture is, stored in b2FixtureUserData::pointer: the kind in the low 8 bits and a
// payload above (a robot's dense index; a post's goal team * 2 + side (0: y < 0, 1: y > 0)).
enum class FixtureKind : std::uint8_t { Wall = 1, GoalNet, Post, Robot, Ball };

constexpr std::uintptr_t fixture_tag(FixtureKind kind, std::uint32_t payload) {
  return (static_cast<std::uintptr_t>(payload) << 8) | static_cast<std::uintptr_t>(kind);
}
constexpr FixtureKind fixture_kind(std::uintptr_t tag) {
  return static_cast<FixtureKind>(tag & 0xffU);
}
constexpr std::uint32_t fixture_payload(std::uintptr_t tag) {
  return static_cast<std::uint32_t>(tag >> 8);
}

// Gravity zero (top-down), sleeping off (every body is driven or rolling; sleep would only add
// wake-up rules to reason about).
void configure_world(b2World& world);

// One static body: the outer walls `margin` beyond the lines (a one-sided loop facing inwards),
// the two goals behind the goal lines (two-sided net walls) and the four posts (circles on the
// goal lines just outside the mouth).
b2Body* build_field(b2World& world, const FieldSpec& field);

// Centre of a post: `goal_team`'s goal (home: negative x), side -1 (y < 0) or +1 (y > 0).
b2Vec2 post_centre(const FieldSpec& field, int goal_team, int side);

// A robot: a dynamic circle of the spec's radius and mass, fixed rotation (collisions never spin
// it; the heading is ours to drive), no damping (the velocity controller is the drive).
b2Body* make_robot(b2World& world, const RobotSpec& spec, b2Vec2 position, float heading,
                   std::uintptr_t tag);

// The ball: a dynamic bullet circle (a shot must not tunnel through a robot) with the spec's
// damping and bounce.
b2Body* make_ball(b2World& world, const BallSpec& spec, b2Vec2 position);

// The materials of a contact that Box2D's mixing rules get wrong, set in PreSolve: a net
// swallows a shot (Box2D mixes restitution as the larger of the two, so the ball's own bounce
// would fire it back out of the goal). Every world stepping our bodies calls this.
void set_contact_materials(b2Contact* contact);

// The contact listener of a world that only steps our bodies (the benchmarks' replay): the
// materials above and nothing else.
class MaterialsListener final : public b2ContactListener {
 public:
  void PreSolve(b2Contact* contact, const b2Manifold* /*old_manifold*/) override {
    set_contact_materials(contact);
  }
};

// What a world holds, for checking that a replay reproduces a recorded match (PhysicsRecording):
// FNV-1a 64 over the bits of the ball's and then each robot's position, angle, linear and angular
// velocity (robots in dense order; null entries skipped), and the number of touching contacts.
std::uint64_t body_state_hash(const b2Body* ball, std::span<const b2Body* const> robots);
std::uint32_t touching_contacts(const b2World& world);

}  // namespace huddle::sim::physics::internal
