#include "sim/coord/play_based.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "sim/common/random.h"
#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

using testing::legged;
using testing::PlaybookBuilder;
using testing::TeamHarness;

// legged(): roles and plays by index.
constexpr std::int32_t kGoalkeeper = 0, kDefender = 1, kMidfielder = 2, kStriker = 3,
                       kIndependent = 4;
constexpr std::int32_t kBalanced = 0, kPressure = 1;
using Roles = std::vector<std::int32_t>;

void score(TeamHarness& team) {
  team.change_beliefs([](ir::TeamFeatures& belief) { belief.our_score = 1; });
}

// A team that has settled: everyone follows robot 1 in Balanced (its rule roles by number).
TeamHarness settled_team(const ir::Playbook& playbook) {
  TeamHarness team(playbook);
  team.run(0.1);
  return team;
}

TEST(PlayBasedTest, LowestNumberedRobotLeadsAndAloneBroadcasts) {
  TeamHarness team = settled_team(legged());
  int broadcasts[5] = {};
  for (int tick = 0; tick < 100; ++tick) {
    team.tick();
    for (int r = 1; r <= 4; ++r) {
      EXPECT_EQ(team.out(r).leader, 1) << "robot " << r;
      EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
      broadcasts[r] += team.out(r).broadcast.has_value();
    }
  }
  // Every 0.25 s when nothing changes: four in one second.
  EXPECT_EQ(broadcasts[1], 4);
  EXPECT_EQ(broadcasts[2] + broadcasts[3] + broadcasts[4], 0);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kMidfielder, kStriker}));
}

TEST(PlayBasedTest, NewPlayIsBroadcastAtOnceAndKeepsEveryRoleItShares) {
  TeamHarness team(legged());
  std::uint32_t epoch = 0;
  for (int tick = 0; tick < 15; ++tick) {  // ends off the broadcast period (0.01, 0.26, …)
    team.tick();
    if (team.out(1).broadcast) epoch = team.out(1).broadcast->epoch;
  }
  ASSERT_GT(epoch, 0U);
  score(team);
  team.tick();
  ASSERT_TRUE(team.out(1).broadcast.has_value());
  EXPECT_EQ(team.out(1).broadcast->play, kPressure);
  EXPECT_GT(team.out(1).broadcast->epoch, epoch);
  EXPECT_TRUE(team.out(1).has(EventKind::PlayChanged));
  team.tick();
  // Balanced -> Pressure: Goalkeeper, Midfielder and Striker keep their robots; only the
  // Defender's robot changes, to the one role left.
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kIndependent, kMidfielder, kStriker}));
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, kPressure);
}

TEST(PlayBasedTest, RolesAreNotReallocatedWhileThePlayAndTeamStay) {
  TeamHarness team = settled_team(legged());
  // Turn the field upside down: robot 4 now sits in our goal, robot 1 far up. A continuous
  // allocator would swap everyone; the play-based one allocates only on a new play or team.
  team.features(4).position = {-2.9, 0};
  team.features(1).position = {2.5, 0};
  team.features(1).time_to_ball = 9;
  team.features(4).time_to_ball = 0.1;
  for (int tick = 0; tick < 300; ++tick) {
    team.tick();
    for (int r = 1; r <= 4; ++r) EXPECT_FALSE(team.out(r).has(EventKind::RoleChanged));
  }
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kMidfielder, kStriker}));
}

TEST(PlayBasedTest, PenaltyAppliesTheSamePlaysRolesForOneRobotFewerPreservingRoles) {
  TeamHarness team = settled_team(legged());
  team.set_active({1, 2, 4});  // the Midfielder is penalised
  team.run(0.05);
  // Balanced ROLES 3 = Goalkeeper Defender Striker: all three still wanted, all three kept.
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, -1, kStriker}));
  EXPECT_EQ(team.out(1).play, kBalanced);
  team.set_active({1, 2, 3, 4});
  team.run(0.05);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kMidfielder, kStriker}));
}

