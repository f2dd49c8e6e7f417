// huddle experiment FILE [-j N] [--out DIR] [--shard I/N] [--list]
// huddle experiment FILE --slurm [--shards N] [--submit] [--out DIR]
// huddle experiment merge DIR... [--out DIR]
// Reads and checks an experiment file (experiment/experiment_file.h), then plays its trials into
// the output folder (experiment/runner.h), prints progress while it does, and the results' table
// when they are complete; or writes (and submits) the Slurm job array that plays it in shards;
// or merges shards' folders.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.h"
#include "cli/diagnostic_output.h"
#include "cli/flags.h"
#include "compiler/diag/source.h"
#include "experiment/experiment_file.h"
#include "experiment/outputs.h"
#include "experiment/runner.h"
#include "experiment/slurm.h"

namespace huddle::cli {

namespace {

constexpr std::string_view kName = "experiment";
constexpr int kExitInterrupted = 130;  // as a shell reports a command stopped by SIGINT

std::atomic<bool> g_stop{false};

extern "C" void on_interrupt(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C stops at once
}

struct Options {
  std::string file;
  std::vector<std::string> merge_dirs;
  bool merge = false;
  std::string out_dir;
  int jobs = 0;  // 0: every core
  experiment::Shard shard;
  bool shard_given = false;
  bool list = false;
  bool slurm = false;
  int shards = 4;
  bool submit = false;
};

std::optional<Options> parse(std::span<const std::string_view> args) {
  Options o;
  std::size_t i = 0;
  if (!args.empty() && args[0] == "merge") {
    o.merge = true;
    i = 1;
  }
  for (; i < args.size(); ++i) {
    const FlagArgument argument = split_flag(args[i]);
    const std::string_view flag = argument.flag;
    auto no_value = [&] {
      if (!argument.value) return true;
      usage_error(kName, "`" + std::string(flag) + "` takes no value");
      return false;
    };
    if (flag == "--list" || flag == "--slurm" || flag == "--submit") {
      if (!no_value()) return std::nullopt;
      (flag == "--list" ? o.list : flag == "--slurm" ? o.slurm : o.submit) = true;
      continue;
    }
    if (flag == "-j" || flag == "--jobs" || flag == "--shards") {
      const auto value = flag_value(kName, argument, args, i);
      if (!value) return std::nullopt;
      const auto n = parse_whole<int>(*value);
      if (!n || *n < 1 || *n > 4096) {
        bad_value(kName, flag, "a whole number from 1 to 4096", *value);
        return std::nullopt;
      }
      (flag == "--shards" ? o.shards : o.jobs) = *n;
      continue;
    }
    if (flag == "--shard") {
      const auto value = flag_value(kName, argument, args, i);
      if (!value) return std::nullopt;
      const auto shard = experiment::parse_shard(*value);
      if (!shard) {
        bad_value(kName, flag, "I/N with 0 <= I < N (e.g. 2/4)", *value);
        return std::nullopt;
      }
      o.shard = *shard;
      o.shard_given = true;
      continue;
    }
    if (flag == "--out") {
      const auto value = flag_value(kName, argument, args, i);
      if (!value) return std::nullopt;
      if (value->empty()) {
        bad_value(kName, flag, "a folder", *value);
        return std::nullopt;
      }
      o.out_dir = std::string(*value);
      continue;
    }
    if (flag.starts_with("-") && flag != "-") {
      unknown_argument(kName, flag);
      return std::nullopt;
    }
    if (o.merge) {
      o.merge_dirs.emplace_back(args[i]);
    } else if (o.file.empty()) {
      o.file = std::string(args[i]);
    } else {
      usage_error(kName, "one experiment file at a time (found `" + o.file + "` and `" +
                             std::string(args[i]) + "`)");
      return std::nullopt;
    }
  }
  if (o.merge) {
    if (o.merge_dirs.empty()) {
      usage_error(kName, "`merge` needs the folders to merge");
      return std::nullopt;
    }
    if (o.out_dir.empty()) {
      usage_error(kName, "`merge` needs `--out DIR`, the folder of the merged results");
      return std::nullopt;
    }
    return o;
  }
  if (o.file.empty()) {
    usage_error(kName, "no experiment file given");
    return std::nullopt;
  }
  if (o.slurm && o.shard_given) {
    usage_error(kName,
                "`--slurm` writes a job whose tasks each take a `--shard`: give `--shards N`");
    return std::nullopt;
  }
  if (o.submit && !o.slurm) {
    usage_error(kName, "`--submit` submits the job `--slurm` writes: give both");
    return std::nullopt;
  }
  return o;
}

std::string minutes_and_seconds(double seconds) {
  const long s = std::lround(seconds);
  if (s < 60) return std::to_string(s) + " s";
  return std::to_string(s / 60) + " min " + std::to_string(s % 60) + " s";
}

// Progress on stderr: a bar redrawn in place on a terminal, a plain line every 5 % otherwise.
class ProgressPrinter {
 public:
  ProgressPrinter() : terminal_(::isatty(STDERR_FILENO) == 1) {}

