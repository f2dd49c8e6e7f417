// experiments/ball_advancement.toml as it is played: the switching configuration's schedule
// really alternates the two plays every 5 s in the match, and only the third robot's role follows
// it (Striker <-> Midfielder), while the single-play configurations never change a role once
// the robots have theirs. The role-change measure of the experiment rests on both.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "tests/experiment/trial_log.h"

namespace huddle::experiment {
namespace {

using sim::match::MatchLog;
namespace event = sim::match::event;

constexpr char kExperiment[] = "experiments/ball_advancement.toml";

// Every event of type E in the log, with its time.
template <class E>
std::vector<std::pair<double, E>> events_of(const MatchLog& log) {
  std::vector<std::pair<double, E>> out;
  for (const auto& record : log.events) {
    if (const E* e = std::get_if<E>(&record.body)) out.emplace_back(record.time, *e);
  }
  return out;
}

// Role changes from one role to another: a robot's first role (from none) is not a change.
std::vector<std::pair<double, event::RoleChange>> role_swaps(const MatchLog& log) {
  std::vector<std::pair<double, event::RoleChange>> out;
  for (const auto& [time, change] : events_of<event::RoleChange>(log)) {
    if (!change.from.empty()) out.emplace_back(time, change);
  }
  return out;
}

TEST(BallAdvancementTest, SwitchingForcesThePlaysInTurnEveryFiveSecondsAndSwapsOnlyTheThirdRole) {
  const ExperimentSpec spec = testing::read_experiment(kExperiment);
  const MatchLog log = testing::trial_log(spec, testing::configuration_index(spec, "Switching"), 0);
  ASSERT_TRUE(log.end);

  const auto coach = events_of<event::Coach>(log);
  // The trial runs past 10 s, so the schedule has switched twice at least.
  ASSERT_GE(coach.size(), 3u);
  EXPECT_EQ(coach.size(), static_cast<std::size_t>(std::floor(log.end->time / 5)) + 1);
  const std::vector<std::string> plays = {"DefenderStrikerIndependent",
                                          "DefenderMidfielderIndependent"};
  for (std::size_t k = 0; k < coach.size(); ++k) {
    const auto& [time, call] = coach[k];
    EXPECT_DOUBLE_EQ(time, 5.0 * static_cast<double>(k)) << "switch " << k;
    EXPECT_EQ(call.action, sim::match::CoachAction::ForcePlay) << "switch " << k;
    EXPECT_EQ(call.play, plays[k % 2]) << "switch " << k;
    EXPECT_TRUE(call.scheduled) << "switch " << k;
    EXPECT_TRUE(call.accepted) << "switch " << k << ": " << call.reason;
  }

  // One role change per switch, each within half a second of it (the leader's next broadcast),
  // to the forced play's third role. The first switch changes a role too: the robots start on
  // the default play, Defender-Midfielder-Independent, until they hear the forced one.
  const auto swaps = role_swaps(log);
  ASSERT_EQ(swaps.size(), coach.size());
  std::set<int> swapped;
  for (std::size_t k = 0; k < swaps.size(); ++k) {
    const auto& [time, change] = swaps[k];
    EXPECT_GE(time, coach[k].first) << "swap " << k;
    EXPECT_LT(time, coach[k].first + 0.5) << "swap " << k;
    EXPECT_EQ(change.to, k % 2 == 0 ? "Striker" : "Midfielder") << "swap " << k;
    EXPECT_EQ(change.from, k % 2 == 0 ? "Midfielder" : "Striker") << "swap " << k;
    swapped.insert(change.number);
  }
  EXPECT_EQ(swapped.size(), 1u) << "the Defender and the Independent keep their roles";
}

TEST(BallAdvancementTest, TheSinglePlayConfigurationsNeverChangeARole) {
  const ExperimentSpec spec = testing::read_experiment(kExperiment);
  for (const char* name : {"DSI", "DMI"}) {
    const MatchLog log = testing::trial_log(spec, testing::configuration_index(spec, name), 0);
    ASSERT_TRUE(log.end) << name;
    EXPECT_TRUE(events_of<event::Coach>(log).empty()) << name;
    EXPECT_TRUE(role_swaps(log).empty()) << name;
    // Every robot did get a role.
    std::set<int> assigned;
    for (const auto& [time, change] : events_of<event::RoleChange>(log)) {
      assigned.insert(change.number);
    }
    EXPECT_EQ(assigned, (std::set<int>{1, 2, 3})) << name;
  }
}

}  // namespace
}  // namespace huddle::experiment
