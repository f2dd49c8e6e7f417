// The fault script step by step: each fault falls due at the first step that reaches its time,
// in time order, once.
#include "sim/match/fault_script.h"

#include <gtest/gtest.h>

namespace huddle::sim::match {
namespace {

TEST(FaultScheduleTest, EachFaultFallsDueOnceAtTheFirstStepThatReachesIt) {
  FaultScript script;
  script.robot_faults.push_back({physics::RobotId{1, 3}, 0.025, 2.0, false});
  script.robot_faults.push_back({physics::RobotId{0, 2}, 0.01, 0.0, true});  // listed later
  script.leader_crashes.push_back({0, 0.02});
  script.network_outages.push_back({1, 0.0, 0.03, {}});
  script.network_outages.push_back({0, 0.02, 0.02, {1}});  // starts and ends in one step
  FaultSchedule schedule(script, 0.01);

  const FaultSchedule::Due& first = schedule.advance(1);  // to 0.01 s
  ASSERT_EQ(first.removals.size(), 1u);
  EXPECT_EQ(first.removals[0].robot, (physics::RobotId{0, 2}));
  EXPECT_TRUE(first.removals[0].for_good);
  ASSERT_EQ(first.outages.size(), 1u) << "an outage from 0 starts with the first step";
  EXPECT_EQ(first.outages[0].team, 1);
  EXPECT_TRUE(first.outages[0].start);
  EXPECT_TRUE(first.leader_crashes.empty());

  const FaultSchedule::Due& second = schedule.advance(2);  // to 0.02 s
  EXPECT_TRUE(second.removals.empty());
  EXPECT_EQ(second.leader_crashes, (std::vector<int>{0}));
  ASSERT_EQ(second.outages.size(), 2u);
  EXPECT_TRUE(second.outages[0].start);
  EXPECT_FALSE(second.outages[1].start);
  EXPECT_EQ(second.outages[1].team, 0);

  const FaultSchedule::Due& third = schedule.advance(3);  // 0.025 s is reached here
  ASSERT_EQ(third.removals.size(), 1u);
  EXPECT_EQ(third.removals[0].robot, (physics::RobotId{1, 3}));
  EXPECT_EQ(third.removals[0].seconds, 2.0);
  ASSERT_EQ(third.outages.size(), 1u);
  EXPECT_FALSE(third.outages[0].start);

  const FaultSchedule::Due& later = schedule.advance(4);
  EXPECT_TRUE(later.removals.empty() && later.leader_crashes.empty() && later.outages.empty());
}

}  // namespace
}  // namespace huddle::sim::match
