#include "server/protocol.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "ir/names.h"
#include "sim/match/record_json.h"
#include "sim/match/record_names.h"

namespace huddle::server::protocol {

namespace {

using nlohmann::json;

// A whole number prints as one ("id": 7, not 7.0).
json number_json(double value) {
  if (std::floor(value) == value && std::fabs(value) < 9.0e15) {
    return json(static_cast<std::int64_t>(value));
  }
  return json(value);
}

const char* json_type(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::string:
      return "a string";
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    case json::value_t::discarded:
      return "nothing";
    default:
      return "a number";
  }
}

// Every message leaves through here. Text from outside (a request path, a play name, a file
// name) may hold bytes that are not UTF-8; nlohmann's dump() throws on those by default, so they
// are replaced by U+FFFD instead: a message is always sent, never an exception.
std::string serialise(const json& message) {
  return message.dump(-1, ' ', false, json::error_handler_t::replace);
}

Error bad_field(std::string message) { return {"bad_field", std::move(message)}; }

// The string field `key` of `object`, or an error naming it.
std::optional<std::string> string_field(const json& object, const char* key,
                                        std::string_view command, Error& error) {
  const auto it = object.find(key);
  if (it == object.end()) {
    error = bad_field("`" + std::string(command) + "` needs the field `" + key + "` (a string)");
    return std::nullopt;
  }
  if (!it->is_string()) {
    error =
        bad_field("the field `" + std::string(key) + "` must be a string, not " + json_type(*it));
    return std::nullopt;
  }
  return it->get<std::string>();
}

}  // namespace

std::string clip(std::string_view text, std::size_t limit) {
  return sim::match::clip_text(text, limit);
}

std::string_view command_name(const CommandBody& body) {
  struct Names {
    std::string_view operator()(const Auth&) const { return "auth"; }
    std::string_view operator()(const Timeout&) const { return "timeout"; }
    std::string_view operator()(const ForcePlay&) const { return "force_play"; }
    std::string_view operator()(const SetWeights&) const { return "set_weights"; }
    std::string_view operator()(const UploadPlaybook&) const { return "upload_playbook"; }
    std::string_view operator()(const Resume&) const { return "resume"; }
    std::string_view operator()(const FreezeWeights&) const { return "freeze_weights"; }
    std::string_view operator()(const ResetWeights&) const { return "reset_weights"; }
  };
  return std::visit(Names{}, body);
}

ParseResult parse_command(std::string_view text) {
  ParseResult result;
  json message = json::parse(text.begin(), text.end(), nullptr, false);
  if (message.is_discarded()) {
    result.error = {"bad_json", "the frame is not JSON"};
    return result;
  }
  if (!message.is_object()) {
    result.error = {"bad_json",
                    std::string("the frame must be a JSON object, not ") + json_type(message)};
    return result;
  }
  if (const auto id = message.find("id"); id != message.end()) {
    if (!id->is_number()) {
      result.error =
          bad_field(std::string("the field `id` must be a number, not ") + json_type(*id));
      return result;
    }
    const double value = id->get<double>();
    if (!std::isfinite(value)) {
      result.error = bad_field("the field `id` must be a finite number");
      return result;
    }
    result.id = value;
  }
  const auto type = message.find("type");
  if (type == message.end()) {
    result.error = {"unknown_type", "the message has no `type`"};
    return result;
  }
  if (!type->is_string()) {
    result.error = {"unknown_type",
                    std::string("`type` must be a string, not ") + json_type(*type)};
    return result;
  }
  const std::string name = type->get<std::string>();
  Error& error = result.error;
  Command command;
  command.id = result.id;
  if (name == "auth") {
    auto token = string_field(message, "token", name, error);
    if (!token) return result;
    command.body = Auth{std::move(*token)};
  } else if (name == "timeout") {
    command.body = Timeout{};
  } else if (name == "resume") {
    command.body = Resume{};
  } else if (name == "force_play") {
    auto play = string_field(message, "play", name, error);
    if (!play) return result;
    command.body = ForcePlay{std::move(*play)};
  } else if (name == "reset_weights") {
    command.body = ResetWeights{};
  } else if (name == "freeze_weights") {
    const auto frozen = message.find("frozen");
    if (frozen == message.end()) {
      error = bad_field("`freeze_weights` needs the field `frozen` (a boolean: true freezes)");
      return result;
    }
    if (!frozen->is_boolean()) {
      error =
          bad_field(std::string("the field `frozen` must be a boolean, not ") + json_type(*frozen));
      return result;
    }
    command.body = FreezeWeights{frozen->get<bool>()};
  } else if (name == "upload_playbook") {
    auto source = string_field(message, "source", name, error);
    if (!source) return result;
    command.body = UploadPlaybook{std::move(*source)};
  } else if (name == "set_weights") {
    const auto weights = message.find("weights");
    if (weights == message.end()) {
      error = bad_field("`set_weights` needs the field `weights` (an object: play name -> number)");
      return result;
    }
    if (!weights->is_object()) {
      error = bad_field(std::string("the field `weights` must be an object (play name -> "
                                    "number), not ") +
                        json_type(*weights));
      return result;
    }
    SetWeights body;
    for (const auto& [play, weight] : weights->items()) {
      if (!weight.is_number() || !std::isfinite(weight.get<double>())) {
        error = bad_field("the weight of `" + clip(play) +
                          "` in `weights` must be a finite number, not " + json_type(weight));
        return result;
      }
      body.weights.emplace_back(play, weight.get<double>());
    }
    command.body = std::move(body);
  } else {
    error = {"unknown_type", "unknown command `" + clip(name) + "`"};
    return result;
  }
  result.command = std::move(command);
  return result;
}

