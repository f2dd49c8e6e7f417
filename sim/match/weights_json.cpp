#include <cstddef>
#include <nlohmann/json.hpp>

#include "sim/coord/play_weights.h"
#include "sim/match/json_writer.h"
#include "sim/match/match_config.h"
#include "sim/match/weights_file.h"

namespace huddle::sim::match {

std::string weights_file_text(const ir::Playbook& playbook, const LearntWeights& learnt) {
  std::string text;
  JsonWriter out(text);
  out.begin_object();
  out.key("huddle_weights").integer(kWeightsFileVersion);
  out.key("playbook").string(playbook.source);
  out.key("matches").integer(learnt.matches);
  out.key("weights").begin_object();
  for (std::size_t p = 0; p < playbook.plays.size() && p < learnt.weights.size(); ++p) {
    out.key(playbook.plays[p].name).number(learnt.weights[p]);
  }
  out.end_object();
  out.end_object();
  out.finish();
  text += '\n';
  return text;
}

std::optional<LearntWeights> read_weights_file(std::string_view text, const ir::Playbook& playbook,
                                               std::string& error) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    error = "not a weights file: not a JSON object";
    return std::nullopt;
  }
  const auto version = j.find("huddle_weights");
  if (version == j.end() || !version->is_number_integer() ||
      version->get<int>() != kWeightsFileVersion) {
    error = "not a weights file: `huddle_weights` must be " + std::to_string(kWeightsFileVersion);
    return std::nullopt;
  }
  const ir::Adaptation& adaptation = playbook.adaptation;
  if (!adaptation.enabled) {
    error = "`" + playbook.source + "` does not adapt (no ADAPT line): it has no learnt weights";
    return std::nullopt;
  }
  LearntWeights learnt;
  learnt.weights = coord::declared_weights(playbook);
  if (const auto matches = j.find("matches"); matches != j.end()) {
    if (!matches->is_number_integer() || matches->get<long long>() < 0) {
      error = "`matches` must be a whole number >= 0";
      return std::nullopt;
    }
    learnt.matches = static_cast<int>(matches->get<long long>());
  }
  const auto weights = j.find("weights");
  if (weights == j.end() || !weights->is_object()) {
    error = "`weights` must be an object of play names and weights";
    return std::nullopt;
  }
  for (const auto& [name, value] : weights->items()) {
    std::size_t p = 0;
    while (p < playbook.plays.size() && playbook.plays[p].name != name) ++p;
    if (p == playbook.plays.size()) {
      error = "`weights`: `" + name + "` is not a play of " + playbook.source;
      return std::nullopt;
    }
    if (!value.is_number()) {
      error = "`weights`: `" + name + "` must be a number";
      return std::nullopt;
    }
    const double w = value.get<double>();
    if (!ir::within_bounds(adaptation, w)) {
      error = "`weights`: `" + name + "` " + number_text(w) + " is outside the " +
              bounds_text(adaptation) + " of " + playbook.source;
      return std::nullopt;
    }
    learnt.weights[p] = w;
  }
  return learnt;
}

}  // namespace huddle::sim::match
