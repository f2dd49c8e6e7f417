// A trial of an experiment played with its whole match log kept, for tests that look at what
// happened in it (who took the ball, which roles changed when), not only at what it measured:
// the match run_trial() plays (the same configuration, seed and set-up), read back typed.
#pragma once

#include <gtest/gtest.h>

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "compiler/diag/source.h"
#include "experiment/experiment_file.h"
#include "experiment/trial.h"
#include "sim/match/match.h"
#include "sim/match/match_log.h"

namespace huddle::experiment::testing {

// The experiment file at `path` (from the repository root, where the tests run), which must
// read without a problem.
inline ExperimentSpec read_experiment(const std::string& path) {
  diag::SourceManager sources;
  ReadExperimentOutput read = read_experiment_file(sources, path);
  EXPECT_FALSE(read.read_error) << *read.read_error;
  EXPECT_TRUE(read.output.problems.empty()) << path << " has problems";
  if (!read.output.experiment) throw std::runtime_error(path + " does not read");
  return std::move(*read.output.experiment);
}

// The configuration named `name`; throws when the experiment has none of that name.
inline std::size_t configuration_index(const ExperimentSpec& spec, const std::string& name) {
  for (std::size_t i = 0; i < spec.configurations.size(); ++i) {
    if (spec.configurations[i].info.name == name) return i;
  }
  throw std::out_of_range("no configuration " + name);
}

// Trial `index` of configuration `configuration`, played to its end, and its log.
inline sim::match::MatchLog trial_log(const ExperimentSpec& spec, std::size_t configuration,
                                      int index) {
  sim::match::MatchConfig config =
      trial_match_config(spec.configurations.at(configuration), trial_seed(spec.info.seed, index));
  sim::match::StringLogSink sink;
  {
    sim::match::Match match(std::move(config), &sink);
    match.run();
  }
  std::string error;
  std::optional<sim::match::MatchLog> log = sim::match::read_match_log(sink.text(), error);
  if (!log) throw std::logic_error("the trial's log does not read: " + error);
  return std::move(*log);
}

}  // namespace huddle::experiment::testing
