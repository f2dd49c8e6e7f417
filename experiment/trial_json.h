// The run folder's own files (docs/experiments.md, "The output folder"): `trials.jsonl`, one
// line per finished trial, and `experiment.json`, what the experiment was (its ExperimentInfo
// and a fingerprint of everything that decides its trials), so that a rerun continues only the
// same experiment and a merge combines only shards of one. JSON only here (trial_json.cpp).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "experiment/trial_result.h"

namespace huddle::experiment {

// One trial as one line of JSON, without the newline. Numbers are written exactly (the
// shortest text that reads back to the same double), so a trial read back is the same trial.
std::string trial_json_line(const TrialResult& trial);

// A line of trials.jsonl read back; nullopt with `error` when it is not one.
std::optional<TrialResult> read_trial_line(std::string_view line, std::string& error);

// experiment.json: the experiment and its fingerprint, pretty-printed, ending in a newline.
std::string experiment_json(const ExperimentInfo& info, std::string_view fingerprint);

struct ExperimentRecord {
  ExperimentInfo info;
  std::string fingerprint;
};
std::optional<ExperimentRecord> read_experiment_json(std::string_view text, std::string& error);

}  // namespace huddle::experiment
