#include "experiment/trial_json.h"

#include <nlohmann/json.hpp>

namespace huddle::experiment {

namespace {

using nlohmann::json;

std::optional<MeasureKind> find_kind(std::string_view name) {
  for (MeasureKind kind : {MeasureKind::Scalar, MeasureKind::Samples, MeasureKind::Breakdown}) {
    if (measure_kind_name(kind) == name) return kind;
  }
  return std::nullopt;
}

// UTF-8 that is not valid (a configuration named from a file) is replaced, never thrown on.
std::string dump(const json& j, int indent = -1) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

}  // namespace

std::string trial_json_line(const TrialResult& trial) {
  json values = json::array();
  for (const MeasureValue& v : trial.values) {
    json value = {{"measure", v.measure}};
    if (!v.samples.empty()) {
      value["samples"] = v.samples;
    } else if (!v.breakdown.empty()) {
      json entries = json::array();
      for (const NamedValue& n : v.breakdown) entries.push_back({n.name, n.value});
      value["breakdown"] = std::move(entries);
    } else {
      value["scalar"] = v.scalar ? json(*v.scalar) : json(nullptr);
    }
    values.push_back(std::move(value));
  }
  json line = {{"configuration", trial.configuration},
               {"index", trial.index},
               {"seed", trial.seed},
               {"ending", trial.ending},
               {"seconds", trial.seconds},
               {"values", std::move(values)}};
  if (!trial.weights_by_match.empty()) {  // ADAPT only: other experiments' files are unchanged
    json matches = json::array();
    for (const std::vector<NamedValue>& weights : trial.weights_by_match) {
      json entries = json::array();
      for (const NamedValue& n : weights) entries.push_back({n.name, n.value});
      matches.push_back(std::move(entries));
    }
    line["weights_by_match"] = std::move(matches);
  }
  return dump(line);
}

std::optional<TrialResult> read_trial_line(std::string_view line, std::string& error) {
  try {
    const json j = json::parse(line);
    TrialResult t;
    t.configuration = j.at("configuration").get<std::string>();
    t.index = j.at("index").get<int>();
    t.seed = j.at("seed").get<std::uint64_t>();
    t.ending = j.at("ending").get<std::string>();
    t.seconds = j.at("seconds").get<double>();
    for (const json& value : j.at("values")) {
      MeasureValue v;
      v.measure = value.at("measure").get<std::string>();
      if (value.contains("samples")) {
        v.samples = value.at("samples").get<std::vector<double>>();
      } else if (value.contains("breakdown")) {
        for (const json& entry : value.at("breakdown")) {
          v.breakdown.push_back({entry.at(0).get<std::string>(), entry.at(1).get<double>()});
        }
      } else if (!value.at("scalar").is_null()) {
        v.scalar = value.at("scalar").get<double>();
      }
      t.values.push_back(std::move(v));
    }
    if (const auto matches = j.find("weights_by_match"); matches != j.end()) {
      for (const json& weights : *matches) {
        std::vector<NamedValue>& entries = t.weights_by_match.emplace_back();
        for (const json& entry : weights) {
          entries.push_back({entry.at(0).get<std::string>(), entry.at(1).get<double>()});
        }
      }
    }
    return t;
  } catch (const json::exception& e) {
    error = e.what();
    return std::nullopt;
  }
}

std::string experiment_json(const ExperimentInfo& info, std::string_view fingerprint) {
  json configurations = json::array();
  for (const ConfigurationInfo& c : info.configurations) {
    json parameters = json::array();
    for (const Parameter& p : c.parameters) parameters.push_back({p.name, p.value});
    configurations.push_back({{"name", c.name}, {"parameters", std::move(parameters)}});
  }
  json measures = json::array();
  for (const MeasureInfo& m : info.measures) {
    measures.push_back({{"name", m.name},
                        {"kind", measure_kind_name(m.kind)},
                        {"unit", m.unit},
                        {"description", m.description}});
  }
  const json j = {{"experiment", info.name},
                  {"title", info.title},
                  {"seed", info.seed},
                  {"trials", info.trials},
                  {"confidence", info.confidence},
                  {"fingerprint", fingerprint},
                  {"configurations", std::move(configurations)},
                  {"measures", std::move(measures)},
                  {"sweep_axes", info.sweep_axes}};
  return dump(j, 2) + "\n";
}

std::optional<ExperimentRecord> read_experiment_json(std::string_view text, std::string& error) {
  try {
    const json j = json::parse(text);
    ExperimentRecord r;
    ExperimentInfo& info = r.info;
    info.name = j.at("experiment").get<std::string>();
    info.title = j.at("title").get<std::string>();
    info.seed = j.at("seed").get<std::uint64_t>();
    info.trials = j.at("trials").get<int>();
    info.confidence = j.at("confidence").get<double>();
    r.fingerprint = j.at("fingerprint").get<std::string>();
    for (const json& c : j.at("configurations")) {
      ConfigurationInfo configuration{c.at("name").get<std::string>(), {}};
      for (const json& p : c.at("parameters")) {
        configuration.parameters.push_back(
            {p.at(0).get<std::string>(), p.at(1).get<std::string>()});
      }
      info.configurations.push_back(std::move(configuration));
    }
    for (const json& m : j.at("measures")) {
      const auto kind = find_kind(m.at("kind").get<std::string>());
      if (!kind) {
        error = "unknown measure kind `" + m.at("kind").get<std::string>() + "`";
        return std::nullopt;
      }
      info.measures.push_back({m.at("name").get<std::string>(), *kind,
                               m.at("unit").get<std::string>(),
                               m.at("description").get<std::string>()});
    }
    info.sweep_axes = j.at("sweep_axes").get<std::vector<std::string>>();
    return r;
  } catch (const json::exception& e) {
    error = e.what();
    return std::nullopt;
  }
}

}  // namespace huddle::experiment
