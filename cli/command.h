// The `huddle` executable's subcommands. Each is a small function over its arguments that calls
// a library; main.cpp only dispatches. A new subcommand is one more entry in commands().
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace huddle::cli {

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInvalid = 1;  // the input has errors (diagnostics were printed)
inline constexpr int kExitUsage = 2;    // a usage or I/O error

struct Command {
  std::string_view name;
  std::string_view summary;  // one line for `huddle --help`
  std::string_view usage;    // the whole text of `huddle NAME --help`
  int (*run)(std::span<const std::string_view> args);
};

std::span<const Command> commands();
// The entry of commands() named `name` (which must be one: a command asks for its own).
const Command& command_named(std::string_view name);

int run_check(std::span<const std::string_view> args);
int run_compile(std::span<const std::string_view> args);
int run_run(std::span<const std::string_view> args);
int run_experiment(std::span<const std::string_view> args);
int run_serve(std::span<const std::string_view> args);
int run_lsp(std::span<const std::string_view> args);
int run_fmt(std::span<const std::string_view> args);

// Helpers for the commands.
bool wants_help(std::span<const std::string_view> args);
// Prints `huddle NAME: message` and a pointer to --help on stderr; returns kExitUsage.
int usage_error(std::string_view command, std::string_view message);

}  // namespace huddle::cli
