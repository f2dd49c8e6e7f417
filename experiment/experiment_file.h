// An experiment file (docs/experiments.md): which matches or trials to play, how many, with
// which seed, and what to measure of each. Read from the TOML subset of toml_subset.h and
// checked whole: every problem (an unknown key, a value of the wrong type or out of range, a
// playbook that cannot be read or compiled, an unknown measure or play) is reported with its
// file:line:col in the compiler's diagnostic style, and a file with any problem gives no
// experiment.
//
//   title = "Ball advancement"          seed = 2004        trials = 40
//   measures = ["completion_seconds"]   confidence = 0.90
//   [defaults]            keys every configuration starts from
//   [sweep]               axes: a configuration key and its values; every configuration is
//                         played at every combination
//   [configuration.NAME]  one configuration, in the order of the file
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/diag/source.h"
#include "experiment/trial_result.h"
#include "ir/ir.h"
#include "sim/match/match_config.h"

namespace huddle::experiment {

// A trial's set-up (McMillen & Veloso §4), positions field-relative: x from -1 (our goal line)
// to 1 (theirs), y from -1 (the right touchline, looking at their goal) to 1, so the same file
// plays on either profile.
struct TrialSpec {
  bool opponents = false;
  struct Start {
    int number = 1;
    double x = 0, y = 0;  // field-relative
    double heading = 0;   // rad, 0 towards their goal
  };
  std::vector<Start> start;
  std::optional<std::pair<double, double>> ball;  // field-relative
  bool end_on_goal = true;
  bool end_on_back_line = true;
  bool end_on_post = true;
  double time_limit = 120;  // s
};

// What the home team's coach does by the clock (the experiment's schedule).
struct ScheduleSpec {
  struct Force {
    double at = 0;  // s
    std::string play;
  };
  struct Weight {
    double at = 0;  // s
    std::string play;
    double weight = 0;
  };
  std::vector<Force> force;
  std::vector<Weight> weights;
  // Forces alternate[0] at 0, alternate[1] at `alternate_every`, ... to the end.
  std::vector<std::string> alternate;
  double alternate_every = 0;  // s
};

struct TeamSpec {
  std::string playbook_path;  // as resolved (relative to the experiment file's folder)
  std::shared_ptr<const ir::Playbook> playbook;  // compiled; null: the trial's missing opponents
  std::optional<ir::Scheme> scheme;
  std::optional<double> greedy_hysteresis;  // s; unset: the playbook's
};

struct ConfigurationSpec {
  ConfigurationInfo info;  // name and parameters, as the results show them
  std::array<TeamSpec, 2> teams;
  sim::match::MatchOptions options;  // profile, halves, radio, faults (seed: per trial)
  std::optional<TrialSpec> trial;
  ScheduleSpec schedule;
  // `league`: matches per trial, one after the other, the home team starting each from the
  // weights it learnt in the one before (ADAPT); a trial's measures are their means over the
  // league's matches. 1: a trial is one match.
  int league = 1;
};

struct ExperimentSpec {
  ExperimentInfo info;
  std::vector<ConfigurationSpec> configurations;  // sweeps expanded, in info's order
};

struct ExperimentFileOutput {
  std::optional<ExperimentSpec> experiment;  // when there is no problem
  std::vector<diag::Diagnostic> problems;    // the file's, and its playbooks' errors
};

// Reads and checks the experiment file at `path`, compiling every playbook it names (relative
// paths from the file's folder). The file and its playbooks are added to `sources`, which the
// diagnostics point into. An unreadable experiment file gives `read_error` and nothing else.
struct ReadExperimentOutput {
  ExperimentFileOutput output;
  std::optional<std::string> read_error;  // "cannot read PATH: REASON"
};
ReadExperimentOutput read_experiment_file(diag::SourceManager& sources, const std::string& path);

// The same for text in memory, its playbooks read relative to `folder` (tests).
ExperimentFileOutput read_experiment_text(diag::SourceManager& sources, const std::string& name,
                                          std::string text, const std::string& folder);

// Every measure an experiment may name, with its kind, unit and description (docs/experiments.md
// lists them). Team measures are named `home.X` and `away.X`; `late.X` is X over the later half
// of a league's matches only (matches N/2 + 1 to N of N; a one-match trial's X).
std::vector<MeasureInfo> known_measures();
inline constexpr std::string_view kLatePrefix = "late.";

}  // namespace huddle::experiment