  void operator()(const experiment::Progress& p) {
    const int percent = p.total > 0 ? p.done * 100 / p.total : 100;
    const int played = p.done - p.resumed;
    std::string left;
    if (played > 0 && p.done < p.total) {
      left = ", about " + minutes_and_seconds(p.elapsed / played * (p.total - p.done)) + " left";
    }
    if (terminal_) {
      constexpr int kWidth = 30;
      const int filled = percent * kWidth / 100;
      std::fprintf(stderr, "\r\033[K[%s%s] %d/%d trials%s", std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, '.').c_str(), p.done, p.total, left.c_str());
      if (p.done == p.total) std::fputc('\n', stderr);
    } else if (p.last == nullptr || percent / 5 != last_step_ || p.done == p.total) {
      if (p.last == nullptr && p.resumed > 0) {
        std::fprintf(stderr, "huddle experiment: %d of %d trials already in the folder\n",
                     p.resumed, p.total);
      }
      if (p.last != nullptr || p.done == p.total) {
        std::fprintf(stderr, "huddle experiment: %d/%d trials (%d %%)%s\n", p.done, p.total,
                     percent, left.c_str());
      }
      last_step_ = percent / 5;
    }
    std::fflush(stderr);
  }
  void interrupted() {
    if (terminal_) std::fputc('\n', stderr);
  }

 private:
  bool terminal_;
  int last_step_ = -1;
};

int print_results(const std::string& dir) {
  std::string error;
  const std::string table_path = (std::filesystem::path(dir) / experiment::kTableFile).string();
  if (const auto table = diag::read_file(table_path, error)) std::fputs(table->c_str(), stdout);
  std::printf("\nresults in %s: %s, %s, %s and the plots\n", dir.c_str(),
              experiment::kResultsJsonFile, experiment::kResultsCsvFile, experiment::kReportFile);
  return kExitOk;
}

int run_merge(const Options& o) {
  const experiment::MergeReport report = experiment::merge_folders(o.merge_dirs, o.out_dir);
  if (!report.ok) {
    std::fprintf(stderr, "huddle experiment merge: %s\n", report.error.c_str());
    return kExitUsage;
  }
  if (!report.complete) {
    std::fprintf(stderr,
                 "huddle experiment merge: %s holds %d of the experiment's %d trials; merge "
                 "the other shards too for its results\n",
                 o.out_dir.c_str(), report.trials, report.expected);
    return kExitOk;
  }
  return print_results(o.out_dir);
}

int run_slurm(const Options& o, const experiment::ExperimentSpec& spec,
              const std::string& out_dir) {
  const experiment::SlurmJob job =
      experiment::slurm_job_for(o.file, out_dir, spec.info.name, o.shards, o.jobs > 0 ? o.jobs : 1);
  const experiment::WrittenScripts written = experiment::write_slurm_scripts(job);
  if (!written.scripts) {
    std::fprintf(stderr, "huddle experiment: %s\n", written.error.c_str());
    return kExitUsage;
  }
  std::printf("wrote %s and %s\n", written.scripts->array.c_str(), written.scripts->merge.c_str());
  if (!o.submit) return kExitOk;
  const experiment::Submission submitted = experiment::submit_slurm_jobs(*written.scripts);
  if (!submitted.jobs) {
    std::fprintf(stderr, "huddle experiment: %s\n", submitted.error.c_str());
    return kExitUsage;
  }
  std::printf("submitted job array %s (%d tasks) and merge job %s\n",
              submitted.jobs->array_job.c_str(), o.shards, submitted.jobs->merge_job.c_str());
  return kExitOk;
}

}  // namespace

int run_experiment(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    std::fputs(command_named(kName).usage.data(), stdout);
    return kExitOk;
  }
  const std::optional<Options> options = parse(args);
  if (!options) return kExitUsage;
  const Options& o = *options;
  if (o.merge) return run_merge(o);

  diag::SourceManager sources;
  experiment::ReadExperimentOutput read = experiment::read_experiment_file(sources, o.file);
  if (read.read_error) {
    std::fprintf(stderr, "huddle experiment: %s\n", read.read_error->c_str());
    return kExitUsage;
  }
  if (!read.output.experiment) {
    print_diagnostics(read.output.problems, sources, {0}, OutputFormat::Text, stderr);
    return kExitInvalid;
  }
  const experiment::ExperimentSpec& spec = *read.output.experiment;
  const std::string out_dir =
      o.out_dir.empty() ? (std::filesystem::path("results") / spec.info.name).string() : o.out_dir;
  if (o.list) {
    std::printf("%s: %s\n%zu configurations x %d trials, seed %llu\n", spec.info.name.c_str(),
                spec.info.title.c_str(), spec.configurations.size(), spec.info.trials,
                static_cast<unsigned long long>(spec.info.seed));
    for (const auto& c : spec.configurations) std::printf("  %s\n", c.info.name.c_str());
    return kExitOk;
  }
  if (o.slurm) return run_slurm(o, spec, out_dir);

  experiment::RunOptions run;
  run.out_dir = out_dir;
  run.jobs =
      o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run.shard = o.shard;
  run.stop = &g_stop;
  ProgressPrinter printer;
  run.on_progress = [&](const experiment::Progress& p) { printer(p); };
  std::signal(SIGINT, on_interrupt);
  const experiment::RunReport report = experiment::run_experiment(spec, run);
  std::signal(SIGINT, SIG_DFL);
  if (!report.ok) {
    std::fprintf(stderr, "huddle experiment: %s\n", report.error.c_str());
    return kExitUsage;
  }
  if (report.interrupted) {
    printer.interrupted();
    std::fprintf(stderr,
                 "huddle experiment: interrupted; %d of %d trials are in %s (run the same "
                 "command again to go on)\n",
                 report.resumed + report.played, report.shard_total, out_dir.c_str());
    return kExitInterrupted;
  }
  if (!report.complete) {
    std::fprintf(stderr,
                 "huddle experiment: shard %d/%d done: %d trials in %s (`huddle experiment "
                 "merge` combines the shards)\n",
                 o.shard.index, o.shard.count, report.shard_total, out_dir.c_str());
    return kExitOk;
  }
  return print_results(out_dir);
}

}  // namespace huddle::cli
