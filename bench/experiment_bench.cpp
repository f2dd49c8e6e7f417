// What the experiment runner costs and how it scales (release preset):
//   cmake --preset release && cmake --build --preset release --target experiment_bench
//   build/release/bench/experiment_bench [--repeat N] [--trials N]
// The work: bench/experiment_bench.toml, short legged matches (2 x 30 s, both teams playing)
// over N trials (default 8). Three ways to play the same matches, interleaved --repeat times
// (default 3) so that a machine's slow spell hits all three alike; each figure is the best run:
//   bare    the matches alone, one after another: each MatchConfig the runner would build
//           (trial_match_config), Match::run with no log, no metrics, no files;
//   -j 1    run_experiment on one thread into a fresh folder: each match with its records
//           kept (sim/match/match_log.h's MatchRecorder), the metrics computed from them, each
//           trial appended to trials.jsonl, and at the end the summary, the tables, JSON, CSV,
//           plots and report;
//   -j 2    the same on two threads.
// The -j 1 and -j 2 folders must hold the same trials.jsonl and results.json, byte for byte;
// the bench checks it. Targets (issue 12): -j 2 at least 1.8x the trials per second of -j 1
// (on a machine with two idle cores), and the runner's own cost, -j 1 over bare, under 5 %.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>

#include "compiler/diag/source.h"
#include "experiment/experiment_file.h"
#include "experiment/runner.h"
#include "experiment/trial.h"
#include "sim/match/match.h"

namespace huddle {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double bare(const experiment::ExperimentSpec& spec) {
  const auto start = Clock::now();
  for (const experiment::ConfigurationSpec& c : spec.configurations) {
    for (int i = 0; i < spec.info.trials; ++i) {
      sim::match::Match match(
          experiment::trial_match_config(c, experiment::trial_seed(spec.info.seed, i)));
      match.run();
    }
  }
  return seconds_since(start);
}

double runner(const experiment::ExperimentSpec& spec, int jobs, const fs::path& out) {
  fs::remove_all(out);
  experiment::RunOptions options;
  options.out_dir = out.string();
  options.jobs = jobs;
  const auto start = Clock::now();
  const experiment::RunReport report = experiment::run_experiment(spec, options);
  const double elapsed = seconds_since(start);
  if (!report.ok || !report.complete) {
    std::fprintf(stderr, "experiment_bench: the run failed: %s\n", report.error.c_str());
    std::exit(1);
  }
  return elapsed;
}

std::string read(const fs::path& path) {
  std::string error;
  return diag::read_file(path.string(), error).value_or("");
}

int main_bench(int argc, char** argv) {
  int repeat = 3;
  int trials = 8;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.starts_with("--repeat=")) {
      repeat = std::max(1, std::atoi(argv[i] + 9));
    } else if (arg.starts_with("--trials=")) {
      trials = std::max(1, std::atoi(argv[i] + 9));
    } else {
      std::fprintf(stderr, "usage: experiment_bench [--repeat=N] [--trials=N]\n");
      return 2;
    }
  }
  diag::SourceManager sources;
  const std::string file = std::string(HUDDLE_SOURCE_DIR) + "/bench/experiment_bench.toml";
  experiment::ReadExperimentOutput read_file = experiment::read_experiment_file(sources, file);
  if (!read_file.output.experiment) {
    std::fprintf(stderr, "experiment_bench: %s does not read\n", file.c_str());
    return 1;
  }
  experiment::ExperimentSpec spec = *read_file.output.experiment;
  spec.info.trials = trials;

  const fs::path scratch = fs::temp_directory_path() / "huddle-experiment-bench";
  double best_bare = 1e300, best_one = 1e300, best_two = 1e300;
  for (int r = 0; r < repeat; ++r) {
    best_bare = std::min(best_bare, bare(spec));
    best_one = std::min(best_one, runner(spec, 1, scratch / "j1"));
    best_two = std::min(best_two, runner(spec, 2, scratch / "j2"));
  }
  const bool same =
      read(scratch / "j1" / "trials.jsonl") == read(scratch / "j2" / "trials.jsonl") &&
      read(scratch / "j1" / "results.json") == read(scratch / "j2" / "results.json");
  fs::remove_all(scratch);

  const int n = static_cast<int>(spec.configurations.size()) * trials;
  std::printf("%d trials (%zu configurations x %d), best of %d\n", n, spec.configurations.size(),
              trials, repeat);
  std::printf("%-8s %10s %12s\n", "run", "wall s", "trials/s");
  std::printf("%-8s %10.3f %12.2f\n", "bare", best_bare, n / best_bare);
  std::printf("%-8s %10.3f %12.2f\n", "-j 1", best_one, n / best_one);
  std::printf("%-8s %10.3f %12.2f\n", "-j 2", best_two, n / best_two);
  std::printf("speed-up from -j 1 to -j 2: %.2fx (target >= 1.8x)\n", best_one / best_two);
  std::printf("runner's own cost, -j 1 over bare: %+.1f %% (target < 5 %%)\n",
              100.0 * (best_one / best_bare - 1));
  std::printf("-j 1 and -j 2 results identical: %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}

}  // namespace
}  // namespace huddle

int main(int argc, char** argv) { return huddle::main_bench(argc, argv); }
