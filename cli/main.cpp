// huddle: one executable, one subcommand per task (like git or cargo).
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"

namespace {

void print_help() {
  std::printf("usage: huddle COMMAND [ARGS]\n\nCommands:\n");
  for (const huddle::cli::Command& command : huddle::cli::commands()) {
    std::printf("  %-10.*s %.*s\n", static_cast<int>(command.name.size()), command.name.data(),
                static_cast<int>(command.summary.size()), command.summary.data());
  }
  std::printf("\n`huddle COMMAND --help` tells more about one command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_help();
    return args.empty() ? huddle::cli::kExitUsage : huddle::cli::kExitOk;
  }
  if (args[0] == "--version") {
    std::printf("huddle 0.1.0\n");
    return huddle::cli::kExitOk;
  }
  for (const huddle::cli::Command& command : huddle::cli::commands()) {
    if (command.name == args[0]) {
      return command.run(std::span<const std::string_view>(args).subspan(1));
    }
  }
  std::fprintf(stderr, "huddle: unknown command `%.*s`; `huddle --help` lists the commands\n",
               static_cast<int>(args[0].size()), args[0].data());
  return huddle::cli::kExitUsage;
}
