#include "cli/flags.h"

#include <cmath>
#include <cstdlib>

#include "cli/command.h"
#include "cli/install_paths.h"
#include "compiler/diag/source.h"
#include "sim/match/fault_words.h"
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

std::optional<std::string> add_fault_file(std::string_view name, std::string_view text,
                                          MatchFlags& match) {
  sim::match::MatchOptions scratch = match.options;  // nothing of a bad file is added
  int line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    ++line_number;
    std::size_t end = text.find('\n', start);
    if (end == text.npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    if (const std::size_t hash = line.find('#'); hash != line.npos) line = line.substr(0, hash);
    if (line.find_first_not_of(" \t\r") == line.npos) continue;
    if (const auto problem = sim::match::add_fault_line(line, scratch)) {
      return std::string(name) + ":" + std::to_string(line_number) + ": " + *problem;
    }
  }
  match.options = std::move(scratch);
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
                     (flag.starts_with("--") && sim::match::is_fault_word(flag.substr(2)));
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
  } else if (sim::match::is_fault_word(flag.substr(2))) {
    if (const auto what = sim::match::add_fault(flag.substr(2), text, match.options)) {
      return bad(what->c_str());
    }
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
