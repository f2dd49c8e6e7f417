// The summary of an experiment's trials (summary.h).
#include "experiment/summary.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "experiment/report_format.h"

namespace huddle::experiment {

namespace {

// The endings a trial or match reports (trial_result.h), in the order the tables show them.
constexpr std::array<std::string_view, 5> kEndingOrder{"goal", "back_line", "post", "time_limit",
                                                       "full_time"};

// The histogram's target number of bins: Sturges' rule on the largest configuration's samples,
// within bounds a plot can show.
constexpr int kMinBins = 5;
constexpr int kMaxBins = 30;

using TrialsByConfiguration = std::vector<std::vector<const TrialResult*>>;

const MeasureValue* find_value(const TrialResult& trial, const std::string& measure) {
  for (const MeasureValue& value : trial.values) {
    if (value.measure == measure) return &value;
  }
  return nullptr;
}

// The trials sorted and grouped by configuration, in the experiment's order.
TrialsByConfiguration group(const ExperimentInfo& info, std::vector<TrialResult>& trials) {
  std::map<std::string, std::size_t> place;
  for (std::size_t i = 0; i < info.configurations.size(); ++i) {
    place.emplace(info.configurations[i].name, i);
  }
  for (const TrialResult& trial : trials) {
    if (!place.contains(trial.configuration)) {
      throw std::invalid_argument("summarise: trial " + std::to_string(trial.index) +
                                  " of unknown configuration `" + trial.configuration + "`");
    }
  }
  std::sort(trials.begin(), trials.end(), [&](const TrialResult& a, const TrialResult& b) {
    const std::size_t pa = place.at(a.configuration);
    const std::size_t pb = place.at(b.configuration);
    return pa != pb ? pa < pb : a.index < b.index;
  });
  TrialsByConfiguration grouped(info.configurations.size());
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (i > 0 && trials[i].configuration == trials[i - 1].configuration &&
        trials[i].index == trials[i - 1].index) {
      throw std::invalid_argument("summarise: two trials " + std::to_string(trials[i].index) +
                                  " of configuration `" + trials[i].configuration + "`");
    }
    grouped[place.at(trials[i].configuration)].push_back(&trials[i]);
  }
  return grouped;
}

std::vector<ConfigurationEndings> count_endings(const ExperimentInfo& info,
                                                const TrialsByConfiguration& grouped) {
  std::vector<std::string> seen;
  for (const auto& trials : grouped) {
    for (const TrialResult* trial : trials) {
      if (std::find(seen.begin(), seen.end(), trial->ending) == seen.end()) {
        seen.push_back(trial->ending);
      }
    }
  }
  const auto rank = [](const std::string& ending) {
    const auto* known = std::find(kEndingOrder.begin(), kEndingOrder.end(), ending);
    return static_cast<std::size_t>(known - kEndingOrder.begin());
  };
  std::sort(seen.begin(), seen.end(), [&](const std::string& a, const std::string& b) {
    return rank(a) != rank(b) ? rank(a) < rank(b) : a < b;
  });
  std::vector<ConfigurationEndings> endings;
  for (std::size_t c = 0; c < grouped.size(); ++c) {
    ConfigurationEndings row{info.configurations[c].name, static_cast<int>(grouped[c].size()), {}};
    for (const std::string& ending : seen) {
      const auto count = std::count_if(grouped[c].begin(), grouped[c].end(),
                                       [&](const TrialResult* t) { return t->ending == ending; });
      row.endings.push_back({ending, static_cast<int>(count)});
    }
    endings.push_back(std::move(row));
  }
  return endings;
}

// The values of a Scalar or Samples measure in one configuration's trials, and the trials that
// gave none. Values that are not finite count as missing: no NaN reaches a figure.
std::pair<std::vector<double>, int> collect(const MeasureInfo& measure,
                                            const std::vector<const TrialResult*>& trials) {
  std::vector<double> values;
  int missing = 0;
  for (const TrialResult* trial : trials) {
    const MeasureValue* value = find_value(*trial, measure.name);
    const std::size_t before = values.size();
    if (value != nullptr && measure.kind == MeasureKind::Scalar) {
      if (value->scalar && std::isfinite(*value->scalar)) values.push_back(*value->scalar);
    } else if (value != nullptr) {
      for (double sample : value->samples) {
        if (std::isfinite(sample)) values.push_back(sample);
      }
    }
    if (values.size() == before) ++missing;
  }
  return {std::move(values), missing};
}

constexpr double kHistogramQuantile = 0.99;

Bins choose_bins(const std::vector<std::vector<double>>& per_configuration) {
  Bins bins;
  std::size_t largest = 0;
  double low = 0;
  double high = 0;
  bool any = false;
  for (const std::vector<double>& values : per_configuration) {
    largest = std::max(largest, values.size());
    for (double v : values) {
      low = any ? std::min(low, v) : v;
      high = any ? std::max(high, v) : v;
      any = true;
    }
  }
  if (!any) return bins;
  // The bins reach the 99th percentile of all the samples, and the last also holds the rest: a
  // long tail (one robot keeping its role for minutes among thousands of short spells) would
  // otherwise squeeze every other sample into the first bin.
  std::vector<double> all;
  for (const std::vector<double>& values : per_configuration) {
    all.insert(all.end(), values.begin(), values.end());
  }
  const auto at = all.begin() + static_cast<std::ptrdiff_t>(std::ceil(
                                    kHistogramQuantile * static_cast<double>(all.size() - 1)));
  std::nth_element(all.begin(), at, all.end());
  if (*at > low) high = *at;
  if (high == low) {
    bins.width = 1;
    bins.low = std::floor(low);
    bins.count = 1;
    return bins;
  }
  const int target = std::clamp(
      static_cast<int>(std::ceil(std::log2(static_cast<double>(largest)))) + 1, kMinBins, kMaxBins);
  bins.width = report_format::nice_step((high - low) / target);
  bins.low = std::floor(low / bins.width) * bins.width;
  bins.count = std::max(1, static_cast<int>(std::ceil((high - bins.low) / bins.width)));
  return bins;
}

std::vector<int> histogram(const Bins& bins, const std::vector<double>& values) {
  std::vector<int> counts(static_cast<std::size_t>(bins.count), 0);
  for (double v : values) {
    const double place = std::floor((v - bins.low) / bins.width);
    const int bin = std::clamp(static_cast<int>(place), 0, bins.count - 1);
    ++counts[static_cast<std::size_t>(bin)];
  }
  return counts;
}

// Whether a pair of configurations is tested. Without a sweep, every pair. With one, the pairs
// that differ in one thing only: the configuration (its own keys) at the same sweep values, or
// one sweep axis with everything else the same; the other pairs of a sweep confound two
// differences, and there are too many of them (a 4 x 4 x 4 sweep has 2016 pairs, 288 of these).
bool compared(const ExperimentInfo& info, std::size_t a, std::size_t b) {
  const std::size_t axes = info.sweep_axes.size();
  if (axes == 0) return true;
  const auto& pa = info.configurations[a].parameters;
  const auto& pb = info.configurations[b].parameters;
  if (pa.size() < axes || pb.size() < axes) return true;
  const auto same = [](const Parameter& x, const Parameter& y) {
    return x.name == y.name && x.value == y.value;
  };
  // The sweep's values are a configuration's last parameters, in the axes' order.
  const bool own_keys_equal =
      pa.size() == pb.size() &&
      std::equal(pa.begin(), pa.end() - static_cast<std::ptrdiff_t>(axes), pb.begin(), same);
  int axes_differing = 0;
  for (std::size_t i = 0; i < axes; ++i) {
    if (!same(pa[pa.size() - axes + i], pb[pb.size() - axes + i])) ++axes_differing;
  }
  return own_keys_equal ? axes_differing == 1 : axes_differing == 0;
}

MeasureSummary summarise_values(const ExperimentInfo& info, const MeasureInfo& measure,
                                const TrialsByConfiguration& grouped) {
  MeasureSummary summary{measure, {}, {}, {}};
  std::vector<std::vector<double>> values;
  for (std::size_t c = 0; c < grouped.size(); ++c) {
    auto [collected, missing] = collect(measure, grouped[c]);
    ConfigurationMeasure row;
    row.configuration = info.configurations[c].name;
    row.stats.missing = missing;
    row.stats.description = describe(collected);
    row.stats.interval = mean_interval(row.stats.description, info.confidence);
    summary.configurations.push_back(std::move(row));
    values.push_back(std::move(collected));
  }
  if (measure.kind == MeasureKind::Samples) {
    summary.bins = choose_bins(values);
    for (std::size_t c = 0; c < grouped.size(); ++c) {
      summary.configurations[c].histogram = histogram(summary.bins, values[c]);
    }
  }
  for (std::size_t a = 0; a < summary.configurations.size(); ++a) {
    for (std::size_t b = a + 1; b < summary.configurations.size(); ++b) {
      if (!compared(info, a, b)) continue;
      const Description& first = summary.configurations[a].stats.description;
      const Description& second = summary.configurations[b].stats.description;
      summary.tests.push_back({summary.configurations[a].configuration,
                               summary.configurations[b].configuration,
                               student_t_test(first, second), welch_t_test(first, second)});
    }
  }
  return summary;
}

MeasureSummary summarise_breakdown(const ExperimentInfo& info, const MeasureInfo& measure,
                                   const TrialsByConfiguration& grouped) {
  // Every name any trial reports, in the order the sorted trials first report them.
  std::vector<std::string> names;
  for (const auto& trials : grouped) {
    for (const TrialResult* trial : trials) {
      const MeasureValue* value = find_value(*trial, measure.name);
      if (value == nullptr) continue;
      for (const NamedValue& entry : value->breakdown) {
        if (std::find(names.begin(), names.end(), entry.name) == names.end()) {
          names.push_back(entry.name);
        }
      }
    }
  }
  MeasureSummary summary{measure, {}, {}, {}};
  for (std::size_t c = 0; c < grouped.size(); ++c) {
    ConfigurationMeasure row;
    row.configuration = info.configurations[c].name;
    for (const std::string& name : names) row.breakdown.push_back({name, 0, 0});
    for (const TrialResult* trial : grouped[c]) {
      const MeasureValue* value = find_value(*trial, measure.name);
      if (value == nullptr || value->breakdown.empty()) ++row.stats.missing;
      if (value == nullptr) continue;
      for (const NamedValue& entry : value->breakdown) {
        if (!std::isfinite(entry.value)) continue;
        const auto place = std::find(names.begin(), names.end(), entry.name) - names.begin();
        row.breakdown[static_cast<std::size_t>(place)].total += entry.value;
      }
    }
    for (const BreakdownShare& share : row.breakdown) row.breakdown_total += share.total;
    for (BreakdownShare& share : row.breakdown) {
      share.share = row.breakdown_total != 0 ? share.total / row.breakdown_total : 0;
    }
    summary.configurations.push_back(std::move(row));
  }
  return summary;
}

}  // namespace

