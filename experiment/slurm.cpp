#include "experiment/slurm.h"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

extern char** environ;

namespace huddle::experiment {
namespace fs = std::filesystem;

namespace {

bool is_job_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

bool is_shell_safe_char(char c) {
  return is_job_name_char(c) || c == '/' || c == '+' || c == '=' || c == ':' || c == ',' ||
         c == '@' || c == '%';
}

std::string quoted_path(const fs::path& path) { return shell_quote(path.string()); }

// The directives both scripts share. sbatch reads them up to the first line that is not a
// comment; none holds a path, because sbatch's own parser and --output's %-patterns treat
// spaces, quotes, `\` and `%` their own way. The scripts send their output to files instead.
std::string directives(const std::string& job_name, int cpus, const std::string& time_limit) {
  std::string text = "#SBATCH --job-name=" + job_name + "\n";
  text += "#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  if (!time_limit.empty()) text += "#SBATCH --time=" + time_limit + "\n";
  text += "#SBATCH --output=/dev/null\n";
  return text;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ' || text.back() == '\r')) {
    text.pop_back();
  }
  return text;
}

struct ProgramRun {
  int spawn_error = 0;  // errno of posix_spawn; the rest is meaningless when set
  int status = 0;       // waitpid's
  std::string out;
  std::string err;
};

// Runs `argv` (argv[0] on PATH unless it holds a `/`), its stdin empty, and collects what it
// writes on stdout and stderr, both read as they come so that neither pipe fills.
ProgramRun run_program(const std::vector<std::string>& argv) {
  ProgramRun run;
  std::array<int, 2> out_pipe{};
  std::array<int, 2> err_pipe{};
  if (pipe2(out_pipe.data(), O_CLOEXEC) != 0) {
    run.spawn_error = errno;
    return run;
  }
  if (pipe2(err_pipe.data(), O_CLOEXEC) != 0) {
    run.spawn_error = errno;
    close(out_pipe[0]);
    close(out_pipe[1]);
    return run;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const bool on_path = argv[0].find('/') == std::string::npos;
  run.spawn_error = on_path ? posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ)
                            : posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);

  std::array<pollfd, 2> fds{pollfd{out_pipe[0], POLLIN, 0}, pollfd{err_pipe[0], POLLIN, 0}};
  std::array<std::string*, 2> sinks{&run.out, &run.err};
  int open_pipes = 2;
  while (run.spawn_error == 0 && open_pipes > 0) {
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      std::array<char, 4096> buffer{};
      const ssize_t got = read(fds[i].fd, buffer.data(), buffer.size());
      if (got > 0) {
        sinks[i]->append(buffer.data(), static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        fds[i].fd = -1;  // poll skips it from now on
        --open_pipes;
      }
    }
  }
  close(out_pipe[0]);
  close(err_pipe[0]);
  if (run.spawn_error == 0) {
    while (waitpid(pid, &run.status, 0) < 0 && errno == EINTR) {
    }
  }
  return run;
}

// `sbatch --parsable` prints "ID" or "ID;CLUSTER"; anything else is an error message.
std::optional<std::string> parse_job_id(const std::string& out) {
  std::string line = trimmed(out);
  line = line.substr(0, line.find(';'));
  if (line.empty()) return std::nullopt;
  for (char c : line) {
    if (c < '0' || c > '9') return std::nullopt;
  }
  return line;
}

// Submits one script; the job id, or a message saying what went wrong.
std::optional<std::string> sbatch_one(const std::string& sbatch, std::vector<std::string> args,
                                      std::string& error) {
  args.insert(args.begin(), {sbatch, "--parsable"});
  std::string command;
  for (const std::string& arg : args) command += (command.empty() ? "" : " ") + shell_quote(arg);
  const ProgramRun run = run_program(args);
  if (run.spawn_error == ENOENT) {
    error =
        "`" + sbatch + "` not found" +
        (sbatch.find('/') == std::string::npos ? " on PATH (is this a Slurm submit host?)" : "");
    return std::nullopt;
  }
  if (run.spawn_error != 0) {
    error = "cannot run `" + sbatch + "`: " + std::strerror(run.spawn_error);
    return std::nullopt;
  }
  if (WIFSIGNALED(run.status)) {
    error = command + " was killed by signal " + std::to_string(WTERMSIG(run.status));
    return std::nullopt;
  }
  const std::string stderr_text = trimmed(run.err);
  if (WEXITSTATUS(run.status) != 0) {
    error = command + " failed (exit status " + std::to_string(WEXITSTATUS(run.status)) + ")" +
            (stderr_text.empty() ? "" : ": " + stderr_text);
    return std::nullopt;
  }
  std::optional<std::string> id = parse_job_id(run.out);
  if (!id) {
    error = command + " printed `" + trimmed(run.out) + "`, not a job id" +
            (stderr_text.empty() ? "" : " (stderr: " + stderr_text + ")");
  }
  return id;
}

}  // namespace

