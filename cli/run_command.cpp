// huddle run [--home FILE] [--away FILE] [--profile NAME] [--seed N] [--half-seconds S]
//            [--halftime-seconds S] [--latency S] [--jitter S] [--loss F] [fault flags]
//            [--home-weights FILE] [--away-weights FILE] [--log FILE] [--json]
// Compiles both playbooks, plays one headless match as fast as the machine allows (sim/match),
// and prints the metrics computed from the match's log.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.h"
#include "cli/diagnostic_output.h"
#include "cli/flags.h"
#include "compiler/compile.h"
#include "compiler/diag/source.h"
#include "sim/match/match.h"
#include "sim/match/metrics.h"
#include "sim/match/weights_file.h"

namespace huddle::cli {

namespace {

constexpr std::string_view kName = "run";

struct Options {
  MatchFlags match;  // the default match: see MatchFlags
  std::string log_path;
  // ADAPT: each team's learnt weights, read at the start when the file exists and written at
  // the end ("": none).
  std::array<std::string, 2> weights_paths;
  bool json = false;
};

// Parses the flags; on a usage error prints it and returns nullopt.
std::optional<Options> parse(std::span<const std::string_view> args) {
  Options o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const FlagArgument argument = split_flag(args[i]);
    const std::string_view flag = argument.flag;
    if (flag == "--json") {
      if (argument.value) {
        usage_error(kName, "`--json` takes no value");
        return std::nullopt;
      }
      o.json = true;
      continue;
    }
    if (const MatchFlagResult read = read_match_flag(kName, argument, args, i, o.match);
        read != MatchFlagResult::NotMatchFlag) {
      if (read == MatchFlagResult::Bad) return std::nullopt;
      continue;
    }
    std::string* path = flag == "--log"            ? &o.log_path
                        : flag == "--home-weights" ? &o.weights_paths[0]
                        : flag == "--away-weights" ? &o.weights_paths[1]
                                                   : nullptr;
    if (path == nullptr) {
      unknown_argument(kName, flag);
      return std::nullopt;
    }
    const std::optional<std::string_view> value = flag_value(kName, argument, args, i);
    if (!value) return std::nullopt;
    if (value->empty()) {
      bad_value(kName, flag, "a file name", *value);
      return std::nullopt;
    }
    *path = std::string(*value);
  }
  return o;
}

// Compiles one playbook. nullptr with the exit code in `exit` when it cannot be read (2) or has
// errors (1, its diagnostics printed as `huddle check` prints them).
std::shared_ptr<const ir::Playbook> compile_playbook(const std::string& path,
                                                     const diag::WarningPolicy& warnings,
                                                     int& exit) {
  diag::SourceManager sources;
  compiler::FileCompileOutput compiled = compiler::compile_file(sources, path, warnings);
  if (compiled.read_error) {
    std::fprintf(stderr, "huddle run: %s\n", compiled.read_error->c_str());
    exit = std::max(exit, kExitUsage);
    return nullptr;
  }
  compiler::CompileOutput& output = compiled.output;
  if (!output.playbook) {
    print_diagnostics(output.diagnostics.all(), sources, {compiled.file}, OutputFormat::Text,
                      stderr, warnings, output.silenced);
    exit = std::max(exit, kExitInvalid);
    return nullptr;
  }
  return std::make_shared<const ir::Playbook>(std::move(*output.playbook));
}

std::string label(const std::string& name) {
  return name.empty() ? std::string(sim::match::kNoneName) : name;
}

double percent(double part, double whole) { return whole > 0 ? 100.0 * part / whole : 0.0; }

void print_summary(const sim::match::MatchMetrics& m) {
  const auto& home = m.teams[0];
  const auto& away = m.teams[1];
  std::printf("%s (home) %d - %d %s (away)\n", home.name.c_str(), m.score[0], m.score[1],
              away.name.c_str());
  std::printf("profile %s, %d a side, seed %llu: %.1f s of match time, %.1f s of play\n",
              m.profile.c_str(), m.team_size, static_cast<unsigned long long>(m.seed),
              m.match_seconds, m.played_seconds);
  for (const auto& t : m.teams) {
    std::printf("\n%s: %s, coordination %s, %d goal%s\n", t.team == 0 ? "home" : "away",
                t.name.c_str(), t.scheme.c_str(), t.goals, t.goals == 1 ? "" : "s");
    std::printf("  time per play:\n");
    for (const auto& p : t.time_per_play) {
      std::printf("    %-28s %8.1f s %5.1f %%\n", label(p.name).c_str(), p.seconds,
                  percent(p.seconds, m.played_seconds));
    }
    std::printf("  field players on the same play: %.1f %% of the time of play\n",
                100.0 * t.strategy_agreement);
    std::printf("  time per role (s of play on the field):\n");
    for (const auto& r : t.robots) {
      std::printf("    robot %d:", r.number);
      bool any = false;
      for (const auto& role : r.time_per_role) {
        if (role.seconds <= 0) continue;
        std::printf("%s %s %.1f", any ? "," : "", label(role.name).c_str(), role.seconds);
        any = true;
      }
      if (!any) std::printf(" -");
      if (r.off_seconds > 0) std::printf("; off the field %.1f", r.off_seconds);
      std::printf("\n");
    }
    const auto& b = t.between_role_changes;
    std::printf("  role changes: %d (%.2f per minute)\n", t.role_changes,
                t.role_switches_per_minute);
    if (b.count > 0) {
      std::printf("  time between role changes: %.2f +- %.2f s of play (%d interval%s)\n", b.mean,
                  b.stddev, b.count, b.count == 1 ? "" : "s");
    } else {
      std::printf("  time between role changes: - (fewer than two changes per robot)\n");
    }
    std::printf(
        "  oscillations (A -> B -> A within %g s of play): %d, %.1f %% of %d changes after "
        "a change\n",
        m.oscillation_window, t.oscillations, 100.0 * t.oscillation_share, b.count);
    std::printf("  fallback: %.1f robot-seconds of play, %d time%s entered\n", t.fallback_seconds,
                t.fallback_entries, t.fallback_entries == 1 ? "" : "s");
    std::printf("  leader changes: %d\n", t.leader_changes);
    std::printf(
        "  radio: %lld sent, %lld delivered, %lld lost, %lld blacked out, "
        "mean latency %.3f s\n",
        static_cast<long long>(t.network.sent), static_cast<long long>(t.network.delivered),
        static_cast<long long>(t.network.lost), static_cast<long long>(t.network.blacked_out),
        t.network.mean_latency);
  }
}

const char* weights_flag(int team) { return team == 0 ? "--home-weights" : "--away-weights"; }

// The team's learnt weights from `path`, when the file exists: into `setup`. False, with the
// problem printed, for a file that does not read or a playbook that does not adapt.
bool read_learnt_weights(const std::string& path, int team, sim::match::TeamSetup& setup,
                         int& matches) {
  const ir::Playbook& playbook = *setup.playbook;
  if (!playbook.adaptation.enabled) {
    usage_error(kName, std::string(weights_flag(team)) + ": " + playbook.source +
                           " does not adapt (no ADAPT line): it learns no weights");
    return false;
  }
  std::error_code missing;
  if (!std::filesystem::exists(path, missing)) return true;  // a league's first match
  std::string error;
  const std::optional<std::string> text = diag::read_file(path, error);
  if (!text) {
    std::fprintf(stderr, "huddle run: cannot read %s: %s\n", path.c_str(), error.c_str());
    return false;
  }
  const std::optional<sim::match::LearntWeights> learnt =
      sim::match::read_weights_file(*text, playbook, error);
  if (!learnt) {
    std::fprintf(stderr, "huddle run: %s: %s\n", path.c_str(), error.c_str());
    return false;
  }
  setup.start_weights = learnt->weights;
  matches = learnt->matches;
  return true;
}

}  // namespace

