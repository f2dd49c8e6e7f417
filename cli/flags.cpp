#include "cli/flags.h"

#include <cmath>
#include <cstdlib>

#include "cli/command.h"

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

}  // namespace huddle::cli
