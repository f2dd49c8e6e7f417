// Hand-made experiments and trials for the summary's and the outputs' tests: the three
// ball-advancement configurations with a Scalar, a Samples and a Breakdown measure, and a
// two-axis sweep.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "experiment/trial_result.h"

namespace huddle::experiment::testing {

inline MeasureValue scalar(const std::string& measure, std::optional<double> value) {
  MeasureValue v;
  v.measure = measure;
  v.scalar = value;
  return v;
}

inline MeasureValue samples(const std::string& measure, std::vector<double> values) {
  MeasureValue v;
  v.measure = measure;
  v.samples = std::move(values);
  return v;
}

inline MeasureValue breakdown(const std::string& measure, std::vector<NamedValue> values) {
  MeasureValue v;
  v.measure = measure;
  v.breakdown = std::move(values);
  return v;
}

inline TrialResult trial(const std::string& configuration, int index, const std::string& ending,
                         std::vector<MeasureValue> values) {
  TrialResult t;
  t.configuration = configuration;
  t.index = index;
  t.seed = 1000 + static_cast<std::uint64_t>(index);
  t.ending = ending;
  t.seconds = 30;
  t.values = std::move(values);
  return t;
}

// Three configurations, three trials each (one of DMI's without a completion time).
inline ExperimentInfo ball_advancement() {
  ExperimentInfo info;
  info.name = "ball_advancement";
  info.title = "Ball advancement";
  info.seed = 7;
  info.trials = 3;
  info.confidence = 0.90;
  info.configurations = {{"DSI", {{"playbook", "ball_advancement_dsi.play"}}},
                         {"DMI", {{"playbook", "ball_advancement_dmi.play"}}},
                         {"switch", {{"playbook", "ball_advancement_switch.play"}}}};
  info.measures = {{"completion_seconds", MeasureKind::Scalar, "s", "time to the goal"},
                   {"between_role_changes", MeasureKind::Samples, "s", "between role changes"},
                   {"time_per_play", MeasureKind::Breakdown, "s", "time in each play"}};
  return info;
}

// Two of the switching trials name a play no other trial names, each a different one, so that the
// breakdown's names come in the order of the trials' indices, not of their finishing.
inline std::vector<TrialResult> ball_advancement_trials() {
  const auto plays = [](double dsi, double dmi, const char* other = nullptr) {
    std::vector<NamedValue> times{{"DSI", dsi}, {"DMI", dmi}};
    if (other != nullptr) times.push_back({other, 0});
    return breakdown("time_per_play", std::move(times));
  };
  return {
      trial("DSI", 0, "goal",
            {scalar("completion_seconds", 30), samples("between_role_changes", {0.5, 1.2}),
             plays(30, 0)}),
      trial(
          "DSI", 1, "goal",
          {scalar("completion_seconds", 32), samples("between_role_changes", {3.9}), plays(32, 0)}),
      trial("DSI", 2, "back_line",
            {scalar("completion_seconds", 31), samples("between_role_changes", {}), plays(31, 0)}),
      trial(
          "DMI", 0, "goal",
          {scalar("completion_seconds", 35), samples("between_role_changes", {7.6}), plays(0, 35)}),
      trial("DMI", 1, "time_limit",
            {scalar("completion_seconds", std::nullopt), samples("between_role_changes", {9.99}),
             plays(0, 60)}),
      trial("DMI", 2, "goal",
            {scalar("completion_seconds", 37), samples("between_role_changes", {}), plays(0, 37)}),
      trial("switch", 0, "goal",
            {scalar("completion_seconds", 33), samples("between_role_changes", {5, 5}),
             plays(15, 18)}),
      trial("switch", 1, "goal",
            {scalar("completion_seconds", 34), samples("between_role_changes", {5}),
             plays(20, 14, "Regroup")}),
      trial("switch", 2, "post",
            {scalar("completion_seconds", 32), samples("between_role_changes", {}),
             plays(16, 16, "Kickoff")}),
  };
}

// Two schemes swept over latency and loss (two values each), one trial per configuration, with
// goals per trial as its Scalar measure; `plays` at latency 2 and loss 0.5 gives no value.
inline ExperimentInfo network_sweep() {
  ExperimentInfo info;
  info.name = "network_sweep";
  info.title = "Network sweep";
  info.seed = 3;
  info.trials = 1;
  info.sweep_axes = {"latency", "loss"};
  info.measures = {{"goals", MeasureKind::Scalar, "", "goals per match"}};
  for (const char* scheme : {"plays", "utility"}) {
    for (const char* latency : {"0", "2"}) {
      for (const char* loss : {"0", "0.5"}) {
        info.configurations.push_back({std::string(scheme) + "/" + latency + "/" + loss,
                                       {{"scheme", scheme}, {"latency", latency}, {"loss", loss}}});
      }
    }
  }
  return info;
}

inline std::vector<TrialResult> network_sweep_trials(const ExperimentInfo& info) {
  std::vector<TrialResult> trials;
  double goals = 1;
  for (const ConfigurationInfo& configuration : info.configurations) {
    const bool none = configuration.name == "plays/2/0.5";
    trials.push_back(trial(configuration.name, 0, "full_time",
                           {scalar("goals", none ? std::nullopt : std::optional(goals))}));
    goals += 1;
  }
  return trials;
}

}  // namespace huddle::experiment::testing