std::string phase_name(sim::referee::GamePhase phase) {
  return std::string(sim::match::name(phase));
}

namespace {

// A profile's figures as a viewer draws to scale with them (docs/protocol.md): the field, the
// robots' and the ball's radius (m), and the robots' camera.
void add_figures(json& out, const sim::physics::Profile& profile,
                 const sim::perception::CameraModel& camera) {
  const sim::physics::FieldSpec& f = profile.field;
  out["field"] = {{"length", f.length},
                  {"width", f.width},
                  {"goal_width", f.goal_width},
                  {"goal_depth", f.goal_depth},
                  {"margin", f.margin},
                  {"goal_area_depth", f.goal_area_depth},
                  {"goal_area_width", f.goal_area_width},
                  {"centre_circle_radius", f.centre_circle_radius}};
  out["robot_radius"] = profile.robot.radius;
  out["ball_radius"] = profile.ball.radius;
  out["camera"] = {{"field_of_view", camera.field_of_view},
                   {"range", camera.range},
                   {"frame_rate", camera.frame_rate}};
}

// hello's `profiles`: every built-in profile's figures by name, made once.
const json& profiles_json() {
  static const json profiles = [] {
    json out = json::object();
    for (std::string_view name : sim::physics::profile_names()) {
      json figures;
      add_figures(figures, *sim::physics::find_profile(name), sim::match::profile_camera(name));
      out[std::string(name)] = std::move(figures);
    }
    return out;
  }();
  return profiles;
}

}  // namespace

std::string match_info_json(const sim::match::Match& match, double state_rate) {
  const sim::physics::Profile& profile = match.profile();
  const sim::match::MatchConfig& config = match.config();
  json info;
  info["profile"] = profile.name;
  info["seed"] = config.seed;
  add_figures(info, profile,
              config.camera ? *config.camera : sim::match::profile_camera(config.profile));
  info["half_seconds"] = profile.half_seconds;
  info["team_size"] = profile.team_size;
  info["step_seconds"] = profile.step_seconds;
  info["state_rate"] = state_rate;
  json teams = json::array();
  for (int team = 0; team < 2; ++team) {
    const ir::Playbook& playbook = match.playbook(team);
    const auto& setup = config.teams[static_cast<std::size_t>(team)];
    json t;
    t["team"] = team;
    t["name"] = team == 0 ? "home" : "away";
    t["playbook"] = playbook.source;
    t["scheme"] = std::string(ir::name(setup.scheme ? *setup.scheme : playbook.scheme));
    json plays = json::array();
    json weights = json::array();
    for (const ir::Play& play : playbook.plays) {
      plays.push_back(play.name);
      weights.push_back(play.weight);
    }
    json roles = json::array();
    json regions = json::array();
    for (const ir::Role& role : playbook.roles) {
      roles.push_back(role.name);
      // As the playbook wrote it: field-relative, in the team's own frame (docs/protocol.md
      // says how a viewer places it on the field).
      regions.push_back({{"x0", role.region.x0},
                         {"y0", role.region.y0},
                         {"x1", role.region.x1},
                         {"y1", role.region.y1}});
    }
    t["plays"] = std::move(plays);
    t["roles"] = std::move(roles);
    t["regions"] = std::move(regions);
    t["weights"] = std::move(weights);
    t["default_play"] =
        playbook.plays.empty()
            ? json(nullptr)
            : json(playbook.plays[static_cast<std::size_t>(playbook.default_play)].name);
    teams.push_back(std::move(t));
  }
  info["teams"] = std::move(teams);
  return serialise(info);
}

std::vector<std::string> allowed_commands(const Role& role,
                                          const sim::match::CoachPermissions* permissions,
                                          bool adapts) {
  std::vector<std::string> allowed = {"auth"};
  if (!role.coach() || permissions == nullptr) return allowed;
  if (permissions->timeout) allowed.emplace_back("timeout");
  if (permissions->resume) allowed.emplace_back("resume");
  if (permissions->change_strategy) {
    allowed.emplace_back("force_play");
    allowed.emplace_back("set_weights");
    if (adapts) {
      allowed.emplace_back("freeze_weights");
      allowed.emplace_back("reset_weights");
    }
    allowed.emplace_back("upload_playbook");
  }
  return allowed;
}

