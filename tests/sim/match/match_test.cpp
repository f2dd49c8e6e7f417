// Whole matches as a user sees them through the log: the same seed gives the same log byte for
// byte; a network outage sends a team to its default play and it recovers; a lost leader is
// replaced; a penalty makes the team play ROLES k-1; FORBID holds; the coach's calls act and are
// recorded. Halves are a few seconds long (see match_test_support.h) to keep Debug runs short.
//
// The log's format is held against a golden excerpt of a log (testdata/match_log_excerpt.txt,
// the records pretty-printed one member a line), so that a change of the format shows as the
// lines it changes. The simulation itself is pinned by match_trace_test.cpp. After a change of
// the log made on purpose, review the diff and re-record it (its switch is its own,
// tests/golden_file.h):
//   UPDATE_MATCH_LOG_GOLDEN=1 <build>/tests/sim/match/sim_match_test
//       --gtest_filter='MatchLogGoldenTest.*'
#include "sim/match/match.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ir/ir_json.h"
#include "match_test_support.h"
#include "sim/match/metrics.h"
#include "sim/match/record_names.h"
#include "sim/physics/raw_box2d_bench.h"
#include "tests/golden_file.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;

MatchConfig golden_config() {
  MatchConfig config = short_config("cmpack_legged.play", "clockwork_orange_2001.play", 3);
  config.seed = 2005;
  return config;
}

// The golden match's log, played once for the tests that read it.
const std::string& golden_log() {
  static const std::string log = play_to_log(golden_config());
  return log;
}

TEST(MatchDeterminismTest, SameSeedSameLogByteForByte) {
  const std::string& first = golden_log();
  const std::string second = play_to_log(golden_config());
  EXPECT_EQ(first.size(), second.size());
  EXPECT_TRUE(first == second) << "two runs of the same match wrote different logs";

  MatchConfig other = golden_config();
  other.seed = 2006;
  EXPECT_NE(play_to_log(std::move(other)), first) << "the seed changes nothing";
}

// MatchConfig::agents_thread changes where the agents decide, never what: a match with every kind
// of fault, a coach's timeout with a forced play, new weights and a new playbook, and snapshots
// read as a server reads them, writes the same log byte for byte and shows the same snapshots on
// one thread and on two.
TEST(MatchDeterminismTest, TheAgentsThreadPlaysTheSameMatch) {
  const auto play = [](bool agents_thread, std::vector<std::string>& snapshots) {
    MatchConfig config = every_fault_config();
    config.agents_thread = agents_thread;
    StringLogSink sink;
    Match match(std::move(config), &sink);
    CoachCallsAtFiveSeconds coach;
    while (!match.finished()) {
      match.tick();
      if (match.ticks() % 37 == 0) {
        const StateRecord s = match.state();
        std::string line = std::to_string(s.time);
        for (const RobotRecord& r : s.robots) {
          line += " " + r.play + "/" + r.role + "/" + std::to_string(r.leader.value_or(-1)) + "/" +
                  std::to_string(r.belief.x);
        }
        line += " " + std::to_string(s.teams[0].leader.value_or(-1)) +
                std::to_string(s.teams[1].leader.value_or(-1)) + " " +
                std::to_string(s.teams[0].network.delivered);
        snapshots.push_back(line);
      }
      coach(match);
    }
    match.finish();
    return sink.take();
  };
  std::vector<std::string> one_thread;
  std::vector<std::string> two_threads;
  const std::string first = play(false, one_thread);
  const std::string second = play(true, two_threads);
  EXPECT_EQ(first.size(), second.size());
  EXPECT_TRUE(first == second) << "the agents' thread changed the log";
  EXPECT_EQ(one_thread, two_threads) << "the agents' thread changed what a viewer sees";
  EXPECT_NE(first.find("\"action\":\"replace_playbook\""), std::string::npos);
  EXPECT_NE(first.find("\"leader_crash\""), std::string::npos);
}

// A record as a person reviews it: a member a line, and each object of an array of objects (the
// robots, the teams, the regions) on a line of its own.
std::string reviewable(const nlohmann::ordered_json& record) {
  std::string out = "{\n";
  for (auto member = record.begin(); member != record.end(); ++member) {
    out += "  \"" + member.key() + "\": ";
    const nlohmann::ordered_json& value = member.value();
    if (value.is_array() && !value.empty() && value.front().is_object()) {
      out += "[\n";
      for (std::size_t i = 0; i < value.size(); ++i) {
        out += "    " + value[i].dump() + (i + 1 < value.size() ? ",\n" : "\n");
      }
      out += "  ]";
    } else {
      out += value.dump();
    }
    out += std::next(member) != record.end() ? ",\n" : "\n";
  }
  return out + "}\n";
}

// The excerpt: the header, the first state of each phase, the first event of each kind and the
// end record of the pinned match of every fault and coach call.
TEST(MatchLogGoldenTest, TheLogsFormatMatchesTheGoldenExcerpt) {
  StringLogSink sink;
  Match match(every_fault_config(), &sink);
  CoachCallsAtFiveSeconds coach;
  while (!match.finished()) {
    match.tick();
    coach(match);
  }
  match.finish();
  std::istringstream log(sink.take());
  std::string excerpt;
  std::set<std::string> seen;
  for (std::string line; std::getline(log, line);) {
    const nlohmann::ordered_json record = nlohmann::ordered_json::parse(line);
    // One of each: an event by its kind, a state by its phase.
    std::string kind = record["type"];
    if (kind == "event") kind += " " + record["event"].get<std::string>();
    if (kind == "state") kind += " in " + record["phase"].get<std::string>();
    if (!seen.insert(kind).second) continue;
    excerpt += "# the first " + kind + "\n" + reviewable(record);
  }
  EXPECT_TRUE(seen.contains("event coach") && seen.contains("event penalty") &&
              seen.contains("event crash") && seen.contains("end"))
      << "the pinned match must write every kind of record the excerpt is meant to show";
  golden::expect_matches("tests/sim/match/testdata/match_log_excerpt.txt", excerpt,
                         "UPDATE_MATCH_LOG_GOLDEN");
}