// The mean weights per match of each configuration whose trials carry weights.
std::vector<WeightsTrajectory> summarise_weights(const ExperimentInfo& info,
                                                 const TrialsByConfiguration& grouped) {
  std::vector<WeightsTrajectory> all;
  for (std::size_t c = 0; c < info.configurations.size(); ++c) {
    WeightsTrajectory trajectory;
    trajectory.configuration = info.configurations[c].name;
    std::vector<std::vector<int>> counts;
    for (const TrialResult* trial : grouped[c]) {
      if (trial->weights_by_match.empty()) continue;
      ++trajectory.trials;
      for (std::size_t k = 0; k < trial->weights_by_match.size(); ++k) {
        const std::vector<NamedValue>& weights = trial->weights_by_match[k];
        if (trajectory.plays.empty()) {
          for (const NamedValue& w : weights) trajectory.plays.push_back(w.name);
        }
        if (trajectory.mean.size() <= k) {
          trajectory.mean.emplace_back(trajectory.plays.size(), 0.0);
          counts.emplace_back(trajectory.plays.size(), 0);
        }
        for (std::size_t p = 0; p < weights.size() && p < trajectory.plays.size(); ++p) {
          trajectory.mean[k][p] += weights[p].value;
          ++counts[k][p];
        }
      }
      const std::vector<NamedValue>& last = trial->weights_by_match.back();
      trajectory.heaviest_at_end.resize(trajectory.plays.size(), 0);
      if (last.empty()) continue;
      const auto heaviest = std::max_element(
          last.begin(), last.end(),
          [](const NamedValue& a, const NamedValue& b) { return a.value < b.value; });
      const auto p = static_cast<std::size_t>(heaviest - last.begin());
      if (p < trajectory.heaviest_at_end.size()) ++trajectory.heaviest_at_end[p];
    }
    if (trajectory.trials == 0) continue;
    for (std::size_t k = 0; k < trajectory.mean.size(); ++k) {
      for (std::size_t p = 0; p < trajectory.plays.size(); ++p) {
        if (counts[k][p] > 0) trajectory.mean[k][p] /= counts[k][p];
      }
    }
    all.push_back(std::move(trajectory));
  }
  return all;
}

ExperimentSummary summarise(const ExperimentInfo& info, std::vector<TrialResult> trials) {
  const TrialsByConfiguration grouped = group(info, trials);
  ExperimentSummary summary{info, count_endings(info, grouped), {}, {}};
  for (const MeasureInfo& measure : info.measures) {
    summary.measures.push_back(measure.kind == MeasureKind::Breakdown
                                   ? summarise_breakdown(info, measure, grouped)
                                   : summarise_values(info, measure, grouped));
  }
  summary.weights = summarise_weights(info, grouped);
  return summary;
}

}  // namespace huddle::experiment
