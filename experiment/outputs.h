// The files a complete run leaves in its output folder beside trials.jsonl (docs/experiments.md,
// "The output folder"): the summary of every trial (summary.h) as a table, JSON, CSV, one SVG
// per plot and an HTML report with all of them.
#pragma once

#include <string>
#include <vector>

#include "experiment/trial_result.h"

namespace huddle::experiment {

inline constexpr const char* kTableFile = "results.txt";
inline constexpr const char* kResultsJsonFile = "results.json";
inline constexpr const char* kResultsCsvFile = "results.csv";
inline constexpr const char* kReportFile = "report.html";
inline constexpr const char* kPlotsFolder = "plots";

// Summarises `trials` (every trial of the experiment) and writes the files into `dir`. Returns
// "" or what could not be written.
std::string write_outputs(const std::string& dir, const ExperimentInfo& info,
                          const std::vector<TrialResult>& trials);

}  // namespace huddle::experiment
