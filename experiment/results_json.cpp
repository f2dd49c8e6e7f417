// The results file's JSON (report.h, results_json; its shape in docs/experiments.md,
// "Results"): the whole summary and its plots. nlohmann-json, ordered: keys come out in the
// order they are set, and every figure rounded to six significant digits, so the same summary
// gives the same bytes.
#include <nlohmann/json.hpp>

#include "experiment/report.h"
#include "experiment/report_format.h"

namespace huddle::experiment {

namespace {

using Json = nlohmann::ordered_json;
using report_format::has_mean;
using report_format::has_spread;
using report_format::rounded;

// The results file's version: changes with its shape.
constexpr int kResultsVersion = 1;

// A figure, or null where stats.h defines none (no values; no spread from one value).
Json figure(bool defined, double value) { return defined ? Json(rounded(value)) : Json(nullptr); }

Json experiment(const ExperimentInfo& info) {
  Json j = Json::object();
  j["name"] = info.name;
  j["title"] = info.title;
  j["seed"] = info.seed;
  j["trials"] = info.trials;
  j["confidence"] = rounded(info.confidence);
  j["sweep_axes"] = info.sweep_axes;
  Json configurations = Json::array();
  for (const ConfigurationInfo& configuration : info.configurations) {
    Json parameters = Json::object();
    for (const Parameter& p : configuration.parameters) parameters[p.name] = p.value;
    configurations.push_back({{"name", configuration.name}, {"parameters", parameters}});
  }
  j["configurations"] = std::move(configurations);
  return j;
}

Json test(const TTest& t) {
  return {{"status", test_status_name(t.status)},
          {"t", rounded(t.t)},
          {"df", rounded(t.df)},
          {"p", rounded(t.p)}};
}

Json configuration_figures(const MeasureSummary& measure, const ConfigurationMeasure& row) {
  Json j = Json::object();
  j["configuration"] = row.configuration;
  const MeasureStats& s = row.stats;
  if (measure.info.kind == MeasureKind::Breakdown) {
    j["missing"] = s.missing;
    j["total"] = rounded(row.breakdown_total);
    Json shares = Json::array();
    for (const BreakdownShare& share : row.breakdown) {
      shares.push_back(
          {{"name", share.name}, {"total", rounded(share.total)}, {"share", rounded(share.share)}});
    }
    j["shares"] = std::move(shares);
    return j;
  }
  j["n"] = s.description.n;
  j["missing"] = s.missing;
  j["mean"] = figure(has_mean(s), s.description.mean);
  j["stddev"] = figure(has_spread(s), s.description.stddev);
  j["ci_low"] = figure(has_spread(s), s.interval.low);
  j["ci_high"] = figure(has_spread(s), s.interval.high);
  j["min"] = figure(has_mean(s), s.description.min);
  j["max"] = figure(has_mean(s), s.description.max);
  if (measure.info.kind == MeasureKind::Samples) j["histogram"] = row.histogram;
  return j;
}

Json measure_json(const MeasureSummary& measure) {
  Json j = Json::object();
  j["name"] = measure.info.name;
  j["kind"] = measure_kind_name(measure.info.kind);
  j["unit"] = measure.info.unit;
  j["description"] = measure.info.description;
  if (measure.info.kind == MeasureKind::Samples) {
    j["bins"] = {{"low", rounded(measure.bins.low)},
                 {"width", rounded(measure.bins.width)},
                 {"count", measure.bins.count}};
  }
  Json configurations = Json::array();
  for (const ConfigurationMeasure& row : measure.configurations) {
    configurations.push_back(configuration_figures(measure, row));
  }
  j["configurations"] = std::move(configurations);
  if (measure.info.kind != MeasureKind::Breakdown) {
    Json tests = Json::array();
    for (const PairwiseTest& pair : measure.tests) {
      tests.push_back({{"first", pair.first},
                       {"second", pair.second},
                       {"student", test(pair.student)},
                       {"welch", test(pair.welch)}});
    }
    j["tests"] = std::move(tests);
  }
  return j;
}

}  // namespace

std::string results_json(const ExperimentSummary& summary) {
  Json j = Json::object();
  j["results_version"] = kResultsVersion;
  j["experiment"] = experiment(summary.info);
  Json endings = Json::array();
  for (const ConfigurationEndings& row : summary.endings) {
    Json counts = Json::object();
    for (const EndingCount& ending : row.endings) counts[ending.ending] = ending.count;
    endings.push_back(
        {{"configuration", row.configuration}, {"trials", row.trials}, {"counts", counts}});
  }
  j["endings"] = std::move(endings);
  Json measures = Json::array();
  for (const MeasureSummary& measure : summary.measures) measures.push_back(measure_json(measure));
  j["measures"] = std::move(measures);
  if (!summary.weights.empty()) {  // ADAPT only: other experiments' results read as before
    Json weights = Json::array();
    for (const WeightsTrajectory& t : summary.weights) {
      weights.push_back({{"configuration", t.configuration},
                         {"trials", t.trials},
                         {"plays", t.plays},
                         {"mean_by_match", t.mean},
                         {"heaviest_at_end", t.heaviest_at_end}});
    }
    j["weights"] = std::move(weights);
  }
  Json plot_list = Json::array();
  for (const Plot& plot : plots(summary)) {
    plot_list.push_back({{"id", plot.id}, {"title", plot.title}, {"svg", plot.svg}});
  }
  j["plots"] = std::move(plot_list);
  // Text that is not UTF-8 (a configuration's name as the file gave it) becomes U+FFFD rather
  // than an exception.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace huddle::experiment
