#include "cli/flags.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "cli/command.h"
#include "cli/install_paths.h"
#include "compiler/diag/source.h"
#include "sim/physics/profile.h"

namespace huddle::cli {

std::optional<double> parse_number(std::string_view text) {
  const std::string copy(text);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

FlagArgument split_flag(std::string_view argument) {
  if (const auto equals = argument.find('=');
      argument.starts_with("--") && equals != argument.npos) {
    return {argument.substr(0, equals), argument.substr(equals + 1)};
  }
  return {argument, std::nullopt};
}

std::optional<std::string_view> flag_value(std::string_view command, const FlagArgument& argument,
                                           std::span<const std::string_view> args, std::size_t& i) {
  if (argument.value) return argument.value;
  if (i + 1 >= args.size()) {
    usage_error(command, "`" + std::string(argument.flag) + "` needs a value");
    return std::nullopt;
  }
  return args[++i];
}

void unknown_argument(std::string_view command, std::string_view flag) {
  usage_error(command, flag.starts_with("-")
                           ? "unknown option `" + std::string(flag) + "`"
                           : "unexpected argument `" + std::string(flag) +
                                 "` (playbooks are given with --home and --away)");
}

void bad_value(std::string_view command, std::string_view flag, std::string_view what,
               std::string_view text) {
  usage_error(command, "`" + std::string(flag) + "` needs " + std::string(what) + ", not `" +
                           std::string(text) + "`");
}

namespace {

// The fault flags' words, as flags (`--crash`) and as a fault file's first word (`crash`).
constexpr std::array<std::string_view, 6> kFaultWords = {
    "penalise", "crash", "crash-leader", "radio-out", "penalty-rate", "crash-rate"};

bool is_fault_word(std::string_view word) {
  return std::find(kFaultWords.begin(), kFaultWords.end(), word) != kFaultWords.end();
}

// "home" or "away" as the team index; nullopt otherwise.
std::optional<int> parse_team(std::string_view text) {
  if (text == "home") return sim::physics::kHome;
  if (text == "away") return sim::physics::kAway;
  return std::nullopt;
}

// Seconds >= 0.
std::optional<double> parse_seconds(std::string_view text) {
  const auto s = parse_number(text);
  if (!s || *s < 0) return std::nullopt;
  return s;
}

}  // namespace

std::optional<std::string> add_fault(std::string_view word, std::string_view value,
                                     MatchFlags& match) {
  if (word == "penalty-rate" || word == "crash-rate") {
    const auto rate = parse_number(value);
    if (!rate || *rate < 0) return "a rate per robot per minute of play >= 0";
    (word == "penalty-rate" ? match.options.penalty_rate : match.options.crash_rate) = *rate;
    return std::nullopt;
  }
  const std::size_t at = value.find('@');
  const std::optional<int> team = parse_team(value.substr(0, std::min(at, value.find(':'))));
  if (word == "crash-leader" || word == "radio-out") {
    const char* form =
        word == "crash-leader"
            ? "TEAM@SECONDS, TEAM home or away (e.g. home@200)"
            : "TEAM@FROM-TO, TEAM home or away, FROM < TO seconds (e.g. away@100-130)";
    if (at == value.npos || !team || value.substr(0, at).find(':') != value.npos) return form;
    const std::string_view time = value.substr(at + 1);
    if (word == "crash-leader") {
      const auto t = parse_seconds(time);
      if (!t) return form;
      match.options.faults.leader_crashes.push_back({*team, *t});
      return std::nullopt;
    }
    const std::size_t dash = time.find('-');
    if (dash == time.npos) return form;
    const auto from = parse_seconds(time.substr(0, dash));
    const auto to = parse_seconds(time.substr(dash + 1));
    if (!from || !to || *to <= *from) return form;
    match.options.faults.network_outages.push_back({*team, *from, *to, {}});  // the whole radio
    return std::nullopt;
  }
  // penalise and crash: TEAM:NUMBER@SECONDS, a penalty with an optional +SECONDS off.
  // NUMBER up to the largest team a match fields (referee.h); one beyond the match's TEAM is
  // caught by match_config_problems, which knows the playbooks.
  const bool crash = word == "crash";
  const std::string numbers =
      "TEAM home or away, NUMBER 1 to " + std::to_string(sim::referee::kMaxTeamSize);
  const std::string form =
      crash ? "TEAM:NUMBER@SECONDS, " + numbers + " (e.g. away:3@120)"
            : "TEAM:NUMBER@SECONDS[+SECONDS], " + numbers + " (e.g. home:2@60+30)";
  const std::size_t colon = value.find(':');
  if (colon == value.npos || at == value.npos || colon > at || !team) return form;
  const auto number = parse_whole<int>(value.substr(colon + 1, at - colon - 1));
  if (!number || *number < 1 || *number > sim::referee::kMaxTeamSize) return form;
  std::string_view time = value.substr(at + 1);
  // Unless given, a scripted penalty lasts as long as the referee's own.
  double duration = sim::referee::default_referee_config().penalty_seconds;
  if (const std::size_t plus = time.find('+'); plus != time.npos) {
    if (crash) return form;
    const auto d = parse_seconds(time.substr(plus + 1));
    if (!d || *d <= 0) return form;
    duration = *d;
    time = time.substr(0, plus);
  }
  const auto t = parse_seconds(time);
  if (!t) return form;
  sim::match::RobotFault fault;
  fault.robot = {*team, *number};
  fault.at = *t;
  fault.duration = crash ? 0 : duration;
  fault.for_good = crash;
  match.options.faults.robot_faults.push_back(fault);
  return std::nullopt;
}

std::optional<std::string> add_fault_file(std::string_view name, std::string_view text,
                                          MatchFlags& match) {
  MatchFlags scratch = match;  // nothing of a bad file is added
  int line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    ++line_number;
    std::size_t end = text.find('\n', start);
    if (end == text.npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    if (const std::size_t hash = line.find('#'); hash != line.npos) line = line.substr(0, hash);
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
    while (!line.empty() && blank(line.front())) line.remove_prefix(1);
    while (!line.empty() && blank(line.back())) line.remove_suffix(1);
    if (line.empty()) continue;
    const std::string where = std::string(name) + ":" + std::to_string(line_number) + ": ";
    std::size_t gap = 0;
    while (gap < line.size() && !blank(line[gap])) ++gap;
    const std::string_view word = line.substr(0, gap);
    std::string_view value = line.substr(gap);
    while (!value.empty() && blank(value.front())) value.remove_prefix(1);
    if (!is_fault_word(word)) {
      return where + "unknown fault `" + std::string(word) +
             "` (the faults: penalise, crash, crash-leader, radio-out, penalty-rate, crash-rate)";
    }
    if (value.empty() || value.find_first_of(" \t") != value.npos) {
      return where + "`" + std::string(word) + "` needs one value";
    }
    if (const auto what = add_fault(word, value, scratch)) {
      return where + "`" + std::string(word) + "` needs " + *what + ", not `" + std::string(value) +
             "`";
    }
  }
  match = std::move(scratch);
  return std::nullopt;
}

bool resolve_default_playbooks(std::string_view command, MatchFlags& match) {
  if (!match.home.empty() && !match.away.empty()) return true;
  const std::string home = example_playbook("cmpack_legged.play");
  const std::string away = example_playbook("clockwork_orange_2001.play");
  if (home.empty()) {
    usage_error(command, "cannot find the example playbooks (" + where_data_was_looked_for() +
                             "): give --home and --away, or reinstall huddle");
    return false;
  }
  if (match.home.empty()) match.home = home;
  if (match.away.empty()) match.away = away;
  return true;
}

MatchFlagResult read_match_flag(std::string_view command, const FlagArgument& argument,
                                std::span<const std::string_view> args, std::size_t& i,
                                MatchFlags& match) {
  const std::string_view flag = argument.flag;
  if (diag::is_warning_flag(argument.flag) && !argument.value) {
    if (auto error = diag::add_warning_flag(flag, match.warnings)) {
      usage_error(command, *error);
      return MatchFlagResult::Bad;
    }
    return MatchFlagResult::Read;
  }
  const bool known = flag == "--home" || flag == "--away" || flag == "--profile" ||
                     flag == "--seed" || flag == "--half-seconds" || flag == "--halftime-seconds" ||
                     flag == "--latency" || flag == "--jitter" || flag == "--loss" ||
                     flag == "--faults" ||
                     (flag.starts_with("--") && is_fault_word(flag.substr(2)));
  if (!known) return MatchFlagResult::NotMatchFlag;
  const std::optional<std::string_view> value = flag_value(command, argument, args, i);
  if (!value) return MatchFlagResult::Bad;
  const std::string text(*value);
  const auto bad = [&](const char* what) {
    bad_value(command, flag, what, text);
    return MatchFlagResult::Bad;
  };
  // A number of seconds into `field`: > 0, or >= 0 when `zero_allowed`.
  const auto seconds = [&](std::optional<double>& field, bool zero_allowed) {
    const auto s = parse_number(text);
    if (!s || *s < 0 || (*s == 0 && !zero_allowed)) {
      return bad(zero_allowed ? "a number of seconds >= 0" : "a number of seconds > 0");
    }
    field = *s;
    return MatchFlagResult::Read;
  };
  if (flag == "--faults") {
    std::string error;
    const std::optional<std::string> file = diag::read_file(text, error);
    if (!file) {
      usage_error(command, "cannot read the fault file " + text + ": " + error);
      return MatchFlagResult::Bad;
    }
    if (const auto problem = add_fault_file(text, *file, match)) {
      usage_error(command, *problem);
      return MatchFlagResult::Bad;
    }
  } else if (is_fault_word(flag.substr(2))) {
    if (const auto what = add_fault(flag.substr(2), text, match)) return bad(what->c_str());
  } else if (flag == "--home") {
    match.home = text;
  } else if (flag == "--away") {
    match.away = text;
  } else if (flag == "--profile") {
    if (sim::physics::find_profile(text) == nullptr) return bad("legged or midsize");
    match.options.profile = text;
  } else if (flag == "--seed") {
    const auto seed = parse_whole<std::uint64_t>(text);
    if (!seed) return bad("a whole number >= 0");
    match.options.seed = *seed;
  } else if (flag == "--half-seconds") {
    return seconds(match.options.half_seconds, false);
  } else if (flag == "--halftime-seconds") {
    return seconds(match.options.halftime_seconds, true);
  } else if (flag == "--latency") {
    return seconds(match.options.latency, true);
  } else if (flag == "--jitter") {
    return seconds(match.options.jitter, true);
  } else if (flag == "--loss") {
    const auto f = parse_number(text);
    if (!f || *f < 0 || *f > 1) return bad("a fraction from 0 to 1");
    match.options.loss = *f;
  }
  return MatchFlagResult::Read;
}

}  // namespace huddle::cli
