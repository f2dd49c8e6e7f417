// Reading the flags of the subcommands that take many (`run`, `serve`): `--flag value` or
// `--flag=value`, numbers checked whole and finite, and the same words for every usage error.
// The flags that shape a match, which both take, are read and checked here once (MatchFlags).
#pragma once

#include <charconv>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "compiler/diag/warning_policy.h"
#include "sim/match/match_config.h"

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

// The flags that shape a match, taken alike by `run` and `serve`, with the defaults of both.
struct MatchFlags {
  // --home, --away; empty: the example playbooks huddle ships (install_paths.h), the legged
  // league's CMPack-style playbook against Clockwork Orange's 2001 plays (both TEAM 4).
  std::string home;
  std::string away;
  // --profile, --seed, --half-seconds, --halftime-seconds, --latency, --jitter, --loss; the
  // fault flags (--penalise, --crash, --crash-leader, --radio-out, --penalty-rate, --crash-rate)
  // and the lines of --faults files: the defaults and units are MatchOptions'.
  sim::match::MatchOptions options;
  diag::WarningPolicy warnings;  // -Wno-CODE, -Werror: how both playbooks are compiled
};

// Adds every fault of a fault file (`text`, read from `name`): one fault per line, the flag's
// word and its value (`crash away:3@120`, sim/match/fault_words.h), `#` to the end of a line a
// comment. On the first bad line, "NAME:LINE: what is wrong", and nothing of the file is added.
std::optional<std::string> add_fault_file(std::string_view name, std::string_view text,
                                          MatchFlags& match);

// The example playbooks for --home and --away when they were not given, from huddle's data
// folder. False, with the usage error printed, when there is no data folder to take them from.
bool resolve_default_playbooks(std::string_view command, MatchFlags& match);

// What read_match_flag made of one argument.
enum class MatchFlagResult {
  NotMatchFlag,  // not one of MatchFlags' flags: nothing printed, i unchanged
  Read,          // read into MatchFlags (i past its value)
  Bad,           // its value is missing or bad: the usage error is printed
};

// Reads the argument at args[i] into `match` when it is one of MatchFlags' flags, its value
// taken as flag_value takes it.
MatchFlagResult read_match_flag(std::string_view command, const FlagArgument& argument,
                                std::span<const std::string_view> args, std::size_t& i,
                                MatchFlags& match);

}  // namespace huddle::cli
