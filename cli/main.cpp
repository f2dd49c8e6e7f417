// huddle: one executable, one subcommand per task (like git or cargo).
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/man_pages.h"

namespace {

void print_help() {
  std::printf("usage: huddle COMMAND [ARGS]\n\nCommands:\n");
  for (const huddle::cli::Command& command : huddle::cli::commands()) {
    std::printf("  %-10.*s %.*s\n", static_cast<int>(command.name.size()), command.name.data(),
                static_cast<int>(command.summary.size()), command.summary.data());
  }
  std::printf(
      "\n`huddle COMMAND --help` tells more about one command (and `man huddle-COMMAND`\n"
      "where huddle is installed). `huddle --version` prints the version, and\n"
      "`huddle --man-pages DIR` writes the man pages to DIR.\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_help();
    return args.empty() ? huddle::cli::kExitUsage : huddle::cli::kExitOk;
  }
  if (args[0] == "--version") {
    std::printf("huddle %s\n", HUDDLE_VERSION);
    return huddle::cli::kExitOk;
  }
  if (args[0] == "--man-pages") {
    if (args.size() != 2) {
      return huddle::cli::usage_error("--man-pages", "give the one folder to write them to");
    }
    std::string error;
    if (!huddle::cli::write_man_pages(std::string(args[1]), error)) {
      std::fprintf(stderr, "huddle --man-pages: %s\n", error.c_str());
      return huddle::cli::kExitUsage;
    }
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