TEST(PlayBasedTest, PenaltyReformsTheTeamWithoutWaitingForTheLeadersBroadcast) {
  TeamHarness team = settled_team(legged());
  // The leader's messages are in the air for as long as the test likes: nobody hears it again
  // within COMM_TIMEOUT. What the followers do meanwhile is theirs alone.
  for (int r = 2; r <= 4; ++r) team.set_link(1, r, false);
  team.set_active({1, 3, 4});  // the Defender is penalised
  team.tick();
  // Balanced ROLES 3 = Goalkeeper Defender Striker: the Goalkeeper and the Striker keep theirs,
  // the Midfielder (robot 3) takes the Defender the penalised robot leaves, at the tick the game
  // controller says so, as the leader does.
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, -1, kDefender, kStriker}));
  ASSERT_TRUE(team.out(3).has(EventKind::RoleChanged));
  for (const auto& event : team.out(3).events) {
    if (event.kind == EventKind::RoleChanged) {
      EXPECT_EQ(event.reason, Reason::TeamChanged);
    }
  }
  // The leader's broadcast, when it comes, confirms what everyone already runs.
  for (int r = 2; r <= 4; ++r) team.set_link(1, r, true);
  for (int tick = 0; tick < 10; ++tick) {
    team.tick();
    for (int r = 1; r <= 4; ++r) {
      EXPECT_FALSE(team.out(r).has(EventKind::RoleChanged)) << "robot " << r;
      EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    }
  }
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, -1, kDefender, kStriker}));
}

TEST(PlayBasedTest, ReturningRobotTakesTheRoleTheLeaderWillGiveItAtOnce) {
  TeamHarness team = settled_team(legged());
  team.set_active({1, 3, 4});  // the Defender is penalised; robot 3 takes Defender over
  team.run(0.05);
  ASSERT_EQ(team.roles(), (Roles{kGoalkeeper, -1, kDefender, kStriker}));
  team.set_active({1, 2, 3, 4});
  // Robot 2's newest broadcast does not name it yet. Its rank would say Defender, which robot 3
  // holds now; the reallocation keeps robot 3 there and gives robot 2 the Midfielder, and robot 2
  // goes straight to it, without a detour through a role it would lose a tick later.
  std::vector<CoordinationEvent> changes;
  for (int tick = 0; tick < 5; ++tick) {
    team.tick();
    for (const auto& event : team.out(2).events) {
      if (event.kind == EventKind::RoleChanged) changes.push_back(event);
    }
  }
  ASSERT_EQ(changes.size(), 1U);
  EXPECT_EQ(changes[0].from, -1);
  EXPECT_EQ(changes[0].to, kMidfielder);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kMidfielder, kDefender, kStriker}));
}

TEST(PlayBasedTest, PenalisedLeaderIsReplacedByTheNextRobotFromTheLastAssignment) {
  TeamHarness team = settled_team(legged());
  score(team);
  team.run(0.1);
  ASSERT_EQ(team.roles(), (Roles{kGoalkeeper, kIndependent, kMidfielder, kStriker}));
  team.set_active({2, 3, 4});
  team.tick();
  EXPECT_EQ(team.out(2).leader, 2);
  ASSERT_TRUE(team.out(2).broadcast.has_value());
  EXPECT_EQ(team.out(2).broadcast->play, kPressure);
  EXPECT_TRUE(team.out(2).has(EventKind::LeaderChanged));
  team.run(0.05);
  // Pressure ROLES 3 = Goalkeeper Midfielder Striker: the Midfielder and Striker keep theirs, the
  // Independent (robot 2) takes the Goalkeeper the penalised leader leaves.
  EXPECT_EQ(team.roles(), (Roles{-1, kGoalkeeper, kMidfielder, kStriker}));
  for (int r = 2; r <= 4; ++r) {
    EXPECT_EQ(team.out(r).leader, 2);
    EXPECT_FALSE(team.out(r).fallback);
  }
}

TEST(PlayBasedTest, LostLeaderIsReplacedAfterCommTimeoutWithoutAnyRoleChangingOrFallback) {
  TeamHarness team = settled_team(legged());
  score(team);
  team.run(0.1);
  const Roles before = team.roles();
  ASSERT_EQ(before, (Roles{kGoalkeeper, kIndependent, kMidfielder, kStriker}));
  team.isolate(1);  // its radio dies; it stays on the field
  bool took_over = false;
  for (int tick = 0; tick < 200; ++tick) {
    team.tick();
    for (int r = 2; r <= 4; ++r) {
      ASSERT_FALSE(team.out(r).fallback) << "robot " << r << " at " << team.now();
      ASSERT_EQ(team.out(r).role, before[static_cast<std::size_t>(r - 1)]) << "robot " << r;
    }
    took_over = took_over || team.out(2).leader == 2;
  }
  EXPECT_TRUE(took_over);
  for (int r = 2; r <= 4; ++r) EXPECT_EQ(team.out(r).leader, 2);
  EXPECT_EQ(team.out(2).play, kPressure);
  // Robot 1 hears nobody: it knows it is cut off and runs the default play by the rule.
  EXPECT_TRUE(team.out(1).fallback);
  EXPECT_EQ(team.out(1).play, kBalanced);
  EXPECT_EQ(team.out(1).role, kGoalkeeper);
}