SlurmJob slurm_job_for(const fs::path& experiment_file, const fs::path& out_dir,
                       std::string_view experiment_name, int shards, int cpus_per_task) {
  SlurmJob job;
  std::error_code ec;
  // Empty if unreadable, which slurm_job_errors() reports.
  job.huddle = fs::read_symlink("/proc/self/exe", ec);
  job.experiment_file = fs::absolute(experiment_file, ec).lexically_normal();
  job.out_dir = fs::absolute(out_dir, ec).lexically_normal();
  job.shards = shards;
  job.cpus_per_task = cpus_per_task;
  job.job_name = slurm_job_name(experiment_name);
  return job;
}

std::string slurm_job_name(std::string_view experiment_name) {
  std::string name = "huddle-";
  for (char c : experiment_name) name += is_job_name_char(c) ? c : '_';
  return name;
}

std::vector<std::string> slurm_job_errors(const SlurmJob& job) {
  std::vector<std::string> errors;
  const auto check_absolute = [&](const fs::path& path, const char* what) {
    if (!path.is_absolute()) {
      errors.push_back(std::string(what) + " must be an absolute path, not `" + path.string() +
                       "`");
    }
  };
  if (job.huddle.empty()) {
    errors.emplace_back("cannot tell where the huddle executable is (/proc/self/exe)");
  } else {
    check_absolute(job.huddle, "the huddle executable");
  }
  check_absolute(job.experiment_file, "the experiment file");
  check_absolute(job.out_dir, "the output folder");
  if (job.shards < 1) {
    errors.push_back("the number of shards must be at least 1, not " + std::to_string(job.shards));
  }
  if (job.cpus_per_task < 1) {
    errors.push_back("the CPUs per task must be at least 1, not " +
                     std::to_string(job.cpus_per_task));
  }
  bool name_ok = !job.job_name.empty();
  for (char c : job.job_name) name_ok = name_ok && is_job_name_char(c);
  if (!name_ok) {
    errors.push_back("the job name `" + job.job_name +
                     "` must be letters, digits, `.`, `_` and `-` only");
  }
  bool time_ok = true;
  for (char c : job.time_limit)
    time_ok = time_ok && ((c >= '0' && c <= '9') || c == ':' || c == '-');
  if (!time_ok) {
    errors.push_back("the time limit `" + job.time_limit +
                     "` must be Slurm's [DAYS-]HOURS:MINUTES:SECONDS (digits, `:` and `-`)");
  }
  return errors;
}

