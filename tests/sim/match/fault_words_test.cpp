// The fault words as a line of a fault file or an experiment file's `faults` gives them: each
// word lands in its part of MatchOptions, and a bad line says what it needs and adds nothing.
#include "sim/match/fault_words.h"

#include <gtest/gtest.h>

namespace huddle::sim::match {
namespace {

TEST(FaultWordsTest, EachWordAddsItsFaultOrSetsItsRate) {
  MatchOptions options;
  for (const char* line : {"penalise home:2@60+30", "  crash\taway:3@120 ", "penalise away:1@5",
                           "crash-leader home@200", "radio-out away@100-130", "penalty-rate 0.05",
                           "crash-rate 0.01"}) {
    EXPECT_EQ(add_fault_line(line, options), std::nullopt) << line;
  }
  const FaultScript& f = options.faults;
  ASSERT_EQ(f.robot_faults.size(), 3u);
  EXPECT_EQ(f.robot_faults[0].robot, (physics::RobotId{0, 2}));
  EXPECT_DOUBLE_EQ(f.robot_faults[0].at, 60);
  EXPECT_DOUBLE_EQ(f.robot_faults[0].duration, 30);
  EXPECT_FALSE(f.robot_faults[0].for_good);
  EXPECT_EQ(f.robot_faults[1].robot, (physics::RobotId{1, 3}));
  EXPECT_TRUE(f.robot_faults[1].for_good);
  // A penalty without +SECONDS lasts as long as the referee's own.
  EXPECT_DOUBLE_EQ(f.robot_faults[2].duration, referee::default_referee_config().penalty_seconds);
  ASSERT_EQ(f.leader_crashes.size(), 1u);
  EXPECT_EQ(f.leader_crashes[0].team, 0);
  EXPECT_DOUBLE_EQ(f.leader_crashes[0].at, 200);
  ASSERT_EQ(f.network_outages.size(), 1u);
  EXPECT_EQ(f.network_outages[0].team, 1);
  EXPECT_DOUBLE_EQ(f.network_outages[0].start, 100);
  EXPECT_DOUBLE_EQ(f.network_outages[0].end, 130);
  EXPECT_EQ(options.penalty_rate, 0.05);
  EXPECT_EQ(options.crash_rate, 0.01);
}

TEST(FaultWordsTest, ABadLineSaysWhatItNeedsAndAddsNothing) {
  MatchOptions options;
  EXPECT_EQ(add_fault_line("crash home:2@10+5", options),
            "`crash` needs TEAM:NUMBER@SECONDS, TEAM home or away, NUMBER 1 to 6 (e.g. "
            "away:3@120), not `home:2@10+5`");
  EXPECT_EQ(add_fault_line("penalise home:2@60+0", options),
            "`penalise` needs TEAM:NUMBER@SECONDS[+SECONDS], TEAM home or away, NUMBER 1 to 6 "
            "(e.g. home:2@60+30), not `home:2@60+0`");
  EXPECT_EQ(add_fault_line("crash-leader home:1@5", options),
            "`crash-leader` needs TEAM@SECONDS, TEAM home or away (e.g. home@200), not `home:1@5`");
  EXPECT_EQ(add_fault_line("crash-rate -1", options),
            "`crash-rate` needs a rate per robot per minute of play >= 0, not `-1`");
  EXPECT_EQ(add_fault_line("crash", options), "`crash` needs one value");
  EXPECT_EQ(add_fault_line("explode home:1@3", options),
            "unknown fault `explode` (the faults: penalise, crash, crash-leader, radio-out, "
            "penalty-rate, crash-rate)");
  EXPECT_TRUE(options.faults.robot_faults.empty());
  EXPECT_TRUE(options.faults.leader_crashes.empty());
  EXPECT_FALSE(options.crash_rate);
}

}  // namespace
}  // namespace huddle::sim::match