TEST(PlayBasedTest, TakeoverWaitsForCommTimeout) {
  TeamHarness team = settled_team(legged());
  team.isolate(1);
  team.run(0.9);  // less than COMM_TIMEOUT (1 s) since robot 1 was last heard
  EXPECT_EQ(team.out(2).leader, 1);
  EXPECT_FALSE(team.out(1).fallback);
  team.run(0.2);
  EXPECT_EQ(team.out(2).leader, 2);
  EXPECT_TRUE(team.out(1).fallback);
}

TEST(PlayBasedTest, OutageFallsBackToTheRuleRolesConsistentlyAndRecoversAtTheNextBroadcast) {
  TeamHarness team = settled_team(legged());
  score(team);
  team.run(0.1);
  ASSERT_EQ(team.roles(), (Roles{kGoalkeeper, kIndependent, kMidfielder, kStriker}));
  team.set_all_links(false);
  team.run(0.9);
  for (int r = 1; r <= 4; ++r) EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
  team.run(0.2);
  // Nobody hears anybody: every robot, the leader included, runs Balanced by rank.
  for (int r = 1; r <= 4; ++r) {
    EXPECT_TRUE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kBalanced);
    EXPECT_EQ(team.out(r).leader, -1);
  }
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kMidfielder, kStriker}));
  // A penalty during the outage: each robot applies the rule to the game controller's list alone
  // and they still agree (Balanced ROLES 3 = Goalkeeper Defender Striker, by rank).
  team.set_active({1, 3, 4});
  team.tick();
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, -1, kDefender, kStriker}));

  team.set_active({1, 2, 3, 4});
  team.set_all_links(true);
  team.run(0.05);
  // Robot 1 leads again from the fallback assignment everyone ran, re-selects Pressure and
  // reallocates role-preservingly from there; the others leave fallback at its broadcast.
  for (int r = 1; r <= 4; ++r) {
    EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, 1);
    EXPECT_EQ(team.out(r).play, kPressure);
  }
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kIndependent, kMidfielder, kStriker}));
}

TEST(PlayBasedTest, LeaderAfterAnOutageStartsFromTheFallbackEveryoneRan) {
  TeamHarness team = settled_team(legged());
  score(team);
  team.run(0.1);
  // A penalty and a return leave an assignment that is not the rank order: robot 2 took the
  // Goalkeeper while robot 1 was out, robot 1 came back as the Independent.
  team.set_active({2, 3, 4});
  team.run(0.1);
  team.set_active({1, 2, 3, 4});
  team.run(0.1);
  ASSERT_EQ(team.roles(), (Roles{kIndependent, kGoalkeeper, kMidfielder, kStriker}));
  team.set_all_links(false);
  team.run(1.2);
  ASSERT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kMidfielder, kStriker}));
  team.set_all_links(true);
  team.run(0.05);
  // What the robots ran when the leader came back was the fallback, so that is what the leader
  // preserves: only robot 2 moves (Defender to Independent). Starting from the assignment before
  // the outage would have moved robots 1 and 2 both.
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kIndependent, kMidfielder, kStriker}));
}

TEST(PlayBasedTest, FallbackAndRecoveryAreReportedWithTheirReasons) {
  TeamHarness team = settled_team(legged());
  team.isolate(3);
  bool entered = false;
  for (int tick = 0; tick < 150 && !entered; ++tick) {
    team.tick();
    for (const auto& event : team.out(3).events) {
      if (event.kind == EventKind::FallbackEntered) {
        entered = true;
        EXPECT_EQ(event.reason, Reason::Fallback);
        EXPECT_EQ(event.to, kBalanced);
      }
    }
  }
  ASSERT_TRUE(entered);
  team.isolate(3, false);
  bool left = false;
  for (int tick = 0; tick < 10 && !left; ++tick) {
    team.tick();
    for (const auto& event : team.out(3).events) {
      if (event.kind == EventKind::FallbackLeft) {
        left = true;
        EXPECT_EQ(event.reason, Reason::Recovered);
      }
    }
  }
  EXPECT_TRUE(left);
  EXPECT_EQ(team.out(3).leader, 1);
}