std::string hello(const Role& role, double state_rate, std::string_view match_info,
                  std::span<const std::string> allowed) {
  json message;
  message["type"] = "hello";
  message["protocol"] = kVersion;
  message["role"] = role.coach() ? "coach" : "spectator";
  message["team"] = role.coach() ? json(role.team) : json(nullptr);
  message["state_rate"] = number_json(state_rate);
  message["match"] = json::parse(match_info);
  message["profiles"] = profiles_json();
  message["allowed"] = json(std::vector<std::string>(allowed.begin(), allowed.end()));
  return serialise(message);
}

std::string match_update(std::string_view match_info) {
  json message;
  message["type"] = "match";
  message["match"] = json::parse(match_info);
  return serialise(message);
}

std::string allowed(std::span<const std::string> allowed, std::string_view phase) {
  json message;
  message["type"] = "allowed";
  message["allowed"] = json(std::vector<std::string>(allowed.begin(), allowed.end()));
  message["phase"] = phase;
  return serialise(message);
}

std::string state(std::int64_t seq, const sim::match::StateRecord& record, double sent_at) {
  std::string text;
  sim::match::JsonWriter out(text);
  out.begin_object();
  out.key("type").string("state");
  out.key("seq").integer(seq);
  out.key("sent_at").fixed(sent_at, 6);
  sim::match::write_members(out, record);
  out.end_object();
  out.finish();
  return text;
}

std::string events(std::span<const sim::match::EventRecord> events) {
  std::string text;
  sim::match::JsonWriter out(text);
  out.begin_object();
  out.key("type").string("events");
  out.key("events").begin_array();
  for (const sim::match::EventRecord& e : events) sim::match::write_record(out, e);
  out.end_array();
  out.end_object();
  out.finish();
  return text;
}

std::string ack(std::optional<double> id, std::string_view command) {
  json message;
  message["type"] = "ack";
  message["id"] = id ? number_json(*id) : json(nullptr);
  message["command"] = command;
  return serialise(message);
}

std::string error(std::optional<double> id, const Error& e) {
  json message;
  message["type"] = "error";
  message["id"] = id ? number_json(*id) : json(nullptr);
  message["code"] = e.code;
  message["message"] = e.message;
  if (e.retry_after_seconds) message["retry_after"] = number_json(*e.retry_after_seconds);
  return serialise(message);
}

std::string upload_result(std::optional<double> id, bool ok, std::string_view diagnostics_json,
                          std::string_view message_text, std::string_view refusal) {
  json message;
  message["type"] = "upload_result";
  message["id"] = id ? number_json(*id) : json(nullptr);
  message["ok"] = ok;
  json diagnostics = json::parse(diagnostics_json, nullptr, false);
  if (diagnostics.is_object() && diagnostics.contains("diagnostics") &&
      diagnostics["diagnostics"].is_array()) {
    json& list = diagnostics["diagnostics"];
    const std::size_t total = list.size();
    if (total > kMaxDiagnostics) {
      list.erase(list.begin() + static_cast<std::ptrdiff_t>(kMaxDiagnostics), list.end());
      diagnostics["omitted"] = total - kMaxDiagnostics;
    }
    // A message quotes names from the source, which may be as long as the upload.
    const auto clip_messages = [](json& entries, const auto& self) -> void {
      for (json& d : entries) {
        if (!d.is_object()) continue;
        if (auto m = d.find("message"); m != d.end() && m->is_string()) {
          *m = clip(m->get<std::string>(), kDiagnosticBytes);
        }
        if (auto c = d.find("children"); c != d.end() && c->is_array()) self(*c, self);
      }
    };
    clip_messages(list, clip_messages);
  }
  // A discarded parse would serialise as no JSON at all: null says "no diagnostics to show".
  message["diagnostics"] = diagnostics.is_discarded() ? json(nullptr) : std::move(diagnostics);
  if (!message_text.empty()) message["message"] = message_text;
  if (!refusal.empty()) message["refusal"] = refusal;
  return serialise(message);
}

std::string coach_joined(int team, std::size_t coaches) {
  json message;
  message["type"] = "coach_joined";
  message["team"] = team;
  message["coaches"] = coaches;
  return serialise(message);
}

std::string http_error(std::string_view text) {
  json message;
  message["error"] = text;
  return serialise(message);
}

std::string playbook_json(int team, std::string_view source, std::string_view path) {
  json message;
  message["team"] = team;
  message["source"] = source;
  message["path"] = path;
  return serialise(message);
}

std::string logs_json(std::span<const LogFile> logs) {
  json list = json::array();
  for (const LogFile& log : logs) list.push_back({{"name", log.name}, {"bytes", log.bytes}});
  json message;
  message["logs"] = std::move(list);
  return serialise(message);
}

}  // namespace huddle::server::protocol
