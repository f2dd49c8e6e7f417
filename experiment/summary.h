// An experiment's trials summarised: per configuration and measure the figures of stats.h, the
// histograms of the Samples measures on bins shared by every configuration, the shares of the
// Breakdown measures, how the trials ended, and Student's and Welch's tests between every pair
// of configurations (in a sweep, every pair that differs in one thing only). The tables, CSV, JSON,
// plots and HTML of report.h are made from this alone, and it depends on the trials only, not on
// the order they finished in: the same trials, however shuffled or sharded, give the same summary.
#pragma once

#include <string>
#include <vector>

#include "experiment/stats.h"
#include "experiment/trial_result.h"

namespace huddle::experiment {

// One configuration's figures of a measure. Scalar: n trials gave a value, `missing` gave none
// (or a value that is not finite). Samples: n is the number of pooled samples, `missing` the
// trials that gave none. Breakdown: only `missing`, the trials that gave no breakdown.
struct MeasureStats {
  int missing = 0;
  Description description;  // description.n is n
  Interval interval;        // of the mean, at the experiment's confidence
};

// The bins of a Samples measure's histograms, shared by every configuration so that they
// compare: bin i holds [low + i * width, low + (i + 1) * width); they reach the 99th percentile
// of all the samples, and the last bin also holds every sample above it (a long tail). No
// samples anywhere: count = 0.
struct Bins {
  double low = 0;
  double width = 1;
  int count = 0;
};

struct BreakdownShare {
  std::string name;
  double total = 0;  // summed over the configuration's trials, in the measure's unit
  double share = 0;  // of the configuration's total over every name, 0 to 1 (0 if that is 0)
};

struct ConfigurationMeasure {
  std::string configuration;
  MeasureStats stats;                     // Scalar, Samples
  std::vector<int> histogram;             // Samples: samples per bin of MeasureSummary::bins
  std::vector<BreakdownShare> breakdown;  // Breakdown: every name of the measure, in order
  double breakdown_total = 0;             // Breakdown: the sum of the totals
};

// Both tests of "configurations `first` and `second` have the same mean", first before second in
// the experiment's order.
struct PairwiseTest {
  std::string first;
  std::string second;
  TTest student;
  TTest welch;
};

struct MeasureSummary {
  MeasureInfo info;
  std::vector<ConfigurationMeasure> configurations;  // in the experiment's order
  Bins bins;                                         // Samples
  std::vector<PairwiseTest> tests;                   // Scalar, Samples: every pair (with a
                                                     // sweep: those differing in one thing)
};

struct EndingCount {
  std::string ending;
  int count = 0;
};

// How one configuration's trials ended: every ending seen in the experiment, in a fixed order
// ("goal", "back_line", "post", "time_limit", "full_time", then any other by name), zero
// counts included, so that the configurations' rows line up.
struct ConfigurationEndings {
  std::string configuration;
  int trials = 0;
  std::vector<EndingCount> endings;
};

// ADAPT: how a configuration's home weights moved over its trials' matches (a league's, or
// one), averaged over the trials: mean[k][p] is play p's mean weight at the end of match k+1.
struct WeightsTrajectory {
  std::string configuration;
  std::vector<std::string> plays;         // in playbook order
  std::vector<std::vector<double>> mean;  // per match, per play
  // Per play, the trials whose weights after their last match put it heaviest (ties: the first
  // in playbook order): means can hide leagues that learnt opposite plays.
  std::vector<int> heaviest_at_end;
  int trials = 0;  // how many trials the means are over
};

struct ExperimentSummary {
  ExperimentInfo info;
  std::vector<ConfigurationEndings> endings;  // in the experiment's order
  std::vector<MeasureSummary> measures;       // in the experiment's order
  std::vector<WeightsTrajectory> weights;     // the configurations whose home team adapts
};

// Sorts the trials by their configuration's place in `info` and their index, then summarises
// them. A trial of a configuration `info` does not name, or two trials with the same
// configuration and index, are the caller's bug (the runner and the merge check the trials they
// read): std::invalid_argument, naming the trial. A measure a trial does not report is missing
// from that trial.
ExperimentSummary summarise(const ExperimentInfo& info, std::vector<TrialResult> trials);

}  // namespace huddle::experiment
