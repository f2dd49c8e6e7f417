// huddle lsp [--prelude-dir DIR] [-Wno-CODE…] [-Werror]
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli/command.h"
#include "compiler/diag/warning_policy.h"
#include "lsp/server.h"

namespace huddle::cli {

int run_lsp(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    std::fputs(command_named("lsp").usage.data(), stdout);
    return kExitOk;
  }
  const char* tmpdir = std::getenv("TMPDIR");
  std::string prelude_dir = tmpdir != nullptr && *tmpdir != '\0' ? tmpdir : "/tmp";
  diag::WarningPolicy warnings;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--prelude-dir" && i + 1 < args.size()) {
      prelude_dir = std::string(args[++i]);
    } else if (args[i].starts_with("--prelude-dir=")) {
      prelude_dir = std::string(args[i].substr(14));
    } else if (diag::is_warning_flag(args[i])) {
      if (auto error = diag::add_warning_flag(args[i], warnings)) return usage_error("lsp", *error);
    } else if (args[i] == "--stdio") {
      // What vscode-languageclient and others add by default: stdio is all we speak.
    } else {
      return usage_error("lsp", "unknown argument `" + std::string(args[i]) + "`");
    }
  }
  return lsp::run_stdio(STDIN_FILENO, STDOUT_FILENO, prelude_dir, warnings);
}

}  // namespace huddle::cli
