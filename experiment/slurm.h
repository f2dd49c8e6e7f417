// One experiment spread over a Slurm job array (`huddle experiment FILE --slurm`): the text of
// the two batch scripts, an array whose task I runs shard I of N into OUT/shards/I and a merge
// job that combines the shards into OUT, and their submission through `sbatch`, the merge
// depending on the whole array. The scripts are plain bash: the same shard command serves a
// Kubernetes Indexed Job with JOB_COMPLETION_INDEX (docs/experiments.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace huddle::experiment {

// What the scripts run and ask Slurm for. Paths are absolute: the tasks start in whatever folder
// the cluster gives them.
struct SlurmJob {
  std::filesystem::path huddle;           // the executable each task runs (/proc/self/exe)
  std::filesystem::path experiment_file;  // the experiment file, as the tasks will read it
  std::filesystem::path out_dir;          // OUT: scripts in OUT/slurm, shards in OUT/shards/I
  int shards = 1;                         // array tasks, one shard each (>= 1)
  int cpus_per_task = 1;                  // --cpus-per-task, and each shard's -j (>= 1)
  std::string job_name;                   // letters, digits, `.`, `_`, `-`: slurm_job_name()
  std::string time_limit;                 // --time per task (e.g. "2:00:00"); empty: the
                                          // partition's default
};

// The job `huddle experiment FILE --slurm` writes: the running executable's own path
// (/proc/self/exe), FILE and OUT made absolute against the current folder, the job name from
// the experiment's name, no time limit. Check it with slurm_job_errors().
SlurmJob slurm_job_for(const std::filesystem::path& experiment_file,
                       const std::filesystem::path& out_dir, std::string_view experiment_name,
                       int shards, int cpus_per_task);

// "huddle-" and the experiment's name, with every character Slurm's directives or squeue's
// columns would trip on made `_`: "ball advancement" gives "huddle-ball_advancement".
std::string slurm_job_name(std::string_view experiment_name);

// Everything wrong with `job`, one message each ("the output folder must be an absolute path,
// not `results/x`"); empty when the scripts can be written.
std::vector<std::string> slurm_job_errors(const SlurmJob& job);

// `text` as one word of a POSIX shell, whatever it holds (spaces, quotes, `$`, newlines): in
// single quotes, each `'` written as '\''. Text made only of safe characters is left bare.
std::string shell_quote(std::string_view text);

// The array's script (OUT/slurm/run.sbatch) and the merge's (OUT/slurm/merge.sbatch), for a job
// slurm_job_errors() accepts. Each task's output goes to OUT/slurm/logs/.
std::string array_script(const SlurmJob& job);
std::string merge_script(const SlurmJob& job);

struct SlurmScripts {
  std::filesystem::path array;  // OUT/slurm/run.sbatch
  std::filesystem::path merge;  // OUT/slurm/merge.sbatch
};

struct WrittenScripts {
  std::optional<SlurmScripts> scripts;  // none: `error` says why
  std::string error;
};

// Checks `job`, makes OUT/slurm and OUT/slurm/logs and writes both scripts (executable). The
// errors are slurm_job_errors()'s, joined with "; ", or what the file system said.
WrittenScripts write_slurm_scripts(const SlurmJob& job);

struct SubmittedJobs {
  std::string array_job;  // the array's job id, as sbatch printed it
  std::string merge_job;  // the merge's: it runs once every task succeeded, or is ended
};

struct Submission {
  std::optional<SubmittedJobs> jobs;  // none: `error` says why
  std::string error;
};

// Submits the array with `sbatch --parsable ARRAY`, then the merge with
// `sbatch --parsable --dependency=afterok:ID MERGE`; `sbatch` names the program, looked up on
// PATH unless it holds a `/` (the tests give a stand-in). Errors: the program not found, its
// exiting non-zero (with what it wrote on stderr), output that is not a job id; when only the
// merge's submission fails, the message names the array's job, left queued (`scancel ID`).
Submission submit_slurm_jobs(const SlurmScripts& scripts, const std::string& sbatch = "sbatch");

}  // namespace huddle::experiment