// Robot 3 of legged(), hearing robots 1, 2 and 4, fed broadcasts by hand.
class FollowerTest : public ::testing::Test {
 protected:
  FollowerTest()
      : playbook_(legged()), coordinator_(Coordinator::make(playbook_, 3)), evaluator_(playbook_) {
    for (int r : {1, 2, 4}) {
      views_.push_back({r, 0, {}, {}});
      views_.back().features.number = r;
    }
  }

  CoordinationOutput step(double now, std::vector<PlayBroadcast> broadcasts) {
    for (auto& view : views_) view.last_heard = now;
    broadcasts_ = std::move(broadcasts);
    CoordinationInput input;
    input.now = now;
    input.active = active_;
    input.teammates = views_;
    input.broadcasts = broadcasts_;
    evaluator_.update(input.team, now);
    return coordinator_->step(input, evaluator_);
  }

  static PlayBroadcast broadcast(int leader, std::int32_t play, std::int32_t role_of_3,
                                 std::uint32_t epoch, double sent_at) {
    PlayBroadcast b;
    b.leader = leader;
    b.play = play;
    b.role_of_robot.fill(-1);
    b.role_of_robot[0] = kGoalkeeper;
    b.role_of_robot[1] = kDefender;
    b.role_of_robot[2] = static_cast<std::int16_t>(role_of_3);
    b.role_of_robot[3] = kStriker;
    b.epoch = epoch;
    b.sent_at = sent_at;
    return b;
  }

  ir::Playbook playbook_;
  std::unique_ptr<Coordinator> coordinator_;
  ir::PredicateEvaluator evaluator_;
  std::vector<TeammateView> views_;
  std::vector<PlayBroadcast> broadcasts_;
  std::vector<int> active_{1, 2, 3, 4};
};

TEST_F(FollowerTest, AdoptsTheNewestBroadcastAndIgnoresOlderOnes) {
  CoordinationOutput out = step(1.0, {broadcast(1, kPressure, kMidfielder, 5, 0.99)});
  EXPECT_EQ(out.play, kPressure);
  EXPECT_EQ(out.role, kMidfielder);
  EXPECT_EQ(out.leader, 1);
  EXPECT_FALSE(out.fallback);
  // A delayed older one (an earlier epoch and sent_at) changes nothing.
  out = step(1.01, {broadcast(1, kBalanced, kIndependent, 4, 0.90)});
  EXPECT_EQ(out.play, kPressure);
  EXPECT_EQ(out.role, kMidfielder);
  // Newer ones win even when they arrive together with older ones, in any order.
  out = step(1.02, {broadcast(1, kBalanced, kStriker, 6, 1.015),
                    broadcast(1, kPressure, kMidfielder, 5, 1.0)});
  EXPECT_EQ(out.play, kBalanced);
  EXPECT_EQ(out.role, kStriker);
}

TEST_F(FollowerTest, PrefersTheLeaderItWouldElectAndIgnoresMalformedBroadcasts) {
  step(1.0, {broadcast(1, kPressure, kMidfielder, 5, 0.99)});
  // Robot 2 does not hear robot 1 and believes it leads; robot 3 hears robot 1 and stays with it.
  CoordinationOutput out = step(1.1, {broadcast(2, kBalanced, kIndependent, 9, 1.09)});
  EXPECT_EQ(out.leader, 1);
  EXPECT_EQ(out.role, kMidfielder);
  PlayBroadcast garbled = broadcast(1, kBalanced, kIndependent, 7, 1.15);
  garbled.play = 42;
  out = step(1.2, {garbled});
  EXPECT_EQ(out.play, kPressure);
  garbled = broadcast(1, kBalanced, kIndependent, 7, 1.15);
  garbled.role_of_robot[0] = 99;
  out = step(1.2, {garbled});
  EXPECT_EQ(out.play, kPressure);
}

