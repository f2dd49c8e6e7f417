// `huddle experiment` as a user runs it: the results do not depend on -j or on shards (a merge
// writes the same bytes as one run), an interrupted run keeps its trials and a rerun finishes
// it with the same results, a bad file is reported at its place, and a folder of another
// experiment is refused.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;

const std::string kHuddle = std::string(HUDDLE_BINARY_DIR) + "/huddle";
const std::string kSmall = "tests/experiment/testdata/small_trials.toml";

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int count_lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

class ExperimentCommandTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(HUDDLE_BINARY_DIR) / "test-tmp" /
           testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  CommandResult huddle(const std::string& args) {
    const fs::path out = dir_ / "stdout";
    const fs::path err = dir_ / "stderr";
    const std::string command =
        "timeout 600 " + kHuddle + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
  }

  fs::path dir_;
};

// The one-machine run at -j 2 is the reference the other tests compare against.
TEST_F(ExperimentCommandTest, ShardsMergedAndAnyJobsGiveTheSameResultsByteForByte) {
  const fs::path whole = dir_ / "whole";
  const CommandResult run = huddle("experiment " + kSmall + " -j 2 --out " + whole.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("DSI"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("Switching"), std::string::npos) << run.out;
  const std::string trials = read_text(whole / "trials.jsonl");
  EXPECT_EQ(count_lines(trials), 8);
  for (const char* file : {"results.json", "results.csv", "results.txt", "report.html"}) {
    EXPECT_TRUE(fs::exists(whole / file)) << file;
  }

  const fs::path one_job = dir_ / "one_job";
  ASSERT_EQ(huddle("experiment " + kSmall + " -j 1 --out " + one_job.string()).exit_code, 0);
  EXPECT_EQ(read_text(one_job / "trials.jsonl"), trials);
  EXPECT_EQ(read_text(one_job / "results.json"), read_text(whole / "results.json"));

  std::string shards;
  for (int i = 0; i < 3; ++i) {
    const fs::path shard = dir_ / ("shard" + std::to_string(i));
    const CommandResult part = huddle("experiment " + kSmall + " -j 1 --shard " +
                                      std::to_string(i) + "/3 --out " + shard.string());
    ASSERT_EQ(part.exit_code, 0) << part.err;
    EXPECT_FALSE(fs::exists(shard / "results.json")) << "a shard alone is not the results";
    shards += " " + shard.string();
  }
  const fs::path merged = dir_ / "merged";
  const CommandResult merge = huddle("experiment merge" + shards + " --out " + merged.string());
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  for (const char* file : {"trials.jsonl", "results.json", "results.csv", "results.txt",
                           "report.html", "experiment.json"}) {
    EXPECT_EQ(read_text(merged / file), read_text(whole / file)) << file;
  }
}

TEST_F(ExperimentCommandTest, AnInterruptedRunKeepsItsTrialsAndARerunFinishesWithTheSameResults) {
  const fs::path reference = dir_ / "reference";
  ASSERT_EQ(huddle("experiment " + kSmall + " -j 2 --out " + reference.string()).exit_code, 0);

  // Ctrl-C once the first trials are in the folder.
  const fs::path out = dir_ / "interrupted";
  const pid_t child = fork();
  if (child == 0) {
    const std::string err = (dir_ / "interrupted.err").string();
    std::freopen(err.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    execl(kHuddle.c_str(), kHuddle.c_str(), "experiment", kSmall.c_str(), "-j", "1", "--out",
          out.string().c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (count_lines(read_text(out / "trials.jsonl")) < 2 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const int kept = count_lines(read_text(out / "trials.jsonl"));
  if (WEXITSTATUS(status) == 0) {
    GTEST_SKIP() << "the run finished before the interrupt reached it";
  }
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_GE(kept, 2);
  EXPECT_LT(kept, 8);
  EXPECT_NE(read_text(dir_ / "interrupted.err").find("interrupted"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "results.json"));

  const CommandResult rerun = huddle("experiment " + kSmall + " -j 2 --out " + out.string());
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.err.find(std::to_string(kept) + " of 8 trials already in the folder"),
            std::string::npos)
      << rerun.err;
  EXPECT_EQ(read_text(out / "trials.jsonl"), read_text(reference / "trials.jsonl"));
  EXPECT_EQ(read_text(out / "results.json"), read_text(reference / "results.json"));
}

TEST_F(ExperimentCommandTest, ABadFileIsReportedAtItsPlaceAndPlaysNothing) {
  const fs::path file = dir_ / "bad.toml";
  std::ofstream(file) << "title = \"bad\"\ntrials = 2\nmeasures = [\"completion_secs\"]\n"
                         "[configuration.a]\nhome = \"nowhere.play\"\n";
  const CommandResult run =
      huddle("experiment " + file.string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(file.string() + ":3:13: error[EX205]: unknown measure "
                                         "`completion_secs`"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find(file.string() + ":5:8: error[EX301]: cannot read "), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(ExperimentCommandTest, AFolderOfAnotherExperimentIsRefusedAndKeptAsItWas) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(huddle("experiment " + kSmall + " --shard 0/8 --out " + out.string()).exit_code, 0);
  const std::string before = read_text(out / "trials.jsonl");
  const CommandResult other =
      huddle("experiment tests/experiment/testdata/slurm_small.toml --out " + out.string());
  // The same trials under another file name are another experiment: its name is in the record.
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("holds the results of another experiment"), std::string::npos)
      << other.err;
  EXPECT_EQ(read_text(out / "trials.jsonl"), before);
}

TEST_F(ExperimentCommandTest, UsageErrorsNameTheFlag) {
  EXPECT_EQ(huddle("experiment " + kSmall + " --shard 3/3").exit_code, 2);
  EXPECT_NE(huddle("experiment " + kSmall + " --shard 3/3").err.find("`--shard` needs I/N"),
            std::string::npos);
  EXPECT_EQ(huddle("experiment merge").exit_code, 2);
  EXPECT_EQ(huddle("experiment " + kSmall + " --submit").exit_code, 2);
  const CommandResult list = huddle("experiment " + kSmall + " --list");
  EXPECT_EQ(list.exit_code, 0);
  EXPECT_NE(list.out.find("2 configurations x 4 trials"), std::string::npos) << list.out;
}

}  // namespace
