// One agent's tick as its team sees it: the team frame, standing still when the game is stopped,
// the radio's rate, coordination through the inbox, and the coach's commands.
#include "sim/agent/agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>

#include "sim/physics/profile.h"
#include "tests/sim/agent/agent_test_support.h"

namespace huddle::sim::agent {
namespace {

using Eigen::Vector2d;
using testing::compile;
using testing::config;
using testing::Game;
using testing::observation;
using testing::Radio;

constexpr double kPi = std::numbers::pi;
constexpr double kTick = 0.01;  // s, the match runner's agent step

const char* const kSolo = R"(
TEAM 1
PLAY Solo
ROLES 1 Attacker
)";

const char* const kPair = R"(
TEAM 2
COMM_TIMEOUT 1
PLAY Pair
ROLES 1 Attacker
ROLES 2 Attacker Defender
)";

// Where the ball sits when a robot at `self` facing `heading` holds it.
Vector2d in_front(const Vector2d& self, double heading) {
  return self + perception::direction(heading) * 0.2;
}

// A lone attacker holding the ball at `self`, facing `heading`: its first Playing tick.
AgentOutput holding_tick(int team, const Vector2d& self, double heading) {
  Agent agent(config(team, 1), compile(kSolo));
  Game game({1});
  return agent.tick(0, observation(0, team, 1, self, heading, in_front(self, heading)), {},
                    game.info);
}

TEST(AgentTest, HomeTeamDribblesTowardsPositiveX) {
  const AgentOutput out = holding_tick(0, {-1.0, -0.2}, 0.0);
  EXPECT_EQ(out.action, ActionType::Dribble);
  EXPECT_TRUE(out.command.dribble);
  EXPECT_GT(out.command.velocity.x(), 0);
}

TEST(AgentTest, AwayTeamAttacksNegativeWorldX) {
  // The mirror image of the home robot above: world (1, 0.2) facing -x.
  const AgentOutput away = holding_tick(1, {1.0, 0.2}, kPi);
  EXPECT_EQ(away.action, ActionType::Dribble);
  EXPECT_LT(away.command.velocity.x(), 0);
  const AgentOutput home = holding_tick(0, {-1.0, -0.2}, 0.0);
  EXPECT_NEAR((away.command.velocity + home.command.velocity).norm(), 0, 1e-9);
  ASSERT_TRUE(away.command.heading && home.command.heading);
  EXPECT_NEAR(std::abs(perception::wrap_angle(*away.command.heading - *home.command.heading)), kPi,
              1e-9);
}

TEST(AgentTest, AwayTeamShootsAtTheGoalAtNegativeWorldX) {
  const AgentOutput out = holding_tick(1, {-1.8, 0.1}, kPi);
  EXPECT_EQ(out.action, ActionType::Shoot);
  EXPECT_TRUE(out.command.kick);
  EXPECT_LT(out.command.kick_direction.x(), 0);
}

// The fidelity issue's item 1: a robot whose ball sits where its dribbler holds it (touching,
// one Box2D slop off) has the ball on both profiles, dribbles it and, in front of their goal,
// shoots. The middle-size robot and ball are larger than an AIBO and its ball, so a control
// distance tuned for the legged field left a middle-size robot at the ball chasing it forever.
TEST(AgentTest, ARobotAtTheBallHasItDribblesAndShootsOnEveryProfile) {
  for (const std::string_view name : physics::profile_names()) {
    SCOPED_TRACE(std::string(name));
    const physics::Profile& profile = *physics::find_profile(name);
    auto tick_at = [&](const Vector2d& self) {
      AgentConfig c = config(0, 1);
      c.robot = profile.robot;
      c.field = profile.field;
      c.ball = profile.ball;
      Agent agent(c, compile(kSolo));
      Game game({1});
      const double touching = profile.robot.radius + profile.ball.radius + 0.005;
      const AgentOutput out = agent.tick(
          0, observation(0, 0, 1, self, 0.0, self + Vector2d(touching, 0)), {}, game.info);
      EXPECT_TRUE(agent.status().has_ball);
      EXPECT_TRUE(agent.world_model().report().has_ball);
      return out;
    };
    // In our own end, beyond the shot's range on every profile (legged 2.4 m, midsize 9.5 m).
    const AgentOutput far = tick_at({-profile.field.length / 2 + 1.0, -0.2});
    EXPECT_EQ(far.action, ActionType::Dribble);
    EXPECT_TRUE(far.command.dribble);
    EXPECT_GT(far.command.velocity.x(), 0);
    const AgentOutput near_goal = tick_at({profile.field.length / 2 - 1.0, 0.1});
    EXPECT_EQ(near_goal.action, ActionType::Shoot);
    EXPECT_TRUE(near_goal.command.kick);
    EXPECT_GT(near_goal.command.kick_direction.x(), 0);
  }
}