// The match benchmark's baseline (bench/match_bench.cpp): a bare Box2D world replaying what a
// recorded match did to its bodies must reproduce the match step by step, contacts included (the
// robots' pushing at the ball is what makes a match's physics dearer than a scripted drive's),
// and recording must not change the match.
TEST(MatchPhysicsReplayTest, ReplayReproducesTheMatchBodiesAndContacts) {
  // Long enough for the robots to reach the ball and each other.
  const MatchConfig config = short_config("cmpack_legged.play", "clockwork_orange_2001.play", 10);
  physics::PhysicsRecording recording;
  physics::PhysicsRecorder recorder(recording, *match_profile(config));
  StringLogSink sink;
  Match match(config, &sink, &recorder);
  match.run();
  EXPECT_TRUE(sink.text() == play_to_log(config)) << "recording changed the match";
  EXPECT_EQ(recording.steps, match.physics_steps());

  const physics::ReplayComparison c = physics::compare_replay(recording);
  EXPECT_EQ(c.steps, match.physics_steps());
  EXPECT_EQ(c.mismatched_steps, 0) << "first mismatch at step " << c.first_mismatch;
  EXPECT_EQ(c.replayed_contacts, c.recorded_contacts);
  EXPECT_GT(c.recorded_contacts, 0U) << "no robot touched anything: nothing was tested";
}

TEST(MatchLogShapeTest, HeaderNamesAndHashesThePlaybooks) {
  const MatchConfig config = golden_config();
  const MatchLog log = read_log(golden_log());
  EXPECT_EQ(log.header.log_version, kLogVersion);
  EXPECT_EQ(log.header.seed, 2005u);
  EXPECT_EQ(log.header.teams[0].name, "cmpack_legged.play");
  EXPECT_EQ(log.header.teams[0].ir_hash, fnv1a64_hex(ir::to_json_text(*config.teams[0].playbook)));
  EXPECT_EQ(log.header.teams[1].scheme, "utility");
  // Every role's REGION as the IR has it, in the roles' order.
  for (std::size_t t = 0; t < 2; ++t) {
    const ir::Playbook& playbook = *config.teams[t].playbook;
    const LogTeam& team = log.header.teams[t];
    ASSERT_EQ(team.regions.size(), playbook.roles.size());
    ASSERT_EQ(team.roles.size(), playbook.roles.size());
    for (std::size_t i = 0; i < playbook.roles.size(); ++i) {
      EXPECT_EQ(team.roles[i], playbook.roles[i].name);
      EXPECT_DOUBLE_EQ(team.regions[i].x0, playbook.roles[i].region.x0) << team.roles[i];
      EXPECT_DOUBLE_EQ(team.regions[i].y0, playbook.roles[i].region.y0) << team.roles[i];
      EXPECT_DOUBLE_EQ(team.regions[i].x1, playbook.roles[i].region.x1) << team.roles[i];
      EXPECT_DOUBLE_EQ(team.regions[i].y1, playbook.roles[i].region.y1) << team.roles[i];
    }
  }
  EXPECT_NE(log.header.configuration_json.find("\"seed\":2005"), std::string::npos);
  ASSERT_TRUE(log.end);
  EXPECT_TRUE(log.end->finished);
  // 10 state records a second of match time: kickoff set-ups, two 3 s halves, the halftime.
  EXPECT_NEAR(static_cast<double>(log.states.size()), log.end->time * 10, 2);
  EXPECT_EQ(log.states.front().robots.size(), 8u);
  EXPECT_FALSE(events_of<event::HalfTime>(log).empty());
  EXPECT_FALSE(events_of<event::FullTime>(log).empty());
  for (std::size_t i = 1; i < log.events.size(); ++i) {
    ASSERT_LE(log.events[i - 1].time, log.events[i].time) << "events out of time order";
  }
}

// --- the decision rate ------------------------------------------------------------------------

// Physics steps at 100 Hz, but a robot sees and decides once per camera frame (legged: 30 Hz,
// frame k at tick floor(k x 100 / 30); middle-size: 25 Hz, every 4th tick) and physics holds its
// command in between; the radio still carries 10 messages a second from each robot.
TEST(MatchDecisionRateTest, AgentsDecideOncePerCameraFrame) {
  for (const auto& [profile, frame_rate] :
       {std::pair<std::string, double>{"legged", 30.0}, {"midsize", 25.0}}) {
    SCOPED_TRACE(profile);
    MatchConfig config =
        short_config("cmpack_legged.play", "clockwork_orange_2001.play", 5, profile);
    Match match(std::move(config));
    ASSERT_DOUBLE_EQ(profile_camera(profile).frame_rate, frame_rate);
    const double steps_per_frame = 1.0 / (frame_rate * match.profile().step_seconds);
    std::vector<std::int64_t> decided_at;  // ticks at which robot 1/2 of the home team decided
    double last_decision = -1;
    while (match.time() < 4.0 - 1e-9) {
      const std::int64_t tick = match.ticks();
      match.tick();
      const double decided = match.agent(physics::RobotId{0, 2}).status().time;
      if (decided != last_decision) {
        decided_at.push_back(tick);
        last_decision = decided;
      }
    }
    EXPECT_EQ(match.ticks(), 400);
    ASSERT_EQ(static_cast<double>(decided_at.size()), 4.0 * frame_rate);
    EXPECT_EQ(match.decisions(), static_cast<std::int64_t>(decided_at.size()));
    for (std::size_t k = 0; k < decided_at.size(); ++k) {
      ASSERT_EQ(decided_at[k], static_cast<std::int64_t>(
                                   std::floor(static_cast<double>(k) * steps_per_frame + 1e-9)))
          << "frame " << k;
    }
  }

  // Still 10 messages a second from every robot: messages go out from decisions only, and the
  // agents' own cap holds.
  const MatchLog log = read_log(play_to_log(golden_config()));
  ASSERT_TRUE(log.end);
  const double expected = 10.0 * 4 * log.end->time;
  for (int team = 0; team < 2; ++team) {
    const auto sent = static_cast<double>(log.end->network[static_cast<std::size_t>(team)].sent);
    EXPECT_NEAR(sent, expected, 0.05 * expected) << "team " << team;
  }
}

