// The Slurm scripts as a cluster would run them, without a cluster: bash runs each generated
// script with a fake `huddle` that records the arguments it was given, in folders whose names
// hold spaces, quotes and `$`; a fake `sbatch` stands in for submission. The real cluster runs
// them in slurm_experiment_test.sh.
#include "experiment/slurm.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace huddle::experiment {
namespace {
namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_executable(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  fs::permissions(path, fs::perms::owner_all, fs::perm_options::add);
}

std::vector<std::string> split_on_nul(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : text) {
    if (c == '\0') {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  return parts;
}

// A shell command's exit status; it fails the test when the shell itself died.
int run_shell(const std::string& command) {
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status)) << command;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class SlurmTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::path(HUDDLE_BINARY_DIR) / "test-tmp" /
        (std::string("SlurmTest.") + testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    // Every path the scripts carry has a space, both quotes and a `$` in it.
    tricky_ = dir_ / "it's a \"dir\" $HOME";
    fs::create_directories(tricky_ / "bin");
    fake_huddle_ = tricky_ / "bin" / "huddle";
    // The fake writes its arguments, each ended by a NUL, to the file $FAKE_ARGS names.
    write_executable(fake_huddle_, "#!/bin/bash\nprintf '%s\\0' \"$@\" >\"$FAKE_ARGS\"\n");
    job_.huddle = fake_huddle_;
    job_.experiment_file = tricky_ / "small.exp";
    job_.out_dir = tricky_ / "results";
    job_.shards = 4;
    job_.cpus_per_task = 2;
    job_.job_name = "huddle-small";
    job_.time_limit = "1:00:00";
  }

  // Runs `script_text` with bash and `env` (NAME=VALUE, shell-quoted here); the fake huddle's
  // arguments, or none when it did not run.
  std::vector<std::string> run_script(const std::string& script_text, const std::string& env) {
    const fs::path script = dir_ / "script.sbatch";
    std::ofstream(script, std::ios::binary) << script_text;
    const fs::path args = dir_ / "args";
    fs::remove(args);
    const std::string command = "env -u SLURM_ARRAY_TASK_ID -u JOB_COMPLETION_INDEX " + env +
                                " FAKE_ARGS=" + shell_quote(args.string()) + " bash " +
                                shell_quote(script.string()) + " 2>" +
                                shell_quote((dir_ / "stderr").string());
    last_status_ = run_shell(command);
    return fs::exists(args) ? split_on_nul(read_text(args)) : std::vector<std::string>{};
  }

  fs::path dir_;
  fs::path tricky_;
  fs::path fake_huddle_;
  SlurmJob job_;
  int last_status_ = -1;
};

// Lines of `text` that start with `prefix`.
std::vector<std::string> lines_starting(const std::string& text, const std::string& prefix) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) lines.push_back(line);
  }
  return lines;
}

TEST_F(SlurmTest, ArrayAsksSlurmForOneTaskPerShard) {
  const std::string script = array_script(job_);
  EXPECT_EQ(lines_starting(script, "#SBATCH"),
            (std::vector<std::string>{"#SBATCH --array=0-3", "#SBATCH --job-name=huddle-small",
                                      "#SBATCH --cpus-per-task=2", "#SBATCH --time=1:00:00",
                                      "#SBATCH --output=/dev/null"}));
  job_.time_limit.clear();
  job_.shards = 1;
  EXPECT_EQ(lines_starting(array_script(job_), "#SBATCH"),
            (std::vector<std::string>{"#SBATCH --array=0-0", "#SBATCH --job-name=huddle-small",
                                      "#SBATCH --cpus-per-task=2", "#SBATCH --output=/dev/null"}));
}

TEST_F(SlurmTest, DirectivesComeBeforeTheFirstCommandWhereSbatchStopsReading) {
  for (const std::string& script : {array_script(job_), merge_script(job_)}) {
    std::istringstream in(script);
    bool in_header = true;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] != '#') in_header = false;
      if (!in_header) {
        EXPECT_NE(line.rfind("#SBATCH", 0), 0u) << "ignored by sbatch: " << line;
      }
    }
    const fs::path file = dir_ / "check.sbatch";
    std::ofstream(file, std::ios::binary) << script;
    EXPECT_EQ(run_shell("bash -n " + shell_quote(file.string())), 0) << script;
  }
}

TEST_F(SlurmTest, EachTaskRunsItsShardIntoItsOwnFolder) {
  const std::vector<std::string> args = run_script(array_script(job_), "SLURM_ARRAY_TASK_ID=2");
  EXPECT_EQ(last_status_, 0) << read_text(dir_ / "stderr");
  EXPECT_EQ(args, (std::vector<std::string>{"experiment", job_.experiment_file.string(), "--shard",
                                            "2/4", "-j", "2", "--out",
                                            (job_.out_dir / "shards" / "2").string()}));
  // What the task writes goes to its log in the output folder (sbatch's own goes nowhere).
  EXPECT_TRUE(fs::exists(job_.out_dir / "slurm" / "logs" / "shard-2.out"));
}