// COMM_TIMEOUT is inclusive: a teammate last heard exactly COMM_TIMEOUT ago is still heard. Robot
// 3 last heard robots 1 and 2 at once: exactly COMM_TIMEOUT later it still follows robot 1; any
// later, the two lower-numbered robots are lost, and robot 3 leads.
TEST_F(FollowerTest, ATeammateHeardExactlyCommTimeoutAgoIsStillHeard) {
  step(1.0, {broadcast(1, kPressure, kMidfielder, 5, 0.99)});
  const double timeout = playbook_.comm_timeout;
  const auto step_with_1_and_2_last_heard_at = [&](double now, double heard) {
    for (auto& view : views_) view.last_heard = view.number < 3 ? heard : now;
    CoordinationInput input;
    input.now = now;
    input.active = active_;
    input.teammates = views_;
    evaluator_.update(input.team, now);
    return coordinator_->step(input, evaluator_);
  };
  CoordinationOutput out = step_with_1_and_2_last_heard_at(1.0 + timeout, 1.0);
  EXPECT_EQ(out.leader, 1) << "robots 1 and 2 heard exactly COMM_TIMEOUT ago";
  out = step_with_1_and_2_last_heard_at(1.01 + timeout, 1.0);
  EXPECT_EQ(out.leader, 3) << "robots 1 and 2 heard longer ago than COMM_TIMEOUT";
}

TEST_F(FollowerTest, RobotTheBroadcastLeavesOutPredictsItsRoleAndHasNoneOffTheField) {
  // Robot 3 has just come back: the leader's broadcast (Balanced ROLES 3 for robots 1, 2, 4)
  // still gives it no role. ROLES 4 keeps the other three and leaves it the Midfielder.
  PlayBroadcast before = broadcast(1, kBalanced, -1, 5, 0.99);
  before.role_of_robot[3] = kStriker;
  CoordinationOutput out = step(1.0, {before});
  EXPECT_EQ(out.role, kMidfielder);
  active_ = {1, 2, 4};
  out = step(1.01, {});
  EXPECT_EQ(out.role, -1);  // off the field: no role
  ASSERT_EQ(out.events.size(), 1U);
  EXPECT_EQ(out.events[0].reason, Reason::TeamChanged);
}

// --- A fixed leader (LEADER n): McMillen & Veloso's literal scheme, without takeover.

ir::Playbook with_fixed_leader(int leader) {
  ir::Playbook playbook = legged();
  playbook.fixed_leader = leader;
  return playbook;
}

// No robot but `leader` leads or broadcasts at this tick.
void expect_only_leader_leads(const TeamHarness& team, int leader) {
  for (int r = 1; r <= team.size(); ++r) {
    if (r == leader) continue;
    EXPECT_NE(team.out(r).leader, r) << "robot " << r << " leads";
    EXPECT_FALSE(team.out(r).broadcast.has_value()) << "robot " << r << " broadcasts";
  }
}

TEST(PlayBasedTest, FixedLeadersSilencePutsEveryoneElseInTheDefaultPlayUntilItIsHeardAgain) {
  // Robot 3 leads although robots 1 and 2 are lower-numbered.
  TeamHarness team = settled_team(with_fixed_leader(3));
  score(team);
  team.run(0.1);
  for (int r = 1; r <= 4; ++r) {
    EXPECT_EQ(team.out(r).leader, 3) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kPressure) << "robot " << r;
  }
  expect_only_leader_leads(team, 3);

  team.isolate(3);
  // Its last broadcast stands for COMM_TIMEOUT (1 s)...
  for (int tick = 0; tick < 90; ++tick) {
    team.tick();
    expect_only_leader_leads(team, 3);
  }
  for (int r : {1, 2, 4}) {
    EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kPressure) << "robot " << r;
  }
  // ...and within a decision tick after it every other robot runs the default play by the rule,
  // with no leader: nobody takes over. Robot 3 leads on, on its own.
  for (int tick = 0; tick < 11; ++tick) {
    team.tick();
    expect_only_leader_leads(team, 3);
  }
  for (int r : {1, 2, 4}) {
    EXPECT_TRUE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kBalanced) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, -1) << "robot " << r;
  }
  EXPECT_EQ(team.out(3).leader, 3);
  EXPECT_FALSE(team.out(3).fallback);
  EXPECT_EQ(team.out(3).play, kPressure);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kMidfielder, kStriker}));
  team.run(2);
  expect_only_leader_leads(team, 3);
  for (int r : {1, 2, 4}) EXPECT_TRUE(team.out(r).fallback) << "robot " << r;

  // Heard again: its next broadcast (within a broadcast period) brings everyone back.
  team.isolate(3, false);
  team.run(0.27);
  for (int r = 1; r <= 4; ++r) {
    EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, 3) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kPressure) << "robot " << r;
  }
}

