// The batch scripts and their submission on a real one-node Slurm cluster (started by the CTest
// fixture in CMakeLists.txt, which records its folder in HUDDLE_SLURM_CLUSTER_RECORD): the real
// sbatch reads the directives, the real slurmd runs each task and then the merge, all with a
// fake `huddle` in a folder whose name has a space, both quotes and a `$`. The fake's shards
// write a line each and its merge concatenates them in the order it is given, so the merged
// file shows which shards ran and in which order the merge listed them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "experiment/slurm.h"

namespace huddle::experiment {
namespace {
namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The fake: `experiment FILE --shard I/N -j J --out DIR` writes "I/N of <FILE's text>" to
// DIR/trials.jsonl, unless I/N is the shard it was told to fail; `experiment merge DIR...
// --out OUT` writes their concatenation to OUT/results.json, if every DIR exists.
std::string fake_huddle(const std::string& failing_shard) {
  return "#!/bin/bash\n"
         "set -euo pipefail\n"
         "if [ \"$2\" = merge ]; then\n"
         "  shift 2\n"
         "  dirs=()\n"
         "  while [ \"$1\" != --out ]; do dirs+=(\"$1\"); shift; done\n"
         "  for dir in \"${dirs[@]}\"; do [ -d \"$dir\" ] || { echo \"no $dir\" >&2; exit 4; }; "
         "done\n"
         "  mkdir -p \"$2\"\n"
         "  for dir in \"${dirs[@]}\"; do cat \"$dir/trials.jsonl\"; done >\"$2/results.json\"\n"
         "  exit 0\n"
         "fi\n"
         "if [ \"$4\" = '" +
         failing_shard +
         "' ]; then echo \"shard $4 fails\" >&2; exit 3; fi\n"
         "mkdir -p \"$8\"\n"
         "echo \"$4 of $(cat \"$2\")\" >\"$8/trials.jsonl\"\n";
}

class SlurmClusterTest : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    const fs::path record = HUDDLE_SLURM_CLUSTER_RECORD;
    std::string cluster = read_text(record);
    while (!cluster.empty() && cluster.back() == '\n') cluster.pop_back();
    cluster_ready_ = !cluster.empty() && fs::exists(fs::path(cluster) / "etc" / "slurm.conf");
    // sbatch, squeue and the jobs read the cluster's configuration from here.
    if (cluster_ready_) setenv("SLURM_CONF", (cluster + "/etc/slurm.conf").c_str(), 1);
  }

  void SetUp() override {
    ASSERT_TRUE(cluster_ready_)
        << "no cluster recorded in " << HUDDLE_SLURM_CLUSTER_RECORD
        << ": run this through ctest (its fixture SlurmClusterStart starts one), or start one "
           "with scripts/slurm-cluster.sh start --record "
        << HUDDLE_SLURM_CLUSTER_RECORD;
    const fs::path dir = fs::path(HUDDLE_BINARY_DIR) / "test-tmp" /
                         (std::string("SlurmClusterTest.") +
                          testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    tricky_ = dir / "it's a \"dir\" $HOME";
    fs::create_directories(tricky_);
    job_.huddle = tricky_ / "huddle";
    job_.experiment_file = tricky_ / "small.exp";
    std::ofstream(job_.experiment_file) << "small";
    job_.out_dir = tricky_ / "results";
    job_.shards = 4;
    job_.cpus_per_task = 1;
    job_.job_name = slurm_job_name("cluster test");
    job_.time_limit = "5:00";
  }

  void write_fake_huddle(const std::string& failing_shard) {
    std::ofstream(job_.huddle, std::ios::binary) << fake_huddle(failing_shard);
    fs::permissions(job_.huddle, fs::perms::owner_all, fs::perm_options::add);
  }

  // Writes the scripts, submits them with the real sbatch and waits until both jobs have left
  // the queue (finished, failed or cancelled); the test fails if that takes over 5 minutes.
  void submit_and_wait() {
    const WrittenScripts written = write_slurm_scripts(job_);
    ASSERT_TRUE(written.scripts) << written.error;
    const Submission submission = submit_slurm_jobs(*written.scripts);
    ASSERT_TRUE(submission.jobs) << submission.error;
    const fs::path queue = tricky_ / "queue";
    const std::string command = "timeout 10 squeue -h -o %F >" + shell_quote(queue.string());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    for (;;) {
      ASSERT_EQ(std::system(command.c_str()), 0) << "squeue failed: is the cluster still up?";
      std::istringstream ids(read_text(queue));
      bool ours_queued = false;
      for (std::string id; ids >> id;) {
        ours_queued =
            ours_queued || id == submission.jobs->array_job || id == submission.jobs->merge_job;
      }
      if (!ours_queued) break;
      ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "jobs still queued after 5 min";
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }

  static bool cluster_ready_;
  fs::path tricky_;
  SlurmJob job_;
};

bool SlurmClusterTest::cluster_ready_ = false;

TEST_F(SlurmClusterTest, EveryShardRunsThenTheMergeCombinesThemInOrder) {
  write_fake_huddle("none");
  submit_and_wait();
  EXPECT_EQ(read_text(job_.out_dir / "results.json"),
            "0/4 of small\n1/4 of small\n2/4 of small\n3/4 of small\n");
  for (const char* log : {"shard-0.out", "shard-3.out", "merge.out"}) {
    EXPECT_TRUE(fs::exists(job_.out_dir / "slurm" / "logs" / log)) << log;
  }
}

TEST_F(SlurmClusterTest, AFailedShardEndsTheMergeInsteadOfLeavingItQueued) {
  write_fake_huddle("2/4");
  submit_and_wait();  // returns only once the merge has left the queue too
  EXPECT_FALSE(fs::exists(job_.out_dir / "results.json"));
  EXPECT_EQ(read_text(job_.out_dir / "slurm" / "logs" / "shard-2.out"), "shard 2/4 fails\n");
  EXPECT_TRUE(fs::exists(job_.out_dir / "shards" / "3" / "trials.jsonl"));
}

}  // namespace
}  // namespace huddle::experiment