TEST(AgentTest, StatusIsInWorldCoordinates) {
  Agent agent(config(1, 1), compile(kSolo));
  Game game({1});
  agent.tick(0, observation(0, 1, 1, {1.0, 0.5}, 2.0, Vector2d(2.0, -1.0)), {}, game.info);
  EXPECT_NEAR((agent.status().pose.position - Vector2d(1.0, 0.5)).norm(), 0, 1e-12);
  EXPECT_NEAR(perception::wrap_angle(agent.status().pose.heading - 2.0), 0, 1e-12);
  EXPECT_TRUE(agent.status().ball_known);
  EXPECT_NEAR((agent.status().ball - Vector2d(2.0, -1.0)).norm(), 0, 1e-3);
  // Its belief is in its team frame: the same ball, turned half a circle.
  EXPECT_NEAR((agent.world_model().ball().position - Vector2d(-2.0, 1.0)).norm(), 0, 1e-3);
}

TEST(AgentTest, ChasesABallItSees) {
  Agent agent(config(0, 1), compile(kSolo));
  Game game({1});
  const AgentOutput out =
      agent.tick(0, observation(0, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
  EXPECT_EQ(out.action, ActionType::Chase);
  EXPECT_GT(out.command.velocity.x(), 0);
  EXPECT_EQ(testing::role_name(agent), "Attacker");
}

TEST(AgentTest, SeeksABallItHasNeverSeen) {
  Agent agent(config(0, 1), compile(kSolo));
  Game game({1});
  const AgentOutput out =
      agent.tick(0, observation(0, 0, 1, {-1, 0}, 0, std::nullopt), {}, game.info);
  EXPECT_EQ(out.action, ActionType::Seek);
  EXPECT_NE(out.command.turn_rate, 0);
}

TEST(AgentTest, StandsStillWhenTheGameIsStopped) {
  for (GamePhase phase : {GamePhase::Kickoff, GamePhase::GoalScored, GamePhase::HalfTime,
                          GamePhase::Timeout, GamePhase::FullTime}) {
    Agent agent(config(0, 1), compile(kSolo));
    Game game({1}, phase);
    const AgentOutput out =
        agent.tick(0, observation(0, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
    EXPECT_EQ(out.action, ActionType::Stand);
    EXPECT_EQ(out.command, MotionCommand{});
    // It still believes and talks: teammates keep hearing it through a stoppage.
    EXPECT_TRUE(agent.status().ball_known);
    EXPECT_TRUE(out.message.has_value());
  }
}

TEST(AgentTest, StandsStillWhenOffTheField) {
  Agent agent(config(0, 2), compile(kPair));
  Game game({1});  // robot 2 is penalised
  const AgentOutput out =
      agent.tick(0, observation(0, 0, 2, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
  EXPECT_EQ(out.action, ActionType::Stand);
  EXPECT_EQ(out.command.velocity, Vector2d::Zero());
  EXPECT_EQ(agent.status().role, -1);
}

TEST(AgentTest, BroadcastsAtTheRadiosRate) {
  Agent agent(config(0, 1), compile(kSolo));
  Game game({1});
  int messages = 0;
  for (int i = 0; i < 200; ++i) {  // 2 s
    const double now = i * kTick;
    const AgentOutput out =
        agent.tick(now, observation(now, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
    if (out.message) ++messages;
  }
  EXPECT_EQ(messages, 20);
}

TEST(AgentTest, MessageCarriesWhatTheRobotBelievesAndDoes) {
  Agent agent(config(0, 1), compile(kSolo));
  Game game({1});
  const AgentOutput out =
      agent.tick(0, observation(0, 0, 1, {-1, 0.5}, 0, Vector2d(0.5, 0.3)), {}, game.info);
  ASSERT_TRUE(out.message);
  const TeamMessage& m = *out.message;
  EXPECT_EQ(m.report.sender, 1);
  EXPECT_NEAR((m.report.pose.position - Vector2d(-1, 0.5)).norm(), 0, 1e-12);
  EXPECT_TRUE(m.report.ball_seen);
  EXPECT_EQ(m.role, agent.status().role);
  EXPECT_EQ(m.action, ActionType::Chase);
  EXPECT_GT(m.time_to_ball, 0);
  EXPECT_EQ(m.playbook_epoch, 0u);
  // A lone robot leads and carries its play broadcast.
  ASSERT_TRUE(m.play.has_value());
  EXPECT_EQ(m.play->leader, 1);
}

// Two home robots exchanging messages over a lossless radio for `seconds`.
struct Pair {
  Agent one{config(0, 1), compile(kPair)};
  Agent two{config(0, 2), compile(kPair)};
  Radio radio;
  Game game{{1, 2}};
  double now = 0;

  void run(double seconds, bool deliver_to_two = true) {
    const int ticks = static_cast<int>(std::lround(seconds / kTick));
    for (int i = 0; i < ticks; ++i) {
      radio.deliver();
      const auto inbox_one = radio.inbox(0, 1);
      const auto inbox_two = deliver_to_two ? radio.inbox(0, 2) : std::vector<Envelope>{};
      const AgentOutput a = one.tick(now, observation(now, 0, 1, {-2.0, 0}, 0, Vector2d(1.0, 0.5)),
                                     inbox_one, game.info);
      const AgentOutput b = two.tick(now, observation(now, 0, 2, {0.0, 0}, 0, Vector2d(1.0, 0.5)),
                                     inbox_two, game.info);
      radio.send(0, 1, now, a.message);
      radio.send(0, 2, now, b.message);
      now += kTick;
    }
  }
};

TEST(AgentTest, FollowerAdoptsTheLeadersAssignmentThroughTheRadio) {
  Pair pair;
  pair.run(0.5);
  EXPECT_EQ(pair.one.status().leader, 1);
  EXPECT_EQ(pair.two.status().leader, 1);
  EXPECT_FALSE(pair.two.status().fallback);
  EXPECT_EQ(pair.two.status().play, pair.one.status().play);
  // Both roles of ROLES 2 are filled, one each.
  EXPECT_NE(testing::role_name(pair.one), testing::role_name(pair.two));
}

TEST(AgentTest, RobotThatHearsNothingFallsBackToTheDefaultPlay) {
  Pair pair;
  pair.run(1.5, /*deliver_to_two=*/false);
  EXPECT_TRUE(pair.two.status().fallback);
  EXPECT_EQ(pair.two.status().leader, -1);
}

TEST(AgentTest, IgnoresMessagesFromTheOtherTeamAndGarbledOnes) {
  Agent listener(config(0, 2), compile(kPair));
  Agent leader(config(0, 1), compile(kPair));
  Game game({1, 2});
  // The leader needs to hear a teammate to lead: give it one message from robot 2 first.
  const AgentOutput hello =
      listener.tick(0, observation(0, 0, 2, {0, 0}, 0, std::nullopt), {}, game.info);
  Envelope from_two;
  from_two.sender = {0, 2};
  from_two.payload = *hello.message;
  const AgentOutput lead = leader.tick(0.01, observation(0.01, 0, 1, {-2, 0}, 0, std::nullopt),
                                       std::span<const Envelope>(&from_two, 1), game.info);
  ASSERT_TRUE(lead.message && lead.message->play);

  Envelope foreign;
  foreign.sender = {1, 1};  // same number, other team
  foreign.payload = *lead.message;
  Envelope garbled;
  garbled.sender = {0, 1};
  garbled.payload = *lead.message;
  garbled.payload.report.sender = 2;  // claims to be the receiver itself
  const Envelope both[] = {foreign, garbled};
  for (int i = 0; i < 5; ++i) {
    const double now = 0.02 + i * kTick;
    listener.tick(now, observation(now, 0, 2, {0, 0}, 0, std::nullopt), both, game.info);
  }
  EXPECT_NE(listener.status().leader, 1);
  EXPECT_FALSE(listener.world_model().teammates()[0].reported);

  Envelope genuine;
  genuine.sender = {0, 1};
  genuine.payload = *lead.message;
  listener.tick(0.1, observation(0.1, 0, 2, {0, 0}, 0, std::nullopt),
                std::span<const Envelope>(&genuine, 1), game.info);
  EXPECT_EQ(listener.status().leader, 1);
}

TEST(AgentTest, IgnoresAssignmentsMadeForAnotherPlaybook) {
  Pair pair;
  pair.run(0.3);
  ASSERT_EQ(pair.two.status().leader, 1);
  // Robot 2 alone gets the coach's new playbook: robot 1's broadcasts index the old one.
  pair.two.replace_playbook(compile(kPair));
  pair.run(1.5);
  EXPECT_TRUE(pair.two.status().fallback);
  EXPECT_EQ(pair.two.status().playbook_epoch, 1u);
  // Once robot 1 has it too, they agree again.
  pair.one.replace_playbook(compile(kPair));
  pair.run(0.5);
  EXPECT_FALSE(pair.two.status().fallback);
  EXPECT_EQ(pair.two.status().leader, 1);
}

const char* const kCalmOrBold = R"(
TEAM 1
DEFAULT Calm
PLAY Calm
ROLES 1 Defender
WEIGHT 1
PLAY Bold
APPLICABLE losing
ROLES 1 Striker
WEIGHT 2
)";

TEST(AgentTest, ForcedPlayHoldsThroughTheTimeoutAndForItsHoldAfterwards) {
  auto playbook = compile(kCalmOrBold);
  Agent agent(config(0, 1), playbook);
  Game playing({1});
  Game timeout({1}, GamePhase::Timeout);
  double now = 0;
  auto tick = [&](const Game& game) {
    const AgentOutput out =
        agent.tick(now, observation(now, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
    now += kTick;
    return out;
  };
  for (int i = 0; i < 50; ++i) tick(playing);
  EXPECT_EQ(testing::play_name(agent), "Calm");

  agent.force_play(testing::play_index(*playbook, "Bold"), /*hold_seconds=*/5.0);
  bool forced_event = false;
  for (int i = 0; i < 1000; ++i) {  // a 10 s timeout
    const AgentOutput out = tick(timeout);
    for (const coord::CoordinationEvent& e : out.events) {
      if (e.kind == coord::EventKind::PlayChanged && e.reason == coord::Reason::Forced) {
        forced_event = true;
      }
    }
  }
  EXPECT_TRUE(forced_event);
  EXPECT_EQ(testing::play_name(agent), "Bold");
  EXPECT_EQ(testing::role_name(agent), "Striker");
  for (int i = 0; i < 400; ++i) tick(playing);  // 4 s of play: still held
  EXPECT_EQ(testing::play_name(agent), "Bold");
  for (int i = 0; i < 200; ++i) tick(playing);  // past the hold: not applicable, so Calm
  EXPECT_EQ(testing::play_name(agent), "Calm");
}

TEST(AgentTest, NewWeightsKeepACoachsForcedPlayWaitingOrRunning) {
  auto playbook = compile(kCalmOrBold);
  Agent agent(config(0, 1), playbook);
  Game playing({1});
  Game timeout({1}, GamePhase::Timeout);
  double now = 0;
  auto run = [&](const Game& game, int ticks) {
    for (int i = 0; i < ticks; ++i, now += kTick) {
      agent.tick(now, observation(now, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
    }
  };
  run(playing, 50);
  ASSERT_EQ(testing::play_name(agent), "Calm");
  const std::vector<double> weights = {3, 4};  // Calm, Bold: not what decides here

  // Forced, then weighted, at one timeout: both hold once play resumes.
  run(timeout, 10);
  agent.force_play(testing::play_index(*playbook, "Bold"));  // held until told otherwise
  agent.set_weights(with_weights(agent.playbook(), weights));
  run(timeout, 100);
  run(playing, 300);
  EXPECT_EQ(testing::play_name(agent), "Bold");
  EXPECT_EQ(agent.playbook().plays[0].weight, 3);

  // Weighted again at a later timeout: the running override carries over too.
  run(timeout, 100);
  agent.set_weights(with_weights(agent.playbook(), weights));
  run(timeout, 100);
  run(playing, 300);
  EXPECT_EQ(testing::play_name(agent), "Bold");

  // A new playbook ends it: Bold is not applicable, so the team goes back to Calm.
  run(timeout, 10);
  agent.replace_playbook(compile(kCalmOrBold));
  run(timeout, 100);
  run(playing, 300);
  EXPECT_EQ(testing::play_name(agent), "Calm");
}

const char* const kTwoPlays = R"(
TEAM 1
DEFAULT Steady
PLAY Steady
ROLES 1 Defender
WEIGHT 1
PLAY Eager
ROLES 1 Striker
WEIGHT 2
)";

TEST(AgentTest, NewWeightsChangeWhichPlayIsSelected) {
  auto playbook = compile(kTwoPlays);
  Agent agent(config(0, 1), playbook);
  Game game({1});
  double now = 0;
  auto run = [&](int ticks) {
    for (int i = 0; i < ticks; ++i, now += kTick) {
      agent.tick(now, observation(now, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
    }
  };
  run(20);
  EXPECT_EQ(testing::play_name(agent), "Eager");
  const double weights[] = {3, 2};  // Steady is the default: Eager must now outweigh 3
  const auto reweighted = with_weights(*playbook, weights);
  agent.set_weights(reweighted);
  run(20);
  EXPECT_EQ(testing::play_name(agent), "Steady");
  EXPECT_EQ(agent.status().playbook_epoch, 0u) << "the same plays and roles: messages still read";
  EXPECT_EQ(agent.playbook().plays[0].weight, 3);
  EXPECT_EQ(&agent.playbook(), reweighted.get()) << "the team's one playbook, shared, not a copy";
  // The shared playbook it was built from is untouched.
  EXPECT_EQ(playbook->plays[0].weight, 1);
  const double wrong[] = {1};
  EXPECT_THROW(with_weights(*playbook, wrong), std::invalid_argument);
  const double not_finite[] = {1, std::numeric_limits<double>::infinity()};
  EXPECT_THROW(with_weights(*playbook, not_finite), std::invalid_argument);
  EXPECT_THROW(agent.set_weights(compile(R"(
TEAM 1
DEFAULT Steady
PLAY Steady
ROLES 1 Defender
)")),
               std::invalid_argument)
      << "another number of plays is another playbook";
}

TEST(AgentTest, NewPlaybookKeepsTheRoleByName) {
  Agent agent(config(0, 1), compile(kSolo));
  Game game({1});
  agent.tick(0, observation(0, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
  ASSERT_EQ(testing::role_name(agent), "Attacker");
  agent.replace_playbook(compile(R"(
TEAM 1
ROLE Sweeper
  BEHAVIOR defend
PLAY Solo
ROLES 1 Attacker
)"));
  EXPECT_EQ(testing::role_name(agent), "Attacker");
  EXPECT_EQ(testing::play_name(agent), "Solo");
  agent.tick(0.01, observation(0.01, 0, 1, {-1, 0}, 0, Vector2d(0.5, 0.3)), {}, game.info);
  EXPECT_EQ(testing::role_name(agent), "Attacker");
}

TEST(AgentTest, RefusesAPlaybookForAnotherTeamSizeAndKeepsItsOwn) {
  Agent agent(config(0, 1), compile(kSolo));
  EXPECT_THROW(agent.replace_playbook(compile(kPair)), std::invalid_argument);
  EXPECT_EQ(agent.playbook().team_size, 1);
  EXPECT_EQ(agent.status().playbook_epoch, 0u);
}

TEST(AgentTest, RejectsBadConfigurations) {
  EXPECT_THROW(Agent(config(0, 1), nullptr), std::invalid_argument);
  EXPECT_THROW(Agent(config(2, 1), compile(kSolo)), std::invalid_argument);
  EXPECT_THROW(Agent(config(0, 2), compile(kSolo)), std::invalid_argument);
  AgentConfig silent = config(0, 1);
  silent.message_rate = 0;
  EXPECT_THROW(Agent(silent, compile(kSolo)), std::invalid_argument);
  Agent agent(config(0, 1), compile(kSolo));
  Game game({1});
  // Another robot's observation is a bug in the caller.
  EXPECT_THROW(agent.tick(0, observation(0, 1, 1, {0, 0}, 0, std::nullopt), {}, game.info),
               std::invalid_argument);
  EXPECT_THROW(agent.force_play(5), std::out_of_range);
}

TEST(AgentTest, RunsEveryExamplePlaybooksScheme) {
  // plays/ has all three schemes; a team of four ticks on each without trouble and gives every
  // robot on the field a role.
  for (const char* file :
       {"cmpack_legged.play", "clockwork_orange_2002.play", "greedy_baseline.play"}) {
    auto playbook = testing::play_file(file);
    std::vector<Agent> team;
    for (int n = 1; n <= 4; ++n) team.emplace_back(config(0, n), playbook);
    Radio radio;
    Game game({1, 2, 3, 4});
    for (int i = 0; i < 150; ++i) {
      const double now = i * kTick;
      radio.deliver();
      for (int n = 1; n <= 4; ++n) {
        const Vector2d self(-2.0 + n * 0.8, n % 2 == 0 ? 0.5 : -0.5);
        const AgentOutput out = team[static_cast<std::size_t>(n - 1)].tick(
            now, observation(now, 0, n, self, 0, Vector2d(0.5, 0.2)), radio.inbox(0, n), game.info);
        ASSERT_TRUE(out.command.velocity.allFinite()) << file;
        radio.send(0, n, now, out.message);
      }
    }
    for (const Agent& agent : team) EXPECT_GE(agent.status().role, 0) << file;
  }
}

}  // namespace
}  // namespace huddle::sim::agent