TEST(PlayBasedTest, FixedLeaderOffTheFieldIsNotReplacedAndLeadsAgainWhenItReturns) {
  TeamHarness team = settled_team(with_fixed_leader(1));
  team.set_active({2, 3, 4});  // robot 1 is penalised (a crash looks the same, for good)
  for (int tick = 0; tick < 101; ++tick) {
    team.tick();
    expect_only_leader_leads(team, 1);
  }
  EXPECT_FALSE(team.out(1).broadcast.has_value());
  // Balanced ROLES 3 = Goalkeeper Defender Striker, by rank among robots 2, 3 and 4.
  for (int r = 2; r <= 4; ++r) {
    EXPECT_TRUE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, -1) << "robot " << r;
  }
  EXPECT_EQ(team.roles(), (Roles{-1, kGoalkeeper, kDefender, kStriker}));

  team.set_active({1, 2, 3, 4});
  team.run(0.05);
  for (int r = 1; r <= 4; ++r) {
    EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, 1) << "robot " << r;
  }
}

TEST(PlayBasedTest, InAPartitionTheSideCutOffFromTheFixedLeaderFallsBackInsteadOfElecting) {
  const auto partition = [](TeamHarness& team, bool cut) {
    for (int a : {1, 2}) {
      for (int b : {3, 4}) {
        team.set_link(a, b, !cut);
        team.set_link(b, a, !cut);
      }
    }
  };
  // The election: robot 3 leads robots 3 and 4.
  TeamHarness elected = settled_team(legged());
  partition(elected, true);
  elected.run(1.1);
  EXPECT_EQ(elected.out(3).leader, 3);
  EXPECT_EQ(elected.out(4).leader, 3);

  // LEADER 1: robots 3 and 4 run the default play, and nobody but robot 1 ever leads.
  TeamHarness team = settled_team(with_fixed_leader(1));
  score(team);
  team.run(0.1);
  partition(team, true);
  for (int tick = 0; tick < 150; ++tick) {
    team.tick();
    expect_only_leader_leads(team, 1);
  }
  for (int r : {1, 2}) {
    EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, 1) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kPressure) << "robot " << r;
  }
  for (int r : {3, 4}) {
    EXPECT_TRUE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, -1) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kBalanced) << "robot " << r;
  }
  // Healed: robot 1's next broadcast brings robots 3 and 4 back.
  partition(team, false);
  team.run(0.27);
  for (int r = 1; r <= 4; ++r) {
    EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    EXPECT_EQ(team.out(r).leader, 1) << "robot " << r;
    EXPECT_EQ(team.out(r).play, kPressure) << "robot " << r;
  }
}

TEST_F(FollowerTest, IgnoresBroadcastsFromARobotOffTheField) {
  // Robot 1 has crashed, and its radio still repeats its last broadcast: it decides nothing.
  active_ = {2, 3, 4};
  const CoordinationOutput out = step(1.0, {broadcast(1, kPressure, kMidfielder, 5, 0.99)});
  EXPECT_TRUE(out.fallback);
  EXPECT_EQ(out.play, kBalanced);
}

TEST_F(FollowerTest, UnderAFixedLeaderFollowsOnlyItsBroadcasts) {
  playbook_.fixed_leader = 2;
  coordinator_ = Coordinator::make(playbook_, 3);
  CoordinationOutput out = step(1.0, {broadcast(1, kPressure, kMidfielder, 5, 0.99)});
  EXPECT_TRUE(out.fallback) << "robot 1 does not lead under LEADER 2";
  out = step(1.01, {broadcast(2, kPressure, kMidfielder, 5, 1.0)});
  EXPECT_FALSE(out.fallback);
  EXPECT_EQ(out.leader, 2);
  EXPECT_EQ(out.role, kMidfielder);
  out = step(1.02, {broadcast(1, kBalanced, kIndependent, 9, 1.015)});
  EXPECT_EQ(out.leader, 2);
  EXPECT_EQ(out.play, kPressure);
}

TEST(PlayBasedTest, CoachForcedPlayHoldsUntilItsEndThenSelectionResumes) {
  TeamHarness team = settled_team(legged());
  for (int r = 1; r <= 4; ++r) team.coordinator(r).force_play(kPressure, team.now() + 2);
  team.tick();
  ASSERT_FALSE(team.out(1).events.empty());
  EXPECT_EQ(team.out(1).events[0].kind, EventKind::PlayChanged);
  EXPECT_EQ(team.out(1).events[0].reason, Reason::Forced);
  team.run(1.5);
  // Pressure does not apply (no goal scored), yet the leader holds it while forced.
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, kPressure);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kIndependent, kMidfielder, kStriker}));
  team.run(1.0);
  for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, kBalanced);
  EXPECT_EQ(team.roles(), (Roles{kGoalkeeper, kDefender, kMidfielder, kStriker}));
  EXPECT_THROW(team.coordinator(1).force_play(2, 0), std::out_of_range);
}

