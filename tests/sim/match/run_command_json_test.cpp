// `huddle run --json`: the shape docs/log.md promises, read as JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "run_command_support.h"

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

}  // namespace
}  // namespace huddle::sim::match
