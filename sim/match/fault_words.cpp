#include "sim/match/fault_words.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>

#include "sim/physics/profile.h"

namespace huddle::sim::match {

namespace {

// A finite decimal number, all of `text`, read as the command line reads its numbers
// (cli/flags.h's parse_number: strtod), so that a flag and a file's line agree.
std::optional<double> parse_number(std::string_view text) {
  const std::string copy(text);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

std::optional<int> parse_whole(std::string_view text) {
  int value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

// "home" or "away" as the team index; nullopt otherwise.
std::optional<int> parse_team(std::string_view text) {
  if (text == "home") return physics::kHome;
  if (text == "away") return physics::kAway;
  return std::nullopt;
}

// Seconds >= 0.
std::optional<double> parse_seconds(std::string_view text) {
  const auto s = parse_number(text);
  if (!s || *s < 0) return std::nullopt;
  return s;
}

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

}  // namespace

bool is_fault_word(std::string_view word) {
  return std::find(kFaultWords.begin(), kFaultWords.end(), word) != kFaultWords.end();
}

std::optional<std::string> add_fault(std::string_view word, std::string_view value,
                                     MatchOptions& options) {
  if (word == "penalty-rate" || word == "crash-rate") {
    const auto rate = parse_number(value);
    if (!rate || *rate < 0) return "a rate per robot per minute of play >= 0";
    (word == "penalty-rate" ? options.penalty_rate : options.crash_rate) = *rate;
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
      options.faults.leader_crashes.push_back({*team, *t});
      return std::nullopt;
    }
    const std::size_t dash = time.find('-');
    if (dash == time.npos) return form;
    const auto from = parse_seconds(time.substr(0, dash));
    const auto to = parse_seconds(time.substr(dash + 1));
    if (!from || !to || *to <= *from) return form;
    options.faults.network_outages.push_back({*team, *from, *to, {}});  // the whole radio
    return std::nullopt;
  }
  // penalise and crash: TEAM:NUMBER@SECONDS, a penalty with an optional +SECONDS off.
  // NUMBER up to the largest team a match fields (referee.h); one beyond the match's TEAM is
  // caught by match_config_problems, which knows the playbooks.
  const bool crash = word == "crash";
  const std::string numbers =
      "TEAM home or away, NUMBER 1 to " + std::to_string(referee::kMaxTeamSize);
  const std::string form =
      crash ? "TEAM:NUMBER@SECONDS, " + numbers + " (e.g. away:3@120)"
            : "TEAM:NUMBER@SECONDS[+SECONDS], " + numbers + " (e.g. home:2@60+30)";
  const std::size_t colon = value.find(':');
  if (colon == value.npos || at == value.npos || colon > at || !team) return form;
  const auto number = parse_whole(value.substr(colon + 1, at - colon - 1));
  if (!number || *number < 1 || *number > referee::kMaxTeamSize) return form;
  std::string_view time = value.substr(at + 1);
  // Unless given, a scripted penalty lasts as long as the referee's own.
  double duration = referee::default_referee_config().penalty_seconds;
  if (const std::size_t plus = time.find('+'); plus != time.npos) {
    if (crash) return form;
    const auto d = parse_seconds(time.substr(plus + 1));
    if (!d || *d <= 0) return form;
    duration = *d;
    time = time.substr(0, plus);
  }
  const auto t = parse_seconds(time);
  if (!t) return form;
  RobotFault fault;
  fault.robot = {*team, *number};
  fault.at = *t;
  fault.duration = crash ? 0 : duration;
  fault.for_good = crash;
  options.faults.robot_faults.push_back(fault);
  return std::nullopt;
}

std::optional<std::string> add_fault_line(std::string_view line, MatchOptions& options) {
  while (!line.empty() && blank(line.front())) line.remove_prefix(1);
  while (!line.empty() && blank(line.back())) line.remove_suffix(1);
  std::size_t gap = 0;
  while (gap < line.size() && !blank(line[gap])) ++gap;
  const std::string_view word = line.substr(0, gap);
  std::string_view value = line.substr(gap);
  while (!value.empty() && blank(value.front())) value.remove_prefix(1);
  if (!is_fault_word(word)) {
    std::string words;
    for (std::string_view known : kFaultWords) {
      words += (words.empty() ? "" : ", ") + std::string(known);
    }
    const std::string what = word.empty() ? "no fault: a fault is its word and its value"
                                          : "unknown fault `" + std::string(word) + "`";
    return what + " (the faults: " + words + ")";
  }
  if (value.empty() || value.find_first_of(" \t") != value.npos) {
    return "`" + std::string(word) + "` needs one value";
  }
  if (const auto what = add_fault(word, value, options)) {
    return "`" + std::string(word) + "` needs " + *what + ", not `" + std::string(value) + "`";
  }
  return std::nullopt;
}

}  // namespace huddle::sim::match
