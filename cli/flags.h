// Reading the flags of the subcommands that take many (`run`, `serve`): `--flag value` or
// `--flag=value`, numbers checked whole and finite, and the same words for every usage error.
#pragma once

#include <charconv>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace huddle::cli {

// A finite decimal number, all of `text`.
std::optional<double> parse_number(std::string_view text);

// A whole number of type T, all of `text`.
template <class T>
std::optional<T> parse_whole(std::string_view text) {
  T value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) return std::nullopt;
  return value;
}

// One argument split into its flag and, for `--flag=value`, the value.
struct FlagArgument {
  std::string_view flag;
  std::optional<std::string_view> value;
};
FlagArgument split_flag(std::string_view argument);

// The value of the flag at args[i]: its `=value`, or the next argument (then i moves past it).
// Prints the usage error and returns nullopt when there is none.
std::optional<std::string_view> flag_value(std::string_view command, const FlagArgument& argument,
                                           std::span<const std::string_view> args, std::size_t& i);

// Prints the usage error for an argument that is no flag of `command`.
void unknown_argument(std::string_view command, std::string_view flag);

// Prints "`--flag` needs WHAT, not `TEXT`" as a usage error.
void bad_value(std::string_view command, std::string_view flag, std::string_view what,
               std::string_view text);

}  // namespace huddle::cli