// --- faults ------------------------------------------------------------------------------------

TEST(MatchFaultTest, OutageSendsTheTeamToItsDefaultPlayAndItRecovers) {
  MatchConfig config = short_config("cmpack_legged.play", "greedy_baseline.play", 10);
  config.faults.network_outages.push_back({0, 5.0, 8.0, {}});
  const MatchLog log = read_log(play_to_log(std::move(config), 10.0));

  std::set<int> entered;
  std::set<int> left_after;
  for (const auto& e : events_of<event::FallbackEntered>(log)) {
    if (e.team != 0 || e.time < 5.0) continue;
    EXPECT_LT(e.time, 5.0 + 1.0 + 0.1) << "fallback later than COMM_TIMEOUT after the outage";
    EXPECT_EQ(e.to, "Balanced");
    entered.insert(static_cast<int>(e.number));
  }
  EXPECT_EQ(entered, (std::set<int>{1, 2, 3, 4})) << "every robot falls back, the leader too";
  for (const auto& e : events_of<event::FallbackLeft>(log)) {
    if (e.team == 0 && e.time >= 8.0) {
      EXPECT_LT(e.time, 8.0 + 1.0) << "recovery should follow the first broadcast heard";
      left_after.insert(static_cast<int>(e.number));
    }
  }
  EXPECT_EQ(left_after, (std::set<int>{1, 2, 3, 4})) << "every robot recovers after the outage";

  // In the middle of the outage the whole team runs the default play in fallback, with the
  // rule's roles (ROLES 4 of Balanced by number among the active robots); well after it, nobody
  // is in fallback.
  const StateRecord& during = state_at(log, 7.0);
  const char* rule_roles[4] = {"Goalkeeper", "Defender", "Midfielder", "Striker"};
  for (const RobotRecord& r : during.robots) {
    if (r.team != 0) continue;
    EXPECT_TRUE(r.fallback) << "robot " << r.number;
    EXPECT_EQ(r.play, "Balanced");
    EXPECT_EQ(r.role, rule_roles[r.number - 1]) << "robot " << r.number;
    EXPECT_EQ(r.leader.value_or(-1), -1);
  }
  for (const RobotRecord& r : state_at(log, 9.5).robots) {
    if (r.team == 0) {
      EXPECT_FALSE(r.fallback) << "robot " << r.number;
    }
  }
  EXPECT_EQ(events_of<event::NetworkOutageStart>(log).size(), 1u);
  EXPECT_EQ(events_of<event::NetworkOutageEnd>(log).size(), 1u);
  ASSERT_TRUE(log.end);
  EXPECT_GT(log.end->network[0].blacked_out, 0);
  EXPECT_EQ(log.end->network[1].blacked_out, 0) << "the other team's radio is not affected";
}

TEST(MatchFaultTest, ACrashedLeaderIsReplacedByTheNextRobot) {
  MatchConfig config = short_config("cmpack_legged.play", "greedy_baseline.play", 10);
  config.faults.leader_crashes.push_back({0, 5.0});
  const MatchLog log = read_log(play_to_log(std::move(config), 9.5));

  const auto crashes = events_of<event::LeaderCrash>(log);
  ASSERT_EQ(crashes.size(), 1u);
  EXPECT_EQ(crashes[0].number, 1) << "robot 1 led: it is the lowest-numbered";
  EXPECT_EQ(crashes[0].rule, CrashRule::BelievedLeader);
  bool crashed = false;
  for (const auto& e : events_of<event::Crash>(log)) {
    crashed = crashed || (e.team == 0 && e.number == 1);
  }
  EXPECT_TRUE(crashed);

  // Robot 2 takes over within COMM_TIMEOUT (plus a broadcast period), and robots 3 and 4
  // follow it.
  double takeover = -1;
  for (const auto& e : events_of<event::TeamLeaderChange>(log)) {
    if (e.team == 0 && e.time > 5.0 && e.to == 2 && takeover < 0) {
      takeover = e.time;
    }
  }
  ASSERT_GT(takeover, 0) << "robot 2 never led";
  EXPECT_LT(takeover, 5.0 + 1.5);
  const StateRecord& after = state_at(log, 9.0);
  for (const RobotRecord& r : after.robots) {
    if (r.team != 0) continue;
    if (r.number == 1) {
      EXPECT_FALSE(r.active);
    } else {
      EXPECT_EQ(r.leader.value_or(-1), 2) << "robot " << r.number;
      EXPECT_FALSE(r.fallback) << "robot " << r.number;
    }
  }
  const MatchMetrics metrics = compute_metrics(log);
  EXPECT_EQ(metrics.teams[0].leader_changes, 1);
}

// Home robots 3 and 4 hear each other but not robots 1 and 2 from 5 s to 8 s.
void cut_off_robots_3_and_4(MatchConfig& config) {
  net::Outage partition;
  partition.team = 0;
  partition.start = 5.0;
  partition.end = 8.0;
  partition.robots = {3, 4};
  config.faults.network_outages.push_back(partition);
}