TEST(PlayBasedTest, FixedRobotKeepsItsRoleAndDoesNotCountTowardsK) {
  PlaybookBuilder b(4, ir::Scheme::PlayBased);
  b.predicate("scored", testing::scored())
      .role("Goalkeeper", testing::minus_distance_to_our_goal(), ir::Behavior::KeepGoal)
      .role("Defender", testing::minus_distance_to_our_goal())
      .role("Striker", testing::utility_of(ir::Feature::SelfX))
      .fixed(1, "Goalkeeper")
      .play_roles("Base", 1, {},
                  {{"Striker"}, {"Defender", "Striker"}, {"Defender", "Striker", "Striker"}})
      .play_roles("Push", 2, {{"scored"}},
                  {{"Striker"}, {"Striker", "Striker"}, {"Striker", "Striker", "Striker"}})
      .default_play("Base");
  TeamHarness team(b.build());
  team.run(0.1);
  // Robot 1 is never assigned: robots 2..4 share ROLES 3 (robot 2 nearest our goal defends).
  EXPECT_EQ(team.roles(), (Roles{0, 1, 2, 2}));
  EXPECT_EQ(team.out(1).leader, 1);
  score(team);
  team.run(0.1);
  EXPECT_EQ(team.roles(), (Roles{0, 2, 2, 2}));
  // The goalkeeper's penalty leaves k = 3: no reallocation, only a new leader.
  team.set_active({2, 3, 4});
  for (int tick = 0; tick < 10; ++tick) {
    team.tick();
    for (int r = 2; r <= 4; ++r) EXPECT_FALSE(team.out(r).has(EventKind::RoleChanged));
  }
  EXPECT_EQ(team.roles(), (Roles{-1, 2, 2, 2}));
  EXPECT_EQ(team.out(3).leader, 2);
  team.set_active({1, 2, 3, 4});
  team.run(0.1);
  EXPECT_EQ(team.roles(), (Roles{0, 2, 2, 2}));
}

// A random playbook: team_size 2..8, perhaps a FIXED last robot, four plays whose ROLES rows
// draw from four roles, so that plays share roles and repeat them.
ir::Playbook random_playbook(Random& random) {
  const int team_size = 2 + static_cast<int>(random.below(7));
  const bool has_fixed = random.chance(0.5);
  PlaybookBuilder b(team_size, ir::Scheme::PlayBased);
  b.role("Keeper", testing::minus_distance_to_our_goal())
      .role("R1", testing::minus(ir::Feature::TimeToBall))
      .role("R2", testing::utility_of(ir::Feature::SelfX))
      .role("R3", testing::utility_of(ir::Feature::SelfY))
      .role("R4", testing::minus_distance_to_our_goal());
  if (has_fixed) b.fixed(team_size, "Keeper");
  const int assignable = team_size - (has_fixed ? 1 : 0);
  const char* const names[] = {"R1", "R2", "R3", "R4"};
  for (int p = 0; p < 4; ++p) {
    std::vector<std::vector<std::string>> rows;
    for (int k = 1; k <= assignable; ++k) {
      std::vector<std::string> row;
      for (int i = 0; i < k; ++i) row.push_back(names[random.below(4)]);
      rows.push_back(row);
    }
    b.play_roles("P" + std::to_string(p), 1 + p, {}, rows);
  }
  b.default_play("P0");
  return b.build();
}