TEST_F(SlurmTest, AKubernetesIndexedJobPicksTheShardByItsCompletionIndex) {
  const std::vector<std::string> args = run_script(array_script(job_), "JOB_COMPLETION_INDEX=3");
  ASSERT_EQ(args.size(), 8u) << read_text(dir_ / "stderr");
  EXPECT_EQ(args[3], "3/4");
  EXPECT_EQ(args[7], (job_.out_dir / "shards" / "3").string());
}

TEST_F(SlurmTest, ATaskWithoutAnIndexFailsAndSaysWhichVariableIsMissing) {
  EXPECT_TRUE(run_script(array_script(job_), "").empty());
  EXPECT_NE(last_status_, 0);
  EXPECT_NE(read_text(dir_ / "stderr").find("JOB_COMPLETION_INDEX"), std::string::npos);
}

TEST_F(SlurmTest, MergeCombinesEveryShardInIndexOrder) {
  job_.shards = 11;  // 10 sorts before 2 as text: the merge must not list them that way
  const std::vector<std::string> args = run_script(merge_script(job_), "");
  EXPECT_EQ(last_status_, 0) << read_text(dir_ / "stderr");
  std::vector<std::string> expected{"experiment", "merge"};
  for (int shard = 0; shard < 11; ++shard) {
    expected.push_back((job_.out_dir / "shards" / std::to_string(shard)).string());
  }
  expected.insert(expected.end(), {"--out", job_.out_dir.string()});
  EXPECT_EQ(args, expected);
  EXPECT_EQ(lines_starting(merge_script(job_), "#SBATCH"),
            (std::vector<std::string>{"#SBATCH --job-name=huddle-small-merge",
                                      "#SBATCH --cpus-per-task=1", "#SBATCH --time=1:00:00",
                                      "#SBATCH --output=/dev/null",
                                      "#SBATCH --kill-on-invalid-dep=yes"}));
}

TEST_F(SlurmTest, ShellQuoteGivesBashBackEveryString) {
  for (const std::string text :
       {"plain", "", "a b", "it's", "\"$HOME\"", "`date`", "back\\slash", "new\nline", "*?[x]", "'",
        "''", "--flag=x", "~user", "semi;colon|pipe&"}) {
    const fs::path out = dir_ / "out";
    EXPECT_EQ(run_shell("printf %s " + shell_quote(text) + " >" + shell_quote(out.string())), 0);
    EXPECT_EQ(read_text(out), text) << shell_quote(text);
  }
  EXPECT_EQ(shell_quote("/usr/bin/huddle"), "/usr/bin/huddle");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
}

TEST_F(SlurmTest, TheCommandsJobRunsThisVeryExecutableOnAbsolutePaths) {
  const fs::path here = fs::current_path();
  const SlurmJob job = slurm_job_for("experiments/../experiments/x.exp", "results/x", "x", 4, 2);
  EXPECT_EQ(job.huddle, fs::canonical("/proc/self/exe"));
  EXPECT_EQ(job.experiment_file, here / "experiments" / "x.exp");
  EXPECT_EQ(job.out_dir, here / "results" / "x");
  EXPECT_EQ(job.shards, 4);
  EXPECT_EQ(job.cpus_per_task, 2);
  EXPECT_EQ(job.job_name, "huddle-x");
  EXPECT_TRUE(slurm_job_errors(job).empty());
}

TEST_F(SlurmTest, JobNamesKeepOnlyWhatSlurmReadsSafely) {
  EXPECT_EQ(slurm_job_name("ball_advancement"), "huddle-ball_advancement");
  EXPECT_EQ(slurm_job_name("my sweep#2 (v1)"), "huddle-my_sweep_2__v1_");
  job_.job_name = slurm_job_name("it's \"x\"");
  EXPECT_TRUE(slurm_job_errors(job_).empty());
}

TEST_F(SlurmTest, ErrorsNameEachProblem) {
  EXPECT_TRUE(slurm_job_errors(job_).empty());
  SlurmJob bad = job_;
  bad.huddle = "huddle";
  bad.experiment_file = "experiments/x.exp";
  bad.out_dir = "results/x";
  bad.shards = 0;
  bad.cpus_per_task = -1;
  bad.job_name = "my job";
  bad.time_limit = "1 hour";
  EXPECT_EQ(slurm_job_errors(bad),
            (std::vector<std::string>{
                "the huddle executable must be an absolute path, not `huddle`",
                "the experiment file must be an absolute path, not `experiments/x.exp`",
                "the output folder must be an absolute path, not `results/x`",
                "the number of shards must be at least 1, not 0",
                "the CPUs per task must be at least 1, not -1",
                "the job name `my job` must be letters, digits, `.`, `_` and `-` only",
                "the time limit `1 hour` must be Slurm's [DAYS-]HOURS:MINUTES:SECONDS (digits, "
                "`:` and `-`)"}));
  bad.job_name.clear();
  bad.huddle.clear();
  const std::vector<std::string> errors = slurm_job_errors(bad);
  ASSERT_EQ(errors.size(), 7u);
  EXPECT_EQ(errors[0], "cannot tell where the huddle executable is (/proc/self/exe)");
  EXPECT_EQ(errors[5], "the job name `` must be letters, digits, `.`, `_` and `-` only");
}