TEST(MatchFaultTest, APartitionsTwoLeadersAreReportedAndMergedWhenItHeals) {
  // Robots 3 and 4 of team 0 hear each other but not robots 1 and 2 from 5 s to 8 s: each side
  // elects its lowest-numbered robot, and robot 3 gives way to robot 1 once it hears it again.
  MatchConfig config = short_config("cmpack_legged.play", "greedy_baseline.play", 10);
  cut_off_robots_3_and_4(config);
  const MatchLog log = read_log(play_to_log(std::move(config), 9.5));

  const auto splits = events_of<event::LeadersSplit>(log);
  ASSERT_EQ(splits.size(), 1u);
  EXPECT_EQ(splits[0].team, 0);
  EXPECT_GT(splits[0].time, 5.0);
  EXPECT_LT(splits[0].time, 5.0 + 1.0 + 0.2) << "robot 3 leads once robot 1 is unheard";
  EXPECT_EQ(splits[0].leaders, (std::vector<int>{1, 3}));
  const StateRecord& during = state_at(log, 7.5);
  for (const RobotRecord& r : during.robots) {
    if (r.team == 0) {
      EXPECT_EQ(r.leader.value_or(-1), r.number <= 2 ? 1 : 3) << "robot " << r.number;
    }
  }

  const auto merges = events_of<event::LeadersMerged>(log);
  ASSERT_EQ(merges.size(), 1u);
  EXPECT_EQ(merges[0].team, 0);
  EXPECT_GE(merges[0].time, 8.0);
  EXPECT_LT(merges[0].time, 8.0 + 0.3) << "robot 3 gives way at robot 1's first message";
  EXPECT_EQ(merges[0].leader, 1);
  for (const RobotRecord& r : state_at(log, 9.0).robots) {
    if (r.team == 0) {
      EXPECT_EQ(r.leader.value_or(-1), 1) << "robot " << r.number;
      EXPECT_FALSE(r.fallback) << "robot " << r.number;
    }
  }
}

// LEADER 1, the paper's literal scheme: a crashed leader is not replaced, and the team runs the
// default play from COMM_TIMEOUT after its last broadcast to the end.
TEST(MatchFaultTest, ACrashedFixedLeaderSendsTheTeamToTheDefaultPlayForGood) {
  MatchConfig config = short_config("cmpack_legged.play", "greedy_baseline.play", 10);
  config.teams[0].playbook = compile_play("cmpack_legged.play", "LEADER 1");
  config.faults.leader_crashes.push_back({0, 5.0});
  const MatchLog log = read_log(play_to_log(std::move(config), 9.5));

  const auto crashes = events_of<event::LeaderCrash>(log);
  ASSERT_EQ(crashes.size(), 1u);
  EXPECT_EQ(crashes[0].number, 1);
  for (const auto& e : events_of<event::TeamLeaderChange>(log)) {
    if (e.team == 0 && e.time > 5.0) {
      EXPECT_FALSE(e.to) << "robot " << e.to.value_or(-1) << " took over";
    }
  }
  // COMM_TIMEOUT (1 s) after the last broadcast, plus a decision tick and a state record.
  for (const double t : {6.2, 9.0}) {
    for (const RobotRecord& r : state_at(log, t).robots) {
      if (r.team != 0 || r.number == 1) continue;
      EXPECT_TRUE(r.fallback) << "robot " << r.number << " at " << t;
      EXPECT_EQ(r.play, "Balanced") << "robot " << r.number << " at " << t;
      EXPECT_EQ(r.leader.value_or(-1), -1) << "robot " << r.number << " at " << t;
    }
  }
  EXPECT_EQ(compute_metrics(log).teams[0].leader_changes, 0);
}

TEST(MatchFaultTest,
     APartitionUnderAFixedLeaderSendsTheSideCutOffToTheDefaultPlayWithoutASecondLeader) {
  // As in the election's partition test above, but with LEADER 1: robots 3 and 4 do not hear
  // robot 1 from 5 s to 8 s, fall back, and follow it again when the partition heals.
  MatchConfig config = short_config("cmpack_legged.play", "greedy_baseline.play", 10);
  config.teams[0].playbook = compile_play("cmpack_legged.play", "LEADER 1");
  cut_off_robots_3_and_4(config);
  const MatchLog log = read_log(play_to_log(std::move(config), 9.5));

  EXPECT_TRUE(events_of<event::LeadersSplit>(log).empty());
  EXPECT_TRUE(events_of<event::LeadersMerged>(log).empty());
  for (const RobotRecord& r : state_at(log, 7.5).robots) {
    if (r.team != 0) continue;
    EXPECT_EQ(r.leader.value_or(-1), r.number <= 2 ? 1 : -1) << "robot " << r.number;
    EXPECT_EQ(r.fallback, r.number > 2) << "robot " << r.number;
  }
  for (const RobotRecord& r : state_at(log, 9.0).robots) {
    if (r.team != 0) continue;
    EXPECT_EQ(r.leader.value_or(-1), 1) << "robot " << r.number;
    EXPECT_FALSE(r.fallback) << "robot " << r.number;
  }
}

// The roles the active robots of `team` hold in `state`, sorted, and the play they agree on
// ("" when they do not agree or some robot is in fallback).
std::pair<std::string, std::vector<std::string>> team_roles(const StateRecord& state, int team) {
  std::string play;
  bool agree = true;
  std::vector<std::string> roles;
  for (const RobotRecord& r : state.robots) {
    if (r.team != team || !r.active) continue;
    if (play.empty()) play = r.play;
    agree = agree && r.play == play && !r.fallback;
    roles.push_back(r.role);
  }
  std::sort(roles.begin(), roles.end());
  return {agree ? play : "", roles};
}

std::vector<std::string> roles_for(const ir::Playbook& playbook, const std::string& play, int k) {
  std::vector<std::string> roles;
  for (const ir::Play& p : playbook.plays) {
    if (p.name != play) continue;
    for (std::int32_t role : p.roles_for_count[static_cast<std::size_t>(k - 1)]) {
      roles.push_back(playbook.roles[static_cast<std::size_t>(role)].name);
    }
  }
  std::sort(roles.begin(), roles.end());
  return roles;
}

