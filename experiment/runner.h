// Running an experiment into its output folder, on every core, so that nothing is lost and
// every way of running it gives the same results (docs/experiments.md, "Running").
//
// - The work: trial i of configuration c is item c x trials + i; its seed is trial_seed(seed, i),
//   the same for every configuration (common random numbers: the configurations meet the same
//   matches), so the results do not depend on -j, on the order trials finish in, or on shards.
// - Shard I of N runs the items k with k mod N == I.
// - Each finished trial is appended to DIR/trials.jsonl at once (one write of one line), so an
//   interrupted run keeps every trial it finished; a rerun into the same folder reads them back
//   and plays only the others (a torn last line is dropped). DIR/experiment.json holds what the
//   experiment was; a folder of another experiment is refused.
// - When every trial of the experiment is in the folder, trials.jsonl is rewritten in item order
//   and the summary's files are written beside it (outputs.h): a merge of shards writes the same
//   bytes as one run.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "experiment/experiment_file.h"
#include "experiment/trial_result.h"

namespace huddle::experiment {

struct Shard {
  int index = 0;  // 0..count-1
  int count = 1;
};

// "I/N" with 0 <= I < N; nullopt otherwise.
std::optional<Shard> parse_shard(std::string_view text);

struct Progress {
  int done = 0;        // trials of this shard finished, those found in the folder included
  int total = 0;       // trials of this shard
  int resumed = 0;     // of `done`, found in the folder at the start
  double elapsed = 0;  // s of wall time since the start
  const TrialResult* last = nullptr;  // the trial that just finished; null for the first report
};

struct RunOptions {
  std::string out_dir;
  int jobs = 1;  // trials played at once
  Shard shard;
  // Called once at the start, then after each finished trial, one call at a time (from the
  // thread that finished it).
  std::function<void(const Progress&)> on_progress;
  // Set (e.g. by SIGINT) to stop: no new trial starts, the ones playing are abandoned, and
  // everything finished is in the folder.
  const std::atomic<bool>* stop = nullptr;
};

struct RunReport {
  bool ok = false;
  std::string error;  // when !ok: what went wrong, for the user
  int resumed = 0;    // trials found in the folder
  int played = 0;     // trials played now
  int shard_total = 0;
  bool interrupted = false;
  bool complete = false;  // every trial of the whole experiment is in the folder (outputs written)
};

RunReport run_experiment(const ExperimentSpec& spec, const RunOptions& options);

struct MergeReport {
  bool ok = false;
  std::string error;
  int trials = 0;    // in the merged folder
  int expected = 0;  // of the whole experiment
  bool complete = false;
};

// Combines the folders of an experiment's shards (or partial runs) into `out_dir`: the same
// experiment in each (its fingerprint), each trial once (a trial found twice must be the same).
MergeReport merge_folders(const std::vector<std::string>& folders, const std::string& out_dir);

// The outputs' file names in a folder.
inline constexpr const char* kTrialsFile = "trials.jsonl";
inline constexpr const char* kExperimentFile = "experiment.json";

}  // namespace huddle::experiment
