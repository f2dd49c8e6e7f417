// One trial of an experiment: the match its configuration and index make, played headless, and
// what it measured (the experiment's measures, computed from the match's own typed records:
// sim/match/metrics.h, and the trial's ending).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "experiment/experiment_file.h"
#include "experiment/trial_result.h"
#include "sim/match/match_config.h"

namespace huddle::experiment {

// The seed of trial `index`: derived from the experiment's seed and the index alone, so trial
// i of every configuration meets the same match (common random numbers), whatever -j or shard.
std::uint64_t trial_seed(std::uint64_t experiment_seed, int index);

// The seed of match `match` (0-based) of a trial's league: the trial's own for the first.
std::uint64_t league_match_seed(std::uint64_t trial_seed, int match);

// The match trial `index` of configuration `configuration` plays.
sim::match::MatchConfig trial_match_config(const ConfigurationSpec& configuration,
                                           std::uint64_t seed);

// Plays the trial and measures it. Polls `stop` between ticks: set, the trial is abandoned
// (nullopt). Throws std::invalid_argument when the match cannot be played (the configuration's
// problems, sim/match/match_config.h).
std::optional<TrialResult> run_trial(const ExperimentSpec& spec, std::size_t configuration,
                                     int index, const std::atomic<bool>* stop = nullptr);

// What decides every trial of the experiment and its results, hashed: its name and title, its
// measures, trials and seed, and each
// configuration's whole match (match_config_json) with its playbooks' IR hashes. Two runs with
// the same fingerprint play the same trials.
std::string experiment_fingerprint(const ExperimentSpec& spec);

}  // namespace huddle::experiment