TEST(MatchFaultTest, APenaltyMakesTheTeamPlayRolesForOneRobotFewer) {
  MatchConfig config = short_config("cmpack_legged.play", "greedy_baseline.play", 14);
  RobotFault penalty;
  penalty.robot = {0, 3};
  penalty.at = 5.0;
  penalty.duration = 8.0;
  config.faults.robot_faults.push_back(penalty);
  const auto playbook = config.teams[0].playbook;
  const MatchLog log = read_log(play_to_log(std::move(config), 15.5));

  const auto penalties = events_of<event::Penalty>(log);
  ASSERT_EQ(penalties.size(), 1u);
  EXPECT_EQ(penalties[0].number, 3);

  // Before: four robots, ROLES 4 of the play they run.
  const auto [before_play, before] = team_roles(state_at(log, 4.9), 0);
  ASSERT_FALSE(before_play.empty());
  EXPECT_EQ(before, roles_for(*playbook, before_play, 4));

  // Within a second and a half the three left play ROLES 3 of their play, and still do just
  // before robot 3 returns (whatever play the leader has moved to meanwhile: fewerPlayers holds
  // for two seconds, then StrongDefense applies).
  bool followed = false;
  for (const StateRecord& s : log.states) {
    if (s.time <= 5.0 || s.time > 6.5) continue;
    const auto [play, roles] = team_roles(s, 0);
    if (!play.empty() && roles.size() == 3 && roles == roles_for(*playbook, play, 3)) {
      followed = true;
    }
  }
  EXPECT_TRUE(followed) << "no state within 1.5 s of the penalty shows ROLES 3";
  const auto [late_play, late] = team_roles(state_at(log, 12.8), 0);
  ASSERT_FALSE(late_play.empty());
  ASSERT_EQ(late.size(), 3u);
  EXPECT_EQ(late, roles_for(*playbook, late_play, 3));

  // And ROLES 4 again after the return.
  EXPECT_FALSE(events_of<event::Return>(log).empty());
  const auto [back_play, back] = team_roles(state_at(log, 15.0), 0);
  ASSERT_FALSE(back_play.empty());
  EXPECT_EQ(back, roles_for(*playbook, back_play, 4));
}

// The seconds from the penalty of team 0's Defender at match time 5 to the first moment another
// robot of team 0 takes the Defender over, with both radios at `latency` (s) one way.
double seconds_without_a_defender(double latency) {
  MatchConfig config = short_config("cmpack_legged.play", "greedy_baseline.play", 10);
  for (auto& network : config.network) network.latency = latency;
  RobotFault penalty;
  penalty.robot = {0, 2};
  penalty.at = 5.0;
  penalty.duration = 8.0;
  config.faults.robot_faults.push_back(penalty);
  const MatchLog log = read_log(play_to_log(std::move(config), 8.0));

  for (const RobotRecord& r : state_at(log, 4.9).robots) {
    if (r.team == 0 && r.number == 2) {
      EXPECT_EQ(r.role, "Defender") << "robot 2 must defend";
    }
  }
  const auto penalties = events_of<event::Penalty>(log);
  EXPECT_EQ(penalties.size(), 1u);
  if (penalties.empty()) return -1;
  const double at = penalties[0].time;
  for (const auto& e : events_of<event::RoleChange>(log)) {
    if (e.team == 0 && e.time >= at && e.to == "Defender") return e.time - at;
  }
  ADD_FAILURE() << "nobody took the Defender over";
  return -1;
}

TEST(MatchFaultTest, APenaltyReformsTheTeamWithinOneDecisionTickAtHighLatency) {
  // McMillen & Veloso: ROLES k lets a team "adapt to the loss of team members without the need
  // for additional communication". The robots are told of a penalty by the game controller and
  // decide on their next camera frame (30 Hz in the legged league), which takes effect a frame
  // later; the leader's broadcast, 1.5 s away, changes nothing.
  const double frame = 1.0 / 30;
  const double without = seconds_without_a_defender(1.5);
  RecordProperty("seconds_without_a_defender_at_1_5_s", std::to_string(without));
  EXPECT_GE(without, 0);
  EXPECT_LE(without, 2 * frame + 0.011) << "the team waited for the leader's broadcast";
  const double without_at_low_latency = seconds_without_a_defender(0.05);
  RecordProperty("seconds_without_a_defender_at_0_05_s", std::to_string(without_at_low_latency));
  EXPECT_LE(without_at_low_latency, 2 * frame + 0.011);
}

// --- FORBID ------------------------------------------------------------------------------------

TEST(MatchForbidTest, ClockworkOrange2002NeverGoesFromDefendToIntercept) {
  // Both Clockwork Orange teams in their own league. The 2001 team switches Defend -> Intercept
  // whenever the opponents lose the ball, so the same check on it shows that the situation
  // arises in these matches; a few seeds, so that it does whatever one match's noise.
  std::array<int, 2> defend_to_intercept = {0, 0};
  std::size_t forbid_held = 0;
  for (std::uint64_t seed = 7; seed < 11; ++seed) {
    MatchConfig config =
        short_config("clockwork_orange_2002.play", "clockwork_orange_2001.play", 10, "midsize");
    config.seed = seed;
    const MatchLog log = read_log(play_to_log(std::move(config), 12.0));
    for (const auto& e : events_of<event::PlayChange>(log)) {
      const auto team = static_cast<std::size_t>(e.team);
      if (e.from == "Defend" && e.to == "Intercept") ++defend_to_intercept[team];
    }
    forbid_held += events_of<event::ForbidHeld>(log).size();
  }
  EXPECT_EQ(defend_to_intercept[0], 0) << "FORBID Defend -> Intercept was broken";
  EXPECT_GT(defend_to_intercept[1], 0) << "the 2001 team never left Defend for Intercept";
  EXPECT_GT(forbid_held, 0u) << "the FORBID never had to hold";
}

