#include "sim/physics/profile.h"

#include <array>

namespace huddle::sim::physics {

Profile legged_profile() { return Profile{}; }

Profile midsize_profile() {
  Profile p;
  p.name = "midsize";

  // Spaan et al. give no dimensions; 12 m x 8 m is the middle-size league's standard field of the
  // mid-2000s rules, twice the four-legged field each way.
  p.field.length = 12.0;
  p.field.width = 8.0;
  p.field.goal_width = 2.0;      // the league's 2 m goal mouth
  p.field.goal_depth = 0.5;      // holds a 22 cm ball and half a robot
  p.field.post_radius = 0.0625;  // 125 mm posts
  p.field.margin = 1.0;  // the league's outer zone of about 1 m: room to drive behind a goal
  p.field.goal_area_depth = 0.75;
  p.field.goal_area_width = 3.5;
  p.field.centre_circle_radius = 1.0;
  p.field.keep_away_radius = 1.25;  // the centre circle plus a robot's radius
  p.field.restart_inset = 0.5;      // about two ball diameters

  // The league plays with an orange FIFA size-5 football: 22 cm, 430 g. It rolls freely on the
  // league's short carpet: a 5 m/s shot rolls 13.6 m in 6 s (measured), the field's length.
  p.ball.radius = 0.11;
  p.ball.mass = 0.43;
  p.ball.rolling_deceleration = 0.6;
  p.ball.linear_damping = 0.1;
  p.ball.restitution = 0.6;

  // Field players: the league's 50 cm x 50 cm footprint as a 0.25 m circle; wheeled bases of
  // 20-odd kilograms at 1.5 m/s, several times an AIBO's speed ("faster robots").
  p.robot.radius = 0.25;
  p.robot.mass = 25.0;
  p.robot.max_speed = 1.5;
  p.robot.max_acceleration = 2.0;
  p.robot.max_turn_rate = 3.0;
  p.robot.kick_speed = 5.0;  // solenoid and pneumatic kickers
  p.robot.kick_reach = 0.05;
  p.robot.kick_half_angle = 0.5;
  p.robot.dribble_distance = 0.06;
  p.robot.dribble_speed = 1.0;

  // The goalkeeper "has hardware adapted for its specific task" (Spaan et al. §3): it covers the
  // mouth quickly (faster, harder acceleration and turning) but clears rather than shoots, and is
  // heavier so field players do not push it off its line.
  p.goalkeeper = p.robot;
  p.goalkeeper.mass = 35.0;
  p.goalkeeper.max_speed = 2.0;
  p.goalkeeper.max_acceleration = 4.0;
  p.goalkeeper.max_turn_rate = 4.0;
  p.goalkeeper.kick_speed = 3.0;
  p.goalkeeper.kick_half_angle = 0.8;
  p.goalkeeper.dribble_speed = 0.5;
  p.fixed_goalkeeper = true;
  p.goalkeeper_number = 1;

  // "two teams of four autonomous real world agents" (Spaan et al. §4): a goalkeeper and three
  // field players. Same halves and step as the four-legged profile.
  p.team_size = 4;
  return p;
}

namespace {

constexpr std::array<std::string_view, 2> kProfileNames = {"legged", "midsize"};

const std::array<Profile, 2>& builtin_profiles() {
  static const std::array<Profile, 2> profiles = {legged_profile(), midsize_profile()};
  return profiles;
}

}  // namespace

const Profile* find_profile(std::string_view name) {
  for (const Profile& p : builtin_profiles()) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::span<const std::string_view> profile_names() { return kProfileNames; }

const RobotSpec& robot_spec(const Profile& profile, int number) {
  return profile.fixed_goalkeeper && number == profile.goalkeeper_number ? profile.goalkeeper
                                                                         : profile.robot;
}

}  // namespace huddle::sim::physics
