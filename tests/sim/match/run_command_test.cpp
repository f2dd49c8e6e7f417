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
  for (const char* flag : {"--home", "--away", "--profile", "--seed", "--half-seconds",
                           "--latency", "--jitter", "--loss", "--log", "--json"}) {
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
  const CommandResult run =
      huddle("run --away plays/ball_advancement_dsi.play", scratch_dir());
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
  for (const char* part : {"clockwork_orange_2001.play (away)", "seed 4", "time per play:",
                           "time per role", "robot 4:", "role changes:",
                           "time between role changes:", "oscillations", "fallback:",
                           "leader changes:"}) {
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
  ASSERT_EQ(huddle(std::string("run ") + kQuick + " --seed 4 --log " + again.string(), dir)
                .exit_code,
            0);
  EXPECT_TRUE(read_text(again) == read_text(log_path));
}

}  // namespace
}  // namespace huddle::sim::match