// Under FORBID Defend -> Intercept the 2002 team leaves Defend only by winning the ball, so its
// ActiveDefend robots must go for a loose ball in the opponents' half: with a region ending a
// fifth of the way into it they waited there while the 2001 team collected every ball cleared
// into its half.
TEST(MatchForbidTest, ClockworkOrange2002DefendersGoForTheBallInTheOpponentsHalf) {
  MatchConfig config =
      short_config("clockwork_orange_2001.play", "clockwork_orange_2002.play", 60, "midsize");
  config.seed = 1;
  // Half way into the 2001 team's half: well past the old region's edge and its margin.
  const double deep = match_profile(config)->field.length / 4;
  const MatchLog log = read_log(play_to_log(std::move(config), 60.0));
  int deep_chases = 0;
  for (const StateRecord& state : log.states) {
    for (const RobotRecord& robot : state.robots) {
      // The away team defends +x: the 2001 team's half is x < 0.
      if (robot.team == 1 && robot.role == "ActiveDefend" &&
          robot.action == behavior::ActionType::Chase && state.ball.x < -deep) {
        ++deep_chases;
      }
    }
  }
  // More than a second of it (state records come ten times a second), not a stray frame.
  EXPECT_GT(deep_chases, 10) << "no ActiveDefend robot went for a ball in the other half";
}

// Spaan et al.'s robots share their world model, so the team holds one strategy: the field
// players of both Clockwork Orange teams, each selecting its play from its own belief, run the
// same play nearly all the time (the target is 90 %; with possession judged by each
// robot alone they agreed 53-65 % of it).
TEST(MatchPossessionTest, ClockworkOrangeFieldPlayersAgreeOnTheStrategy) {
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    MatchConfig config =
        short_config("clockwork_orange_2001.play", "clockwork_orange_2002.play", 20, "midsize");
    config.seed = seed;
    const MatchMetrics metrics = compute_metrics(read_log(play_to_log(std::move(config))));
    for (const TeamMetrics& team : metrics.teams) {
      EXPECT_GE(team.strategy_agreement, 0.9) << team.name << ", seed " << seed;
    }
  }
}

// --- every playbook plays ----------------------------------------------------------------------

// Each file of plays/ against the next file (alphabetically, wrapping round) of the same TEAM:
// the TEAM 3 ball-advancement files play each other three a side on the legged field (the
// profile's team size follows the playbooks, see MatchConfig::profile), the TEAM 4 files play
// one another four a side. All on the legged profile; the Clockwork Orange files also play on
// midsize in MatchForbidTest.
std::vector<std::pair<std::string, std::string>> pairings() {
  std::map<int, std::vector<std::string>> by_team;
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(HUDDLE_SOURCE_DIR) / "plays")) {
    if (entry.path().extension() == ".play") files.push_back(entry.path().filename().string());
  }
  std::sort(files.begin(), files.end());
  std::map<std::string, int> team;
  for (const std::string& file : files) {
    const auto playbook = compile_play(file);
    if (!playbook) continue;
    team[file] = playbook->team_size;
    by_team[playbook->team_size].push_back(file);
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& file : files) {
    if (!team.count(file)) continue;
    const auto& same = by_team[team[file]];
    const auto it = std::find(same.begin(), same.end(), file);
    const std::size_t next = (static_cast<std::size_t>(it - same.begin()) + 1) % same.size();
    out.emplace_back(file, same[next]);
  }
  return out;
}

class EveryPlaybookTest : public testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(EveryPlaybookTest, PlaysAShortMatch) {
  const auto& [home, away] = GetParam();
  const MatchLog log = read_log(play_to_log(short_config(home, away, 2)));
  ASSERT_TRUE(log.end);
  EXPECT_TRUE(log.end->finished);
  const MatchMetrics metrics = compute_metrics(log);
  ASSERT_GT(metrics.played_seconds, 3.9);
  for (const TeamMetrics& team : metrics.teams) {
    // Every robot on the field runs some play and holds a role (none for at most the first
    // moments, before its first decision or broadcast).
    double in_plays = 0;
    for (const NamedTime& p : team.time_per_play) {
      EXPECT_FALSE(p.name.empty() && p.seconds > 0) << team.name << ": a robot without a play";
      in_plays += p.seconds;
    }
    EXPECT_NEAR(in_plays, metrics.played_seconds, 1e-6) << team.name;
    for (const RobotMetrics& robot : team.robots) {
      for (const NamedTime& role : robot.time_per_role) {
        if (role.name.empty()) {
          EXPECT_LE(role.seconds, 0.5) << team.name << " robot " << robot.number;
        }
      }
    }
  }
}

std::string pairing_name(const testing::TestParamInfo<std::pair<std::string, std::string>>& info) {
  std::string name = info.param.first.substr(0, info.param.first.find('.'));
  name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
  return name;
}

INSTANTIATE_TEST_SUITE_P(Plays, EveryPlaybookTest, testing::ValuesIn(pairings()), pairing_name);

// --- the coach ---------------------------------------------------------------------------------

void tick_until(Match& match, double time) {
  while (match.time() < time - 1e-9 && !match.finished()) match.tick();
}

