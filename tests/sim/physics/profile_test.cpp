#include "sim/physics/profile.h"

#include <gtest/gtest.h>

namespace huddle::sim::physics {
namespace {

TEST(ProfileTest, FindsEveryListedProfileByName) {
  ASSERT_EQ(profile_names().size(), 2U);
  for (std::string_view name : profile_names()) {
    const Profile* p = find_profile(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(p->name, name);
  }
  EXPECT_EQ(find_profile("legged")->field.length, 6.0);
  EXPECT_EQ(find_profile("midsize")->field.length, midsize_profile().field.length);
}

TEST(ProfileTest, UnknownNameFindsNothing) {
  EXPECT_EQ(find_profile("small-size"), nullptr);
  EXPECT_EQ(find_profile(""), nullptr);
}

TEST(ProfileTest, LeggedIsTheFourLeggedLeagueOfThePaper) {
  const Profile p = legged_profile();
  EXPECT_EQ(p.field.length, 6.0);
  EXPECT_EQ(p.field.width, 4.0);
  EXPECT_EQ(p.team_size, 4);
  EXPECT_EQ(p.half_seconds, 600.0);
  EXPECT_EQ(p.step_seconds, 0.01);
  EXPECT_GE(p.robot.max_speed, 0.3);
  EXPECT_LE(p.robot.max_speed, 0.4);
  EXPECT_FALSE(p.fixed_goalkeeper);
  EXPECT_EQ(robot_spec(p, 1).max_speed, p.robot.max_speed);
}

TEST(ProfileTest, MidsizeIsLargerFasterWiderAndHasItsOwnGoalkeeper) {
  const Profile legged = legged_profile();
  const Profile mid = midsize_profile();
  EXPECT_GT(mid.field.length, legged.field.length);
  EXPECT_GT(mid.field.width, legged.field.width);
  EXPECT_GE(mid.robot.max_speed, 1.5);
  ASSERT_TRUE(mid.fixed_goalkeeper);
  const RobotSpec& keeper = robot_spec(mid, mid.goalkeeper_number);
  const RobotSpec& field_player = robot_spec(mid, 2);
  EXPECT_NE(keeper.max_speed, field_player.max_speed);
  EXPECT_EQ(field_player.max_speed, mid.robot.max_speed);
}

TEST(ProfileTest, EveryProfileIsGeometricallySound) {
  for (std::string_view name : profile_names()) {
    const Profile& p = *find_profile(name);
    SCOPED_TRACE(name);
    EXPECT_GT(p.field.margin, p.field.goal_depth);
    EXPECT_GT(p.field.goal_depth, 2 * p.ball.radius);
    EXPECT_GT(p.field.goal_width, 2 * p.ball.radius);
    EXPECT_LT(p.field.goal_area_width, p.field.width);
    EXPECT_GT(p.field.keep_away_radius, p.field.centre_circle_radius);
    EXPECT_GT(p.robot.kick_speed, p.robot.max_speed);
    EXPECT_LE(p.robot.dribble_speed, p.robot.max_speed);
  }
}

}  // namespace
}  // namespace huddle::sim::physics
