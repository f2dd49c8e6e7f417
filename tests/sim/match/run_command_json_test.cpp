// `huddle run --json`: the shape docs/log.md promises, read as JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "run_command_support.h"
#include "sim/match/match_log.h"
#include "sim/match/metrics.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;

TEST(RunCommandJsonTest, PrintsTheMetricsAsOneDocument) {
  const CommandResult run =
      huddle(std::string("run ") + kQuick + " --latency 0.2 --loss 0.1 --json", scratch_dir());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["profile"], "legged");
  EXPECT_EQ(j["team_size"], 4);
  ASSERT_TRUE(j["score"].is_array());
  EXPECT_EQ(j["score"].size(), 2u);
  EXPECT_GT(j["played_seconds"].get<double>(), 1.9);
  ASSERT_EQ(j["teams"].size(), 2u);
  const auto& home = j["teams"][0];
  EXPECT_EQ(home["side"], "home");
  EXPECT_EQ(home["name"], "cmpack_legged.play");
  EXPECT_EQ(home["scheme"], "plays");
  EXPECT_TRUE(home["time_per_play"].contains("Balanced"));
  ASSERT_EQ(home["robots"].size(), 4u);
  EXPECT_EQ(home["robots"][0]["number"], 1);
  for (const char* key : {"time_per_role", "off_seconds", "role_changes", "between_role_changes",
                          "oscillations", "oscillation_share", "fallback_seconds"}) {
    EXPECT_TRUE(home["robots"][0].contains(key)) << key;
  }
  for (const char* key : {"mean", "stddev", "count"}) {
    EXPECT_TRUE(home["between_role_changes"].contains(key)) << key;
  }
  for (const char* key : {"goals", "time_per_action", "role_changes", "role_switches_per_minute",
                          "oscillations", "oscillation_share", "fallback_seconds",
                          "fallback_entries", "leader_changes", "play_changes", "network"}) {
    EXPECT_TRUE(home.contains(key)) << key;
  }
  // The flags reached the radio: a tenth of the copies lost, 0.2 s on average.
  const auto& network = j["teams"][1]["network"];
  EXPECT_GT(network["lost"].get<int>(), 0);
  EXPECT_NEAR(network["mean_latency"].get<double>(), 0.2, 0.02);
  EXPECT_EQ(j["teams"][1]["scheme"], "utility");
}

// Ordered, as the command writes it: the tables keep the metrics' order.
using Json = nlohmann::ordered_json;

// A time of the JSON against the metrics' own: the JSON rounds to the millisecond.
void expect_seconds(const Json& j, double seconds, const std::string& what) {
  ASSERT_TRUE(j.is_number()) << what << ": " << j;
  EXPECT_NEAR(j.get<double>(), seconds, 0.0005 + 1e-9) << what;
}

void expect_times(const Json& j, const std::vector<NamedTime>& table, const std::string& what) {
  ASSERT_EQ(j.size(), table.size()) << what << ": " << j;
  auto entry = j.begin();
  for (const NamedTime& time : table) {
    EXPECT_EQ(entry.key(), time.name.empty() ? std::string(kNoneName) : time.name) << what;
    expect_seconds(entry.value(), time.seconds, what + " " + entry.key());
    ++entry;
  }
}

void expect_summary(const Json& j, const Summary& s, const std::string& what) {
  EXPECT_EQ(j["count"], s.count) << what;
  expect_seconds(j["mean"], s.mean, what + " mean");
  expect_seconds(j["stddev"], s.stddev, what + " stddev");
}