TEST(MatchCoachTest, TimeoutForcedPlayAndResumeAreObeyedAndLogged) {
  StringLogSink sink;
  Match match(short_config("cmpack_legged.play", "cmpack_legged.play", 20), &sink);
  tick_until(match, 4.0);
  ASSERT_EQ(match.game_state().phase, referee::GamePhase::Playing);

  const CoachResult refused = match.force_play(0, "AllOutAttack");
  EXPECT_FALSE(refused.accepted);
  EXPECT_EQ(refused.reason, "strategy changes are allowed only at halftime or during a timeout");
  EXPECT_FALSE(match.coach_permissions(0).change_strategy);
  EXPECT_TRUE(match.coach_permissions(0).timeout);

  ASSERT_TRUE(match.request_timeout(0).accepted);
  match.tick();
  EXPECT_EQ(match.game_state().phase, referee::GamePhase::Timeout);
  EXPECT_TRUE(match.coach_permissions(0).resume);
  EXPECT_FALSE(match.coach_permissions(1).resume) << "only the calling team resumes";
  EXPECT_TRUE(match.coach_permissions(1).change_strategy);
  EXPECT_FALSE(match.force_play(0, "NoSuchPlay").accepted);
  ASSERT_TRUE(match.force_play(0, "AllOutAttack").accepted);
  tick_until(match, match.time() + 1.0);
  ASSERT_TRUE(match.resume(0).accepted);
  EXPECT_FALSE(match.request_timeout(0).accepted) << "one timeout per team per game";
  tick_until(match, match.time() + 2.0);

  const StateRecord state = match.state();
  for (const RobotRecord& r : state.robots) {
    if (r.team == 0) {
      EXPECT_EQ(r.play, "AllOutAttack") << "robot " << r.number;
    }
    if (r.team == 1) {
      EXPECT_NE(r.play, "AllOutAttack") << "the other team is not forced";
    }
  }
  match.finish();

  const MatchLog log = read_log(sink.text());
  std::vector<std::string> actions;
  for (const auto& e : events_of<event::Coach>(log)) {
    actions.push_back(std::string(name(e.action)) + (e.accepted ? "+" : "-"));
  }
  EXPECT_EQ(actions, (std::vector<std::string>{"force_play-", "timeout+", "force_play-",
                                               "force_play+", "resume+", "timeout-"}));
  bool forced = false;
  for (const auto& e : events_of<event::PlayChange>(log)) {
    forced = forced || (e.team == 0 && e.to == "AllOutAttack" && e.reason == coord::Reason::Forced);
  }
  EXPECT_TRUE(forced) << "no play change to the forced play with reason `forced`";
  EXPECT_EQ(events_of<event::Timeout>(log).size(), 1u);
  EXPECT_EQ(events_of<event::Resume>(log).size(), 1u);
  ASSERT_TRUE(log.end);
  EXPECT_FALSE(log.end->finished) << "stopped before full time";
}

