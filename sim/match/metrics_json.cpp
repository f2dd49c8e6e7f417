// The metrics' JSON (docs/log.md, "huddle run --json"). nlohmann-json, ordered: keys come out in
// the order they are set, tables in the metrics' own order.
#include <cmath>
#include <nlohmann/json.hpp>

#include "sim/match/metrics.h"

namespace huddle::sim::match {

namespace {

using Json = nlohmann::ordered_json;

// Seconds to the millisecond: the tables are sampled at a tenth of a second, and more digits
// would only suggest a precision the samples do not have.
double ms(double seconds) { return std::round(seconds * 1000.0) / 1000.0; }

std::string label(const std::string& name) { return name.empty() ? std::string(kNoneName) : name; }

Json times(const std::vector<NamedTime>& table) {
  Json j = Json::object();
  for (const NamedTime& entry : table) j[label(entry.name)] = ms(entry.seconds);
  return j;
}

Json summary(const Summary& s) {
  Json j = Json::object();
  j["count"] = s.count;
  j["mean"] = ms(s.mean);
  j["stddev"] = ms(s.stddev);
  return j;
}

Json network(const NetworkRecord& n) {
  Json j = Json::object();
  j["sent"] = n.sent;
  j["rate_capped"] = n.rate_capped;
  j["delivered"] = n.delivered;
  j["lost"] = n.lost;
  j["blacked_out"] = n.blacked_out;
  j["overflowed"] = n.overflowed;
  j["mean_latency"] = ms(n.mean_latency);
  return j;
}

}  // namespace

std::string metrics_json(const MatchMetrics& m) {
  Json j = Json::object();
  j["seed"] = m.seed;
  j["profile"] = m.profile;
  j["team_size"] = m.team_size;
  j["score"] = Json::array({m.score[0], m.score[1]});
  j["match_seconds"] = ms(m.match_seconds);
  j["played_seconds"] = ms(m.played_seconds);
  j["oscillation_window"] = m.oscillation_window;
  Json teams = Json::array();
  for (const TeamMetrics& t : m.teams) {
    Json team = Json::object();
    team["team"] = t.team;
    team["side"] = t.team == 0 ? "home" : "away";
    team["name"] = t.name;
    team["scheme"] = t.scheme;
    team["goals"] = t.goals;
    team["time_per_play"] = times(t.time_per_play);
    team["strategy_agreement"] = ms(t.strategy_agreement);
    Json robots = Json::array();
    for (const RobotMetrics& r : t.robots) {
      Json robot = Json::object();
      robot["number"] = r.number;
      robot["time_per_role"] = times(r.time_per_role);
      robot["off_seconds"] = ms(r.off_seconds);
      robot["role_changes"] = r.role_changes;
      robot["between_role_changes"] = summary(r.between_role_changes);
      robot["oscillations"] = r.oscillations;
      robot["oscillation_share"] = ms(r.oscillation_share);
      robot["fallback_seconds"] = ms(r.fallback_seconds);
      robots.push_back(std::move(robot));
    }
    team["robots"] = std::move(robots);
    Json actions = Json::object();
    for (const RoleActions& role : t.time_per_action) {
      Json entry = Json::object();
      entry["seconds"] = ms(role.seconds);
      entry["actions"] = times(role.actions);
      actions[label(role.role)] = std::move(entry);
    }
    team["time_per_action"] = std::move(actions);
    team["role_changes"] = t.role_changes;
    team["between_role_changes"] = summary(t.between_role_changes);
    team["role_switches_per_minute"] = ms(t.role_switches_per_minute);
    team["oscillations"] = t.oscillations;
    team["oscillation_share"] = ms(t.oscillation_share);
    team["fallback_seconds"] = ms(t.fallback_seconds);
    team["fallback_entries"] = t.fallback_entries;
    team["leader_changes"] = t.leader_changes;
    team["play_changes"] = t.play_changes;
    team["network"] = network(t.network);
    // Only for playbooks with OUTCOME lines, so that other matches' metrics read as before.
    if (t.outcomes > 0 || !t.final_weights.empty()) team["outcomes"] = t.outcomes;
    if (!t.final_weights.empty()) {
      Json weights = Json::object();
      for (std::size_t p = 0; p < t.final_weights.size() && p < t.time_per_play.size(); ++p) {
        weights[t.time_per_play[p].name] = t.final_weights[p];
      }
      team["final_weights"] = std::move(weights);
    }
    teams.push_back(std::move(team));
  }
  j["teams"] = std::move(teams);
  return j.dump(2) + "\n";
}

}  // namespace huddle::sim::match