std::string shell_quote(std::string_view text) {
  bool safe = !text.empty();
  for (char c : text) safe = safe && is_shell_safe_char(c);
  if (safe) return std::string(text);
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::string array_script(const SlurmJob& job) {
  const std::string last = std::to_string(job.shards - 1);
  std::string text =
      "#!/bin/bash\n"
      "# One shard of an experiment per task of this Slurm array, written by `huddle experiment\n"
      "# --slurm`. `sbatch run.sbatch` submits it; merge.sbatch, submitted with\n"
      "# `--dependency=afterok:ID` on the array's ID, combines the shards (`--submit` does both).\n"
      "# The task's index picks its shard: SLURM_ARRAY_TASK_ID, or in a Kubernetes Indexed Job\n"
      "# JOB_COMPLETION_INDEX.\n";
  text += "#SBATCH --array=0-" + last + "\n";
  text += directives(job.job_name, job.cpus_per_task, job.time_limit);
  text += "set -euo pipefail\n";
  text += "huddle=" + quoted_path(job.huddle) + "\n";
  text += "experiment=" + quoted_path(job.experiment_file) + "\n";
  text += "out=" + quoted_path(job.out_dir) + "\n";
  text += "shards=" + std::to_string(job.shards) + "\n";
  text +=
      "shard=${SLURM_ARRAY_TASK_ID:-${JOB_COMPLETION_INDEX:?"
      "set by sbatch --array or a Kubernetes Indexed Job}}\n"
      "mkdir -p \"$out/slurm/logs\" \"$out/shards\"\n"
      "exec >\"$out/slurm/logs/shard-$shard.out\" 2>&1\n";
  text += "exec \"$huddle\" experiment \"$experiment\" --shard \"$shard/$shards\" -j " +
          std::to_string(job.cpus_per_task) + " --out \"$out/shards/$shard\"\n";
  return text;
}

std::string merge_script(const SlurmJob& job) {
  std::string text =
      "#!/bin/bash\n"
      "# The merge of an experiment's shards into its results, written by `huddle experiment\n"
      "# --slurm`: submit it with `sbatch --dependency=afterok:ID merge.sbatch`, ID the job id\n"
      "# of run.sbatch's array, so that it runs once every shard has finished.\n";
  text += directives(job.job_name + "-merge", 1, job.time_limit);
  // A failed shard makes the dependency one that can never be met: end the merge then, instead
  // of leaving it pending for ever.
  text += "#SBATCH --kill-on-invalid-dep=yes\n";
  text += "set -euo pipefail\n";
  text += "huddle=" + quoted_path(job.huddle) + "\n";
  text += "out=" + quoted_path(job.out_dir) + "\n";
  text += "shards=" + std::to_string(job.shards) + "\n";
  text +=
      "mkdir -p \"$out/slurm/logs\"\n"
      "exec >\"$out/slurm/logs/merge.out\" 2>&1\n"
      "# Every shard by its index, so that a missing one is an error, not a smaller result.\n"
      "shard_dirs=()\n"
      "for ((shard = 0; shard < shards; ++shard)); do shard_dirs+=(\"$out/shards/$shard\"); done\n"
      "exec \"$huddle\" experiment merge \"${shard_dirs[@]}\" --out \"$out\"\n";
  return text;
}

WrittenScripts write_slurm_scripts(const SlurmJob& job) {
  WrittenScripts written;
  for (const std::string& error : slurm_job_errors(job)) {
    written.error += (written.error.empty() ? "" : "; ") + error;
  }
  if (!written.error.empty()) return written;

  const fs::path dir = job.out_dir / "slurm";
  std::error_code ec;
  fs::create_directories(dir / "logs", ec);
  if (ec) {
    written.error = "cannot create " + (dir / "logs").string() + ": " + ec.message();
    return written;
  }
  const SlurmScripts scripts{dir / "run.sbatch", dir / "merge.sbatch"};
  const std::array<std::pair<fs::path, std::string>, 2> files{
      {{scripts.array, array_script(job)}, {scripts.merge, merge_script(job)}}};
  for (const auto& [path, text] : files) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      written.error = "cannot write " + path.string() + ": " + std::strerror(errno);
      return written;
    }
    // Only for running one by hand (`./run.sbatch` fails without an index anyway): sbatch
    // needs no execute bit, so a file system without one is no error.
    fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
  }
  written.scripts = scripts;
  return written;
}

Submission submit_slurm_jobs(const SlurmScripts& scripts, const std::string& sbatch) {
  Submission submission;
  std::string error;
  const std::optional<std::string> array_job = sbatch_one(sbatch, {scripts.array.string()}, error);
  if (!array_job) {
    submission.error = "cannot submit the array: " + error;
    return submission;
  }
  const std::optional<std::string> merge_job =
      sbatch_one(sbatch, {"--dependency=afterok:" + *array_job, scripts.merge.string()}, error);
  if (!merge_job) {
    submission.error = "the array is job " + *array_job + " (still queued: `scancel " + *array_job +
                       "` removes it), but cannot submit the merge: " + error;
    return submission;
  }
  submission.jobs = SubmittedJobs{*array_job, *merge_job};
  return submission;
}

}  // namespace huddle::experiment
