#include "cli/flags.h"

#include <cmath>
#include <cstdlib>

#include "cli/command.h"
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

MatchFlagResult read_match_flag(std::string_view command, const FlagArgument& argument,
                                std::span<const std::string_view> args, std::size_t& i,
                                MatchFlags& match) {
  const std::string_view flag = argument.flag;
  const bool known = flag == "--home" || flag == "--away" || flag == "--profile" ||
                     flag == "--seed" || flag == "--half-seconds" || flag == "--halftime-seconds" ||
                     flag == "--latency" || flag == "--jitter" || flag == "--loss";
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
  if (flag == "--home") {
    match.home = text;
  } else if (flag == "--away") {
    match.away = text;
  } else if (flag == "--profile") {
    if (sim::physics::find_profile(text) == nullptr) return bad("legged or midsize");
    match.profile = text;
  } else if (flag == "--seed") {
    const auto seed = parse_whole<std::uint64_t>(text);
    if (!seed) return bad("a whole number >= 0");
    match.seed = *seed;
  } else if (flag == "--half-seconds") {
    return seconds(match.half_seconds, false);
  } else if (flag == "--halftime-seconds") {
    return seconds(match.halftime_seconds, true);
  } else if (flag == "--latency") {
    return seconds(match.latency, true);
  } else if (flag == "--jitter") {
    return seconds(match.jitter, true);
  } else if (flag == "--loss") {
    const auto f = parse_number(text);
    if (!f || *f < 0 || *f > 1) return bad("a fraction from 0 to 1");
    match.loss = *f;
  }
  return MatchFlagResult::Read;
}

}  // namespace huddle::cli
