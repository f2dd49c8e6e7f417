// `huddle run` as a user runs it: its exit codes, its errors and its summary.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "run_command_support.h"
#include "sim/match/match_log.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;

TEST(RunCommandTest, HelpDescribesEveryFlag) {
  const CommandResult run = huddle("run --help", scratch_dir());
  EXPECT_EQ(run.exit_code, 0);
  for (const char* flag :
       {"--home", "--away", "--profile", "--seed", "--half-seconds", "--latency", "--jitter",
        "--loss", "--log", "--json", "--penalise", "--crash", "--crash-leader", "--radio-out",
        "--penalty-rate", "--crash-rate", "--faults"}) {
    EXPECT_NE(run.out.find(flag), std::string::npos) << flag;
  }
}

TEST(RunCommandTest, BadFlagsAreUsageErrors) {
  const auto dir = scratch_dir();
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"run --colour red", "huddle run: unknown option `--colour`"},
      {"run --seed -3", "huddle run: `--seed` needs a whole number >= 0, not `-3`"},
      {"run --loss 1.5", "huddle run: `--loss` needs a fraction from 0 to 1, not `1.5`"},
      {"run --profile underwater", "huddle run: `--profile` needs legged or midsize"},
      {"run --half-seconds", "huddle run: `--half-seconds` needs a value"},
      {"run plays/cmpack_legged.play", "unexpected argument `plays/cmpack_legged.play`"},
  };
  for (const auto& c : cases) {
    const CommandResult run = huddle(c.args, dir);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.args << ": " << run.err;
    EXPECT_EQ(run.out, "") << c.args;
  }
}

TEST(RunCommandTest, AnUnreadablePlaybookIsAnIoError) {
  const auto dir = scratch_dir();
  const CommandResult run = huddle("run --home no/such/file.play", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("huddle run: cannot read no/such/file.play: No such file or directory"),
            std::string::npos)
      << run.err;
}

TEST(RunCommandTest, APlaybookWithErrorsPrintsItsDiagnosticsAndExitsOne) {
  const auto dir = scratch_dir();
  const auto broken = dir / "broken.play";
  std::ofstream(broken) << "TEAM 4\nPLAY Lonely\n  ROLES 1 Golie\n";
  const CommandResult run = huddle("run --home " + broken.string(), dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(broken.string() + ":3:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("error["), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(RunCommandTest, PlaybooksOfDifferentSizesCannotMeet) {
  const CommandResult run = huddle("run --away plays/ball_advancement_dsi.play", scratch_dir());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("home TEAM 4, away TEAM 3"), std::string::npos) << run.err;
}

TEST(RunCommandTest, PlaysTheDefaultMatchAndWritesItsLog) {
  const auto dir = scratch_dir();
  const auto log_path = dir / "match.jsonl";
  const CommandResult run =
      huddle(std::string("run ") + kQuick + " --seed 4 --log " + log_path.string(), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_EQ(run.out.find("cmpack_legged.play (home) "), 0u) << run.out;
  for (const char* part :
       {"clockwork_orange_2001.play (away)", "seed 4", "time per play:", "time per role",
        "robot 4:", "role changes:", "time between role changes:", "oscillations",
        "fallback:", "leader changes:"}) {
    EXPECT_NE(run.out.find(part), std::string::npos) << part << "\n" << run.out;
  }
  std::string error;
  const auto log = read_match_log(read_text(log_path), error);
  ASSERT_TRUE(log) << error;
  EXPECT_EQ(log->header.seed, 4u);
  ASSERT_TRUE(log->end);
  EXPECT_TRUE(log->end->finished);

  // The same flags, the same log.
  const auto again = dir / "again.jsonl";
  ASSERT_EQ(
      huddle(std::string("run ") + kQuick + " --seed 4 --log " + again.string(), dir).exit_code, 0);
  EXPECT_TRUE(read_text(again) == read_text(log_path));
}

// The fault flags reach the match: its log's configuration holds them, the referee acts on them,
// and a fault file in the same words scripts the same match, byte for byte.
TEST(RunCommandTest, FaultFlagsAndAFaultFileScriptTheSameMatch) {
  const auto dir = scratch_dir();
  const std::string faults =
      " --penalise away:1@2.5+3 --crash home:2@2.2 --crash-leader away@2.8"
      " --radio-out home@2.1-4.5 --penalty-rate 0.5 --crash-rate 0.25";
  const auto flags_log = dir / "flags.jsonl";
  const CommandResult run =
      huddle(std::string("run ") + kQuick + faults + " --seed 3 --log " + flags_log.string(), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string error;
  const auto log = read_match_log(read_text(flags_log), error);
  ASSERT_TRUE(log) << error;
  const std::string& configuration = log->header.configuration_json;
  for (const char* part : {R"("random_penalty_rate":0.5)", R"("random_crash_rate":0.25)",
                           R"({"team":1,"number":1,"at":2.5,"duration":3,"for_good":false})",
                           R"({"team":0,"number":2,"at":2.2,"duration":0,"for_good":true})",
                           R"("network_outages":[{"team":0,"start":2.1,"end":4.5,"robots":[]}])",
                           R"("leader_crashes":[{"team":1,"at":2.8}])"}) {
    EXPECT_NE(configuration.find(part), std::string::npos) << part << "\n" << configuration;
  }
  bool crashed = false;
  bool penalised = false;
  bool outage = false;
  bool leader = false;
  for (const EventRecord& e : log->events) {
    const auto* crash = e.as<event::Crash>();
    crashed |= crash != nullptr && crash->team == 0 && crash->number == 2;
    const auto* penalty = e.as<event::Penalty>();
    penalised |= penalty != nullptr && penalty->team == 1 && penalty->number == 1;
    const auto* start = e.as<event::NetworkOutageStart>();
    outage |= start != nullptr && start->team == 0;
    const auto* leader_crash = e.as<event::LeaderCrash>();
    leader |= leader_crash != nullptr && leader_crash->team == 1;
  }
  EXPECT_TRUE(crashed);
  EXPECT_TRUE(penalised);
  EXPECT_TRUE(outage);
  EXPECT_TRUE(leader);

  const auto file = dir / "faults.txt";
  std::ofstream(file) << "# the same faults as the flags\n"
                         "penalise away:1@2.5+3\n"
                         "  crash   home:2@2.2   # the home team's number 2 for good\n"
                         "\n"
                         "crash-leader away@2.8\n"
                         "radio-out home@2.1-4.5\n"
                         "penalty-rate 0.5\n"
                         "crash-rate 0.25\n";
  const auto file_log = dir / "file.jsonl";
  ASSERT_EQ(huddle(std::string("run ") + kQuick + " --faults " + file.string() +
                       " --seed 3 --log " + file_log.string(),
                   dir)
                .exit_code,
            0);
  EXPECT_TRUE(read_text(file_log) == read_text(flags_log));
}

// A fault for a robot the playbooks do not field is caught once the TEAM is known.
TEST(RunCommandTest, AFaultForARobotTheTeamDoesNotFieldIsAUsageError) {
  const CommandResult run =
      huddle(std::string("run ") + kQuick + " --crash away:5@1", scratch_dir());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("fault script: no robot 5 in the away team (TEAM 4)"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.out, "");
}

}  // namespace
}  // namespace huddle::sim::match