// The role-preservation guarantee of McMillen & Veloso §3.4 for one allocation from `before`
// to `after` with `assignable` the active assignable robots: every robot whose role is still in
// the new play keeps it (as far as the role repeats), and the roles handed out are exactly
// ROLES k of the new play.
void expect_preserving(const ir::Playbook& playbook, const PlayBroadcast& before,
                       const PlayBroadcast& after, RobotSet assignable, int step) {
  const auto k = static_cast<std::size_t>(assignable.size());
  ASSERT_GT(k, 0U);
  std::vector<std::int32_t> wanted =
      playbook.plays[static_cast<std::size_t>(after.play)].roles_for_count[k - 1];
  std::vector<std::int32_t> given;
  for (int r : assignable) given.push_back(after.role_of_robot[static_cast<std::size_t>(r - 1)]);
  std::vector<std::int32_t> sorted_wanted = wanted;
  std::sort(sorted_wanted.begin(), sorted_wanted.end());
  std::sort(given.begin(), given.end());
  ASSERT_EQ(given, sorted_wanted) << "step " << step;
  for (std::int32_t role = 0; role < static_cast<std::int32_t>(playbook.roles.size()); ++role) {
    long held = 0, kept = 0;
    for (int r : assignable) {
      const auto i = static_cast<std::size_t>(r - 1);
      held += before.role_of_robot[i] == role;
      kept += before.role_of_robot[i] == role && after.role_of_robot[i] == role;
    }
    const long repeats = std::count(wanted.begin(), wanted.end(), role);
    ASSERT_EQ(kept, std::min(held, repeats)) << "step " << step << ", role " << role;
  }
  for (int r = 1; r <= playbook.team_size; ++r) {
    const auto i = static_cast<std::size_t>(r - 1);
    if (!playbook.fixed.empty() && r == playbook.fixed[0].robot) {
      ASSERT_EQ(after.role_of_robot[i], playbook.fixed[0].role) << "step " << step;
    } else if (!assignable.contains(r)) {
      ASSERT_EQ(after.role_of_robot[i], -1) << "step " << step;
    }
  }
}

TEST(PlayBasedTest, RolePreservationHoldsOverRandomSequencesOfPlayAndTeamChanges) {
  Random random = Random::stream(7, "play-based-preservation");
  for (int trial = 0; trial < 40; ++trial) {
    const ir::Playbook playbook = random_playbook(random);
    const int n = playbook.team_size;
    RobotSet fixed;
    for (const auto& f : playbook.fixed) fixed.insert(f.robot);
    auto leader = Coordinator::make(playbook, 1);
    ir::PredicateEvaluator evaluator(playbook);
    std::vector<TeammateView> views;
    for (int r = 2; r <= n; ++r) views.push_back({r, 0, {}, {}});
    std::vector<int> active;
    for (int r = 1; r <= n; ++r) active.push_back(r);

    std::optional<PlayBroadcast> last;
    RobotSet last_assignable;
    std::int32_t current = -1;
    for (int step = 0; step < 200; ++step) {
      const double now = step * testing::kTick;
      bool play_change = false;
      if (random.chance(0.2)) {
        const auto play = static_cast<std::int32_t>(random.below(4));
        play_change = current >= 0 && play != current;
        leader->force_play(play, std::numeric_limits<double>::infinity());
      }
      if (random.chance(0.15)) {
        active = {1};
        for (int r = 2; r <= n; ++r) {
          if (random.chance(0.6)) active.push_back(r);
        }
      }
      for (auto& view : views) {
        view.last_heard = now;
        view.features.position = {random.uniform(-3, 3), random.uniform(-2, 2)};
        view.features.time_to_ball = random.uniform(0, 5);
      }
      CoordinationInput input;
      input.now = now;
      input.active = active;
      input.teammates = views;
      input.team.field_length = 6;
      input.self.position = {random.uniform(-3, 3), random.uniform(-2, 2)};
      evaluator.update(input.team, now);
      const CoordinationOutput out = leader->step(input, evaluator);
      ASSERT_EQ(out.leader, 1);
      const RobotSet assignable = RobotSet::of(active, n) - fixed;
      const bool team_change = last.has_value() && assignable != last_assignable;
      // Every change of play or team is broadcast at once...
      if (play_change || team_change || !last) {
        ASSERT_TRUE(out.broadcast.has_value()) << "trial " << trial << ", step " << step;
      }
      if (out.broadcast) {
        if (last && out.broadcast->epoch != last->epoch) {
          // ...and the assignment changes only on one, role-preservingly.
          ASSERT_TRUE(out.broadcast->play != last->play || team_change)
              << "trial " << trial << ", step " << step;
          expect_preserving(playbook, *last, *out.broadcast, assignable, step);
        } else if (last) {
          ASSERT_EQ(out.broadcast->role_of_robot, last->role_of_robot);
        }
        last = out.broadcast;
        last_assignable = assignable;
      }
      current = out.play;
      ASSERT_EQ(out.role, last->role_of_robot[0]);
    }
  }
}

}  // namespace
}  // namespace huddle::sim::coord
