// Every scheme as the robots on the field change. McMillen & Veloso's plays name the roles to
// use "if the team loses some number of robots due to penalties or crashes", and Spaan et al.'s
// and the greedy baseline's assignments are recomputed over the robots on the field: whichever
// robot leaves (the leader, the fixed goalkeeper, the attacker), by a penalty or a crash, and
// comes back, at every tick every robot on the field holds a role, the roles held are exactly
// those the play names for that many robots (so no role the play does not repeat is held
// twice), and a robot off the field holds none.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

using testing::TeamHarness;
using Roles = std::vector<std::int32_t>;

enum class Departure { Penalty, Crash };

std::string describe(int robot, Departure departure) {
  return "robot " + std::to_string(robot) +
         (departure == Departure::Penalty ? " penalised" : " crashed");
}

bool is_fixed(const ir::Playbook& playbook, int robot) {
  return std::any_of(playbook.fixed.begin(), playbook.fixed.end(),
                     [&](const ir::Fixed& f) { return f.robot == robot; });
}

// The roles the robots on the field should hold between them: each FIXED robot's own, and ROLES
// k of the play they run for the k others.
Roles wanted_roles(const TeamHarness& team, std::int32_t play) {
  const ir::Playbook& playbook = team.playbook();
  Roles wanted;
  std::size_t assignable = 0;
  for (int r : team.active()) {
    const auto fixed = std::find_if(playbook.fixed.begin(), playbook.fixed.end(),
                                    [&](const ir::Fixed& f) { return f.robot == r; });
    if (fixed != playbook.fixed.end()) {
      wanted.push_back(fixed->role);
    } else {
      ++assignable;
    }
  }
  if (assignable > 0) {
    const auto& row = playbook.plays[static_cast<std::size_t>(play)].roles_for_count;
    wanted.insert(wanted.end(), row[assignable - 1].begin(), row[assignable - 1].end());
  }
  std::sort(wanted.begin(), wanted.end());
  return wanted;
}

// The team at this tick: one play on the field, its roles held exactly, none off the field.
void expect_roles_of_the_play(const TeamHarness& team, const std::string& when) {
  const std::vector<int>& active = team.active();
  const std::int32_t play = team.out(active.front()).play;
  ASSERT_GE(play, 0) << when;
  Roles held;
  for (int r : active) {
    EXPECT_EQ(team.out(r).play, play) << when << ": robot " << r;
    EXPECT_GE(team.out(r).role, 0) << when << ": robot " << r << " holds no role";
    held.push_back(team.out(r).role);
  }
  std::sort(held.begin(), held.end());
  EXPECT_EQ(held, wanted_roles(team, play)) << when;
  for (int r = 1; r <= team.size(); ++r) {
    if (std::find(active.begin(), active.end(), r) == active.end()) {
      EXPECT_EQ(team.out(r).role, -1) << when << ": robot " << r << " is off the field";
    }
  }
}

// McMillen & Veloso §3.4 across a change of the team: a robot that stayed on the field keeps its
// role whenever the new ROLES row still has it, as far as the role repeats there.
void expect_stayers_kept_their_roles(const TeamHarness& team, const Roles& before,
                                     const std::vector<int>& stayers, const std::string& when) {
  const Roles wanted = wanted_roles(team, team.out(stayers.front()).play);
  for (std::int32_t role = 0; role < static_cast<std::int32_t>(team.playbook().roles.size());
       ++role) {
    long held = 0;
    long kept = 0;
    for (int r : stayers) {
      const bool had = before[static_cast<std::size_t>(r - 1)] == role;
      held += had;
      kept += had && team.out(r).role == role;
    }
    const long repeats = std::count(wanted.begin(), wanted.end(), role);
    EXPECT_EQ(kept, std::min(held, repeats)) << when << ": role " << role;
  }
}

// Settles the team, then each robot in turn leaves by a penalty (and returns) or a crash (its
// radio dies with it), on a fresh team each time, checking the roles at every tick for half a
// second after each change. `prepare` sets the team's situation before it settles.
void play_every_departure(const ir::Playbook& playbook, bool preserves_roles,
                          const std::function<void(TeamHarness&)>& prepare) {
  std::vector<int> everyone;
  for (int r = 1; r <= playbook.team_size; ++r) everyone.push_back(r);
  for (const Departure departure : {Departure::Penalty, Departure::Crash}) {
    for (int leaving = 1; leaving <= playbook.team_size; ++leaving) {
      const std::string what = describe(leaving, departure);
      TeamHarness team(playbook);
      prepare(team);
      team.run(0.5);
      expect_roles_of_the_play(team, what + ", before");
      const Roles before = team.roles();
      std::vector<int> stayers = everyone;
      stayers.erase(stayers.begin() + (leaving - 1));
      team.set_active(stayers);
      if (departure == Departure::Crash) team.isolate(leaving);
      for (int tick = 1; tick <= 50; ++tick) {
        team.tick();
        expect_roles_of_the_play(team, what + ", tick " + std::to_string(tick) + " after");
      }
      if (preserves_roles) expect_stayers_kept_their_roles(team, before, stayers, what);
      if (departure == Departure::Crash) continue;
      const Roles while_off = team.roles();
      team.set_active(everyone);
      for (int tick = 1; tick <= 50; ++tick) {
        team.tick();
        expect_roles_of_the_play(team,
                                 what + ", tick " + std::to_string(tick) + " after its return");
      }
      if (preserves_roles) {
        expect_stayers_kept_their_roles(team, while_off, stayers, what + ", back");
      }
      if (::testing::Test::HasFailure()) return;  // one scenario's failures are enough to read
    }
  }
}

TEST(TeamChangeTest, PlayBasedHoldsThePlaysRolesAndKeepsTheStayersRolesInBothPlays) {
  // Balanced (ROLES 3 drops the Midfielder), then Pressure (ROLES 3 drops the Independent).
  play_every_departure(testing::legged(), true, [](TeamHarness&) {});
  play_every_departure(testing::legged(), true, [](TeamHarness& team) {
    team.change_beliefs([](ir::TeamFeatures& belief) { belief.our_score = 1; });
  });
}

TEST(TeamChangeTest, UtilityBasedAssignsThePlaysRolesToTheRobotsOnTheField) {
  // Intercept (the default): InterceptBall twice, PassiveDefend once; FIXED 1 Goalkeeper.
  const ir::Playbook playbook = testing::clockwork_orange(false);
  ASSERT_TRUE(is_fixed(playbook, 1));
  play_every_departure(playbook, false, [](TeamHarness&) {});
}

TEST(TeamChangeTest, GreedyWithHysteresisGivesTheAttackerUpWithItsRobot) {
  // Robot 2 is the fastest to the ball, so the Attacker the hysteresis holds on to.
  play_every_departure(testing::greedy_baseline(0.5), false,
                       [](TeamHarness& team) { team.features(2).time_to_ball = 0.5; });
}

}  // namespace
}  // namespace huddle::sim::coord
