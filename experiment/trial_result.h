// What one trial of an experiment measured, and what the summary needs to know of the
// experiment to read it: the plain records the runner writes (one JSON line per trial in the
// output folder, trial_json.cpp), the merge combines and the summary (summary.h) turns into
// tables, plots and statistics. No JSON here.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace huddle::experiment {

// One parameter of a configuration, as its results show it: e.g. scheme = "plays",
// latency = "0.5" (a sweep's axes are parameters too). Values are text, written as given.
struct Parameter {
  std::string name;
  std::string value;
};

struct ConfigurationInfo {
  std::string name;                   // unique in the experiment, e.g. "DSI", "plays/0.5/0.1"
  std::vector<Parameter> parameters;  // in the experiment file's order, then the sweep's axes
};

enum class MeasureKind : std::uint8_t {
  Scalar,     // one number per trial (or none: e.g. a trial that did not complete)
  Samples,    // a list of numbers per trial, pooled over the trials (e.g. every interval
              // between two role changes)
  Breakdown,  // seconds per name per trial (time per play, per role, per role/action), summed
              // over the trials
};

// How a kind is named in the files: "scalar", "samples", "breakdown".
inline const char* measure_kind_name(MeasureKind kind) {
  switch (kind) {
    case MeasureKind::Scalar:
      return "scalar";
    case MeasureKind::Samples:
      return "samples";
    case MeasureKind::Breakdown:
      return "breakdown";
  }
  return "scalar";
}

struct MeasureInfo {
  std::string name;  // e.g. "completion_seconds", "home.between_role_changes"
  MeasureKind kind = MeasureKind::Scalar;
  std::string unit;         // e.g. "s", "1/min", "" for a count
  std::string description;  // one line for the report
};

struct NamedValue {
  std::string name;
  double value = 0;
};

// One measure's value in one trial; which member holds it is the measure's kind.
struct MeasureValue {
  std::string measure;
  std::optional<double> scalar;       // Scalar; none: not defined for this trial
  std::vector<double> samples;        // Samples
  std::vector<NamedValue> breakdown;  // Breakdown, names in a fixed order
};

struct TrialResult {
  std::string configuration;  // ConfigurationInfo::name
  int index = 0;              // 0-based within its configuration
  std::uint64_t seed = 0;     // the match's seed (derived from the experiment's seed and index)
  // How it ended: "goal", "back_line", "post", "time_limit" (a trial); "full_time" (a match).
  std::string ending;
  double seconds = 0;                // s, match time at the end (a league's: its matches' sum)
  std::vector<MeasureValue> values;  // in the experiment's measure order
  // ADAPT: the home team's weights at the end of each of the trial's matches (one, or a
  // league's), every play by name in playbook order; empty when the home team does not adapt.
  std::vector<std::vector<NamedValue>> weights_by_match;
};

// What the summary needs of the experiment itself.
struct ExperimentInfo {
  std::string name;   // the file's stem, e.g. "ball_advancement"
  std::string title;  // one line, from the file
  std::uint64_t seed = 0;
  int trials = 0;                                 // per configuration
  double confidence = 0.90;                       // of the intervals
  std::vector<ConfigurationInfo> configurations;  // in the file's order
  std::vector<MeasureInfo> measures;              // in the file's order
  // The sweep's axes (parameter names), in order: the heat maps' axes when there are two.
  std::vector<std::string> sweep_axes;
};

}  // namespace huddle::experiment