TEST_F(SlurmTest, WritesBothScriptsIntoTheOutputFolder) {
  const WrittenScripts written = write_slurm_scripts(job_);
  ASSERT_TRUE(written.scripts) << written.error;
  EXPECT_EQ(written.scripts->array, job_.out_dir / "slurm" / "run.sbatch");
  EXPECT_EQ(written.scripts->merge, job_.out_dir / "slurm" / "merge.sbatch");
  EXPECT_EQ(read_text(written.scripts->array), array_script(job_));
  EXPECT_EQ(read_text(written.scripts->merge), merge_script(job_));
  EXPECT_NE(fs::status(written.scripts->array).permissions() & fs::perms::owner_exec,
            fs::perms::none);

  job_.out_dir = tricky_ / "elsewhere";
  job_.shards = 0;
  const WrittenScripts refused = write_slurm_scripts(job_);
  EXPECT_FALSE(refused.scripts);
  EXPECT_EQ(refused.error, "the number of shards must be at least 1, not 0");
  EXPECT_FALSE(fs::exists(job_.out_dir));
}

// A fake sbatch: appends its arguments (NUL-ended, a line per call) to dir/calls and answers
// as the test says.
class SubmitTest : public SlurmTest {
 protected:
  std::string fake_sbatch(const std::string& body) {
    const fs::path path = tricky_ / "bin" / "sbatch";
    write_executable(path, "#!/bin/bash\nprintf '%s\\0' \"$@\" >>" +
                               shell_quote((dir_ / "calls").string()) + "\necho >>" +
                               shell_quote((dir_ / "calls").string()) + "\n" + body);
    return path.string();
  }
  std::vector<std::string> calls() {
    std::vector<std::string> lines;
    std::istringstream in(read_text(dir_ / "calls"));
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
  }
  SlurmScripts scripts_{"/x/run.sbatch", "/x/merge.sbatch"};
};

TEST_F(SubmitTest, SubmitsTheArrayThenTheMergeAfterIt) {
  const std::string sbatch =
      fake_sbatch("if [ $# = 2 ]; then echo 41; else echo '42;cluster'; fi\n");
  const Submission submission = submit_slurm_jobs(scripts_, sbatch);
  ASSERT_TRUE(submission.jobs) << submission.error;
  EXPECT_EQ(submission.jobs->array_job, "41");
  EXPECT_EQ(submission.jobs->merge_job, "42");
  using namespace std::string_literals;
  EXPECT_EQ(calls(),
            (std::vector<std::string>{"--parsable\0/x/run.sbatch\0"s,
                                      "--parsable\0--dependency=afterok:41\0/x/merge.sbatch\0"s}));
}

TEST_F(SubmitTest, ASbatchThatFailsIsReportedWithWhatItSaid) {
  const std::string sbatch = fake_sbatch(
      "echo 'sbatch: error: Batch job submission failed: Invalid partition name specified' >&2\n"
      "exit 1\n");
  const Submission submission = submit_slurm_jobs(scripts_, sbatch);
  EXPECT_FALSE(submission.jobs);
  EXPECT_EQ(submission.error, "cannot submit the array: " + shell_quote(sbatch) +
                                  " --parsable /x/run.sbatch failed (exit status 1): sbatch: "
                                  "error: Batch job submission failed: Invalid partition name "
                                  "specified");
}

TEST_F(SubmitTest, AMergeThatCannotBeSubmittedNamesTheQueuedArray) {
  const std::string sbatch =
      fake_sbatch("if [ $# = 2 ]; then echo 41; else echo 'too many jobs' >&2; exit 1; fi\n");
  const Submission submission = submit_slurm_jobs(scripts_, sbatch);
  EXPECT_FALSE(submission.jobs);
  EXPECT_EQ(submission.error.rfind("the array is job 41 (still queued: `scancel 41` removes it), "
                                   "but cannot submit the merge: ",
                                   0),
            0u)
      << submission.error;
  EXPECT_NE(submission.error.find("too many jobs"), std::string::npos);
}

TEST_F(SubmitTest, OutputThatIsNotAJobIdIsAnError) {
  const Submission submission = submit_slurm_jobs(scripts_, fake_sbatch("echo Submitted\n"));
  EXPECT_FALSE(submission.jobs);
  EXPECT_NE(submission.error.find("printed `Submitted`, not a job id"), std::string::npos)
      << submission.error;
}

TEST_F(SubmitTest, AMissingSbatchIsNamed) {
  EXPECT_EQ(submit_slurm_jobs(scripts_, "huddle-no-such-sbatch").error,
            "cannot submit the array: `huddle-no-such-sbatch` not found on PATH (is this a Slurm "
            "submit host?)");
  EXPECT_EQ(submit_slurm_jobs(scripts_, (dir_ / "no-sbatch").string()).error,
            "cannot submit the array: `" + (dir_ / "no-sbatch").string() + "` not found");
}

}  // namespace
}  // namespace huddle::experiment
