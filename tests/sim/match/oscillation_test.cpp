// The oscillation rule of docs/log.md (metrics.h): a change B -> A that undoes the robot's
// previous change A -> B within the window of play counts; A -> B -> C does not, nor a return to
// a role held two changes ago. Checked at the window's edge, on a log made by hand.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "match_test_support.h"
#include "sim/match/match_log.h"
#include "sim/match/metrics.h"

namespace huddle::sim::match {
namespace {

struct Change {
  double time;  // s; the play clock is match time here: every state is "playing"
  int number;
  const char* from;
  const char* to;
};

// Team 0's robots, all starting in A at 0.5 s (a first role, not a change):
//  1: A -> B at 2, B -> A at 4: undone exactly 2 s of play later, at the window's edge: one.
//  2: A -> B at 2, B -> A at 4.001: a millisecond too late: none.
//  3: A -> B at 2, B -> C at 3 (not a reversal), C -> B at 3.5 (undoes B -> C: one), B -> A at
//     3.8 (A was held two changes ago, not one: none).
//  4: A -> B at 2, off the field at 2.5 (none: not a change), back in A at 3: the change B -> A,
//     undoing A -> B within the window: one.
const std::vector<Change> kChanges = {
    {0.5, 1, "", "A"},  {0.5, 2, "", "A"},  {0.5, 3, "", "A"},    {0.5, 4, "", "A"},
    {2.0, 1, "A", "B"}, {2.0, 2, "A", "B"}, {2.0, 3, "A", "B"},   {2.0, 4, "A", "B"},
    {2.5, 4, "B", ""},  {3.0, 3, "B", "C"}, {3.0, 4, "", "A"},    {3.5, 3, "C", "B"},
    {3.8, 3, "B", "A"}, {4.0, 1, "B", "A"}, {4.001, 2, "B", "A"},
};

MatchMetrics metrics_of_the_changes(double window) {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_header(
      testing_support::hand_made_header("legged", 4, 10, "plays", {"P"}, {"A", "B", "C"}));
  std::size_t next = 0;
  for (int second = 0; second <= 10; ++second) {
    StateRecord state;
    state.time = second;
    state.phase = second < 10 ? referee::GamePhase::Playing : referee::GamePhase::FullTime;
    writer.write_state(state);
    for (; next < kChanges.size() && kChanges[next].time < second + 1; ++next) {
      const Change& c = kChanges[next];
      writer.write_event(
          {c.time, event::RoleChange{0, c.number, c.from, c.to, coord::Reason::Selected}});
    }
  }
  std::string error;
  const auto log = read_match_log(sink.text(), error);
  EXPECT_TRUE(log.has_value()) << error;
  return log ? compute_metrics(*log, MetricsOptions{window}) : MatchMetrics{};
}

TEST(OscillationTest, OnlyAChangeUndoingThePreviousOneWithinTheWindowCounts) {
  const MatchMetrics m = metrics_of_the_changes(2.0);
  const auto& robots = m.teams[0].robots;
  ASSERT_EQ(robots.size(), 4u);
  const int oscillations[] = {1, 0, 1, 1};
  const int changes[] = {2, 2, 4, 2};
  for (std::size_t r = 0; r < 4; ++r) {
    EXPECT_EQ(robots[r].oscillations, oscillations[r]) << "robot " << r + 1;
    EXPECT_EQ(robots[r].role_changes, changes[r]) << "robot " << r + 1;
    EXPECT_EQ(robots[r].between_role_changes.count, changes[r] - 1) << "robot " << r + 1;
  }
  EXPECT_DOUBLE_EQ(robots[2].oscillation_share, 1.0 / 3.0);
  EXPECT_EQ(m.teams[0].oscillations, 3);
  EXPECT_DOUBLE_EQ(m.teams[0].oscillation_share, 3.0 / 6.0);
}

TEST(OscillationTest, TheWindowDecidesTheEdgeBothWays) {
  // A little wider takes robot 2's late return in; a little narrower leaves robot 1's out.
  // Robot 3's and 4's, well inside, count in both.
  const MatchMetrics wider = metrics_of_the_changes(2.01);
  EXPECT_EQ(wider.teams[0].robots[0].oscillations, 1);
  EXPECT_EQ(wider.teams[0].robots[1].oscillations, 1);
  EXPECT_EQ(wider.teams[0].oscillations, 4);
  const MatchMetrics narrower = metrics_of_the_changes(1.99);
  EXPECT_EQ(narrower.teams[0].robots[0].oscillations, 0);
  EXPECT_EQ(narrower.teams[0].robots[1].oscillations, 0);
  EXPECT_EQ(narrower.teams[0].oscillations, 2);
}

}  // namespace
}  // namespace huddle::sim::match