// `run --json` is the metrics of the match's own log, number for number: the log written with
// --log, read back and measured here, gives every figure the command printed.
TEST(RunCommandJsonTest, EveryNumberIsTheMetricsOfItsOwnLog) {
  const auto dir = scratch_dir();
  const auto log_path = dir / "match.jsonl";
  const CommandResult run =
      huddle(std::string("run ") + kEventful + " --json --log " + log_path.string(), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string error;
  const auto log = read_match_log(read_text(log_path), error);
  ASSERT_TRUE(log) << error;
  const MatchMetrics m = compute_metrics(*log);
  EXPECT_EQ(run.out, metrics_json(m));

  const Json j = Json::parse(run.out);
  EXPECT_EQ(j["seed"], 5);
  EXPECT_EQ(j["seed"], m.seed);
  EXPECT_EQ(j["profile"], m.profile);
  EXPECT_EQ(j["team_size"], m.team_size);
  EXPECT_EQ(j["score"], Json::array({m.score[0], m.score[1]}));
  ASSERT_TRUE(log->end);
  EXPECT_EQ(j["score"], Json::array({log->end->score[0], log->end->score[1]}));
  expect_seconds(j["match_seconds"], m.match_seconds, "match_seconds");
  expect_seconds(j["played_seconds"], m.played_seconds, "played_seconds");
  EXPECT_GT(m.played_seconds, 29.0);
  EXPECT_EQ(j["oscillation_window"], m.oscillation_window);
  ASSERT_EQ(j["teams"].size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    const Json& jt = j["teams"][t];
    const TeamMetrics& mt = m.teams[t];
    const std::string team = t == 0 ? "home" : "away";
    EXPECT_EQ(jt["team"], mt.team);
    EXPECT_EQ(jt["side"], team);
    EXPECT_EQ(jt["name"], mt.name);
    EXPECT_EQ(jt["scheme"], mt.scheme);
    EXPECT_EQ(jt["goals"], mt.goals);
    EXPECT_EQ(mt.goals, m.score[t]);
    expect_times(jt["time_per_play"], mt.time_per_play, team + " time_per_play");
    expect_seconds(jt["strategy_agreement"], mt.strategy_agreement, team + " agreement");
    ASSERT_EQ(jt["robots"].size(), mt.robots.size());
    for (std::size_t r = 0; r < mt.robots.size(); ++r) {
      const Json& jr = jt["robots"][r];
      const RobotMetrics& mr = mt.robots[r];
      const std::string robot = team + " robot " + std::to_string(mr.number);
      EXPECT_EQ(jr["number"], mr.number);
      expect_times(jr["time_per_role"], mr.time_per_role, robot + " time_per_role");
      expect_seconds(jr["off_seconds"], mr.off_seconds, robot + " off_seconds");
      EXPECT_EQ(jr["role_changes"], mr.role_changes) << robot;
      expect_summary(jr["between_role_changes"], mr.between_role_changes, robot);
      EXPECT_EQ(jr["oscillations"], mr.oscillations) << robot;
      expect_seconds(jr["oscillation_share"], mr.oscillation_share, robot + " share");
      expect_seconds(jr["fallback_seconds"], mr.fallback_seconds, robot + " fallback");
    }
    const Json& actions = jt["time_per_action"];
    ASSERT_EQ(actions.size(), mt.time_per_action.size()) << team;
    auto action = actions.begin();
    for (const RoleActions& role : mt.time_per_action) {
      const std::string name = role.role.empty() ? std::string(kNoneName) : role.role;
      EXPECT_EQ(action.key(), name) << team;
      expect_seconds(action.value()["seconds"], role.seconds, team + " " + name);
      expect_times(action.value()["actions"], role.actions, team + " " + name + " actions");
      ++action;
    }
    EXPECT_EQ(jt["role_changes"], mt.role_changes) << team;
    expect_summary(jt["between_role_changes"], mt.between_role_changes, team);
    expect_seconds(jt["role_switches_per_minute"], mt.role_switches_per_minute, team);
    EXPECT_EQ(jt["oscillations"], mt.oscillations) << team;
    expect_seconds(jt["oscillation_share"], mt.oscillation_share, team + " share");
    expect_seconds(jt["fallback_seconds"], mt.fallback_seconds, team + " fallback");
    EXPECT_EQ(jt["fallback_entries"], mt.fallback_entries) << team;
    EXPECT_EQ(jt["leader_changes"], mt.leader_changes) << team;
    EXPECT_EQ(jt["play_changes"], mt.play_changes) << team;
    const Json& network = jt["network"];
    const NetworkRecord& end = log->end->network[t];
    EXPECT_EQ(network["sent"], end.sent) << team;
    EXPECT_EQ(network["rate_capped"], end.rate_capped) << team;
    EXPECT_EQ(network["delivered"], end.delivered) << team;
    EXPECT_EQ(network["lost"], end.lost) << team;
    EXPECT_EQ(network["blacked_out"], end.blacked_out) << team;
    EXPECT_EQ(network["overflowed"], end.overflowed) << team;
    expect_seconds(network["mean_latency"], end.mean_latency, team + " latency");
  }
  // The faults left their marks, so the figures compared above are not all zeros.
  const TeamMetrics& home = m.teams[0];
  EXPECT_GT(home.robots[2].off_seconds, 5.0) << "home's number 3 was off for 6 s";
  EXPECT_GT(home.leader_changes, 0);
  EXPECT_GT(home.fallback_seconds, 0);
  EXPECT_GT(home.network.blacked_out, 0);
  EXPECT_GT(m.teams[1].between_role_changes.count, 1);
  EXPECT_GT(m.teams[1].oscillations, 0);
}

}  // namespace
}  // namespace huddle::sim::match