// The match checks a coach's every call itself: each refusal says its kind and why, is logged
// with them, and changes nothing.
TEST(MatchCoachTest, EveryRefusalIsLoggedWithItsKindAndChangesNothing) {
  StringLogSink sink;
  Match match(short_config("cmpack_legged.play", "cmpack_legged.play", 20), &sink);
  tick_until(match, 2.0);
  const auto kind = [](const CoachResult& r) {
    return r.accepted ? std::string("accepted") : std::string(name(r.refusal));
  };
  EXPECT_EQ(kind(match.force_play(0, "Pressure")), "not_allowed") << "not during play";
  EXPECT_EQ(kind(match.request_timeout(2)), "not_allowed") << "no team 2";
  ASSERT_TRUE(match.request_timeout(0).accepted);
  match.tick();
  const std::string long_name(200, 'Z');
  const CoachResult unknown = match.force_play(0, long_name);
  EXPECT_EQ(kind(unknown), "unknown_play");
  EXPECT_LT(unknown.reason.size(), 150u) << "client text is clipped: " << unknown.reason;
  EXPECT_EQ(kind(match.force_play(0, "Pressure", -1)), "bad_value");
  const double before = match.playbook(0).plays[0].weight;
  const std::vector<PlayWeight> unknown_weight = {{"Pressure", 3}, {"Nonsense", 1}};
  EXPECT_EQ(kind(match.set_weights(0, unknown_weight)), "unknown_play");
  const std::vector<PlayWeight> infinite = {
      {match.playbook(0).plays[0].name, std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(kind(match.set_weights(0, infinite)), "bad_value");
  EXPECT_EQ(match.playbook(0).plays[0].weight, before) << "a refused call changes nothing";
  EXPECT_EQ(kind(match.replace_playbook(0, compile_play("ball_advancement_dsi.play"))),
            "bad_playbook")
      << "another TEAM";
  EXPECT_EQ(kind(match.replace_playbook(0, nullptr)), "bad_value");
  EXPECT_EQ(kind(match.resume(1)), "not_allowed") << "not its timeout";
  match.finish();

  std::vector<std::string> logged;
  for (const auto& e : events_of<event::Coach>(read_log(sink.text()))) {
    logged.push_back(std::string(name(e.action)) + ":" +
                     (e.refusal ? std::string(name(*e.refusal)) : "accepted"));
    EXPECT_EQ(e.accepted, !e.refusal);
    EXPECT_EQ(e.reason.empty(), e.accepted);
    EXPECT_LE(e.play.size(), 100u);
  }
  EXPECT_EQ(logged,
            (std::vector<std::string>{"force_play:not_allowed", "timeout:not_allowed",
                                      "timeout:accepted", "force_play:unknown_play",
                                      "force_play:bad_value", "set_weights:unknown_play",
                                      "set_weights:bad_value", "replace_playbook:bad_playbook",
                                      "replace_playbook:bad_value", "resume:not_allowed"}));
}

TEST(MatchCoachTest, NewWeightsAtATimeoutKeepTheLeaderAndTheRoles) {
  StringLogSink sink;
  Match match(short_config("cmpack_legged.play", "cmpack_legged.play", 20), &sink);
  tick_until(match, 4.0);
  ASSERT_TRUE(match.request_timeout(0).accepted);
  match.tick();
  ASSERT_EQ(match.game_state().phase, referee::GamePhase::Timeout);
  const double changed_at = match.time();
  std::vector<PlayWeight> weights;
  for (const ir::Play& play : match.playbook(0).plays) {
    weights.push_back({play.name, play.weight + 1});
  }
  ASSERT_TRUE(match.set_weights(0, weights).accepted);
  EXPECT_EQ(match.playbook(0).plays.front().weight, weights.front().weight);
  // One playbook for the team, shared by its robots: no copy per robot.
  for (int number = 1; number <= 4; ++number) {
    EXPECT_EQ(&match.agent({0, number}).playbook(), &match.playbook(0)) << "robot " << number;
  }
  tick_until(match, changed_at + 2.0);
  match.finish();

  // A new coordinator would know no leader and no assignment: every robot but the leader would
  // fall back to the default play until the leader's next broadcast.
  const MatchLog log = read_log(sink.text());
  for (const auto& e : events_of<event::FallbackEntered>(log)) {
    EXPECT_FALSE(e.team == 0 && e.time >= changed_at)
        << "fallback_entered at " << e.time << ", robot " << e.number;
  }
  for (const auto& e : events_of<event::LeaderChange>(log)) {
    EXPECT_FALSE(e.team == 0 && e.time >= changed_at)
        << "leader_change at " << e.time << ", robot " << e.number;
  }
}

TEST(MatchCoachTest, APlaybookReplacedAtHalftimeRunsInTheSecondHalf) {
  StringLogSink sink;
  MatchConfig config = short_config("cmpack_legged.play", "cmpack_legged.play", 3);
  config.referee.halftime_seconds = 2;
  Match match(std::move(config), &sink);
  while (match.game_state().phase != referee::GamePhase::HalfTime) match.tick();
  const auto greedy = compile_play("greedy_baseline.play");
  const auto three = compile_play("ball_advancement_dsi.play");
  const CoachResult wrong_size = match.replace_playbook(1, three);
  EXPECT_FALSE(wrong_size.accepted);
  EXPECT_EQ(wrong_size.reason, "the playbook fields TEAM 3; this match plays 4 a side");
  ASSERT_TRUE(match.replace_playbook(1, greedy).accepted);
  EXPECT_EQ(match.playbook(1).source, "greedy_baseline.play");
  match.run();

  const MatchLog log = read_log(sink.text());
  const auto coach = events_of<event::Coach>(log);
  ASSERT_EQ(coach.size(), 2u);
  EXPECT_EQ(coach[1].ir_hash, playbook_hash(*greedy));
  const StateRecord& end = log.states.back();
  for (const RobotRecord& r : end.robots) {
    if (r.team == 1) {
      EXPECT_EQ(r.play, "Greedy") << "robot " << r.number;
    }
    if (r.team == 0) {
      EXPECT_NE(r.play, "Greedy");
    }
  }
}

// --- configuration -----------------------------------------------------------------------------

TEST(MatchConfigTest, RefusesWhatCannotBePlayed) {
  MatchConfig config = short_config("cmpack_legged.play", "ball_advancement_dsi.play");
  config.profile = "underwater";
  config.state_rate = 0;
  const std::vector<std::string> problems = match_config_problems(config);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0], "unknown profile `underwater` (the profiles: legged, midsize)");
  EXPECT_EQ(problems[1],
            "the playbooks field teams of different sizes (home TEAM 4, away TEAM 3): both teams "
            "must field the same number of robots");
  EXPECT_EQ(problems[2], "state rate must be a number of records per second > 0, not 0");
  EXPECT_THROW(Match{config}, std::invalid_argument);

  MatchConfig missing = default_match_config();
  EXPECT_EQ(match_config_problems(missing).front(), "the home team has no playbook");
}

TEST(MatchConfigTest, ThreeASidePlaybooksPlayThreeASide) {
  Match match(short_config("ball_advancement_dsi.play", "ball_advancement_dmi.play"));
  EXPECT_EQ(match.profile().team_size, 3);
  EXPECT_EQ(match.profile().half_seconds, 5);
  EXPECT_EQ(match.state().robots.size(), 6u);
}

TEST(MatchStateTest, ShowsTruthBeliefNamesAndTheTeamSummary) {
  Match match(short_config("cmpack_legged.play", "clockwork_orange_2001.play"));
  tick_until(match, 3.0);
  EXPECT_EQ(match.ticks(), 300);
  const StateRecord s = match.state();
  EXPECT_NEAR(s.time, 3.0, 1e-9);
  ASSERT_EQ(s.robots.size(), 8u);
  EXPECT_EQ(s.teams[0].leader, 1);
  EXPECT_FALSE(s.teams[1].leader) << "the utility scheme has no leader";
  EXPECT_EQ(s.teams[1].playbook, "clockwork_orange_2001.play");
  for (const RobotRecord& r : s.robots) {
    EXPECT_FALSE(r.play.empty());
    EXPECT_FALSE(r.role.empty());
    // A believed pose near the truth: the self-localisation noise is 0.1 m per axis.
    EXPECT_LT(std::hypot(r.belief.x - r.pose.x, r.belief.y - r.pose.y), 0.6) << r.number;
  }
  // The team's play is its leader's; with nobody leading, its first robot's on the field.
  EXPECT_EQ(s.teams[0].play, s.robots[0].play);
  EXPECT_EQ(s.teams[1].play, s.robots[4].play);
  EXPECT_TRUE(s.teams[0].fallback.empty());
  EXPECT_GT(s.teams[0].network.delivered, 0);
  ASSERT_TRUE(s.teams[0].network.last_delivery);
  EXPECT_LE(*s.teams[0].network.last_delivery, s.time);
  EXPECT_GT(*s.teams[0].network.last_delivery, s.time - 0.2) << "the team talks at 10 Hz";
}

}  // namespace
}  // namespace huddle::sim::match