int run_run(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    std::fputs(command_named(kName).usage.data(), stdout);
    return kExitOk;
  }
  std::optional<Options> options = parse(args);
  if (!options || !resolve_default_playbooks(kName, options->match)) return kExitUsage;

  int exit = kExitOk;
  const MatchFlags& flags = options->match;
  auto home = compile_playbook(flags.home, flags.warnings, exit);
  auto away = compile_playbook(flags.away, flags.warnings, exit);
  if (!home || !away) return exit;

  sim::match::MatchConfig config = sim::match::match_config(flags.options);
  config.teams[0].playbook = std::move(home);
  config.teams[1].playbook = std::move(away);
  // As fast as the machine allows: with a second core the agents decide while physics steps.
  config.agents_thread = std::thread::hardware_concurrency() > 1;
  std::array<int, 2> matches_learnt = {0, 0};
  for (int team = 0; team < 2; ++team) {
    const std::string& path = options->weights_paths[static_cast<std::size_t>(team)];
    if (!path.empty() &&
        !read_learnt_weights(path, team, config.teams[static_cast<std::size_t>(team)],
                             matches_learnt[static_cast<std::size_t>(team)])) {
      return kExitUsage;
    }
  }
  if (const auto why = sim::match::unplayable(config)) return usage_error(kName, *why);

  sim::match::StringLogSink log;
  std::array<std::string, 2> learnt_text;
  try {
    sim::match::Match match(std::move(config), &log);
    match.run();
    for (int team = 0; team < 2; ++team) {
      const auto t = static_cast<std::size_t>(team);
      if (options->weights_paths[t].empty()) continue;
      learnt_text[t] = sim::match::weights_file_text(
          match.playbook(team), {match.team_weights(team), matches_learnt[t] + 1});
    }
  } catch (const std::exception& e) {
    // A configuration that passed the checks above but an agent refused (e.g. a greedy
    // playbook without the prelude's roles).
    return usage_error(kName, e.what());
  }

  std::string error;
  const auto parsed = sim::match::read_match_log(log.text(), error);
  if (!parsed) {
    std::fprintf(stderr, "huddle run: internal error: the match's own log does not read: %s\n",
                 error.c_str());
    return kExitUsage;
  }
  if (!options->log_path.empty() &&
      !diag::write_file_atomically(options->log_path, log.text(), error)) {
    std::fprintf(stderr, "huddle run: cannot write %s: %s\n", options->log_path.c_str(),
                 error.c_str());
    return kExitUsage;
  }
  for (std::size_t t = 0; t < 2; ++t) {
    const std::string& path = options->weights_paths[t];
    if (!path.empty() && !diag::write_file_atomically(path, learnt_text[t], error)) {
      std::fprintf(stderr, "huddle run: cannot write %s: %s\n", path.c_str(), error.c_str());
      return kExitUsage;
    }
  }
  const sim::match::MatchMetrics metrics = sim::match::compute_metrics(*parsed);
  if (options->json) {
    const std::string json = sim::match::metrics_json(metrics);
    std::fwrite(json.data(), 1, json.size(), stdout);
  } else {
    print_summary(metrics);
  }
  return kExitOk;
}

}  // namespace huddle::cli
