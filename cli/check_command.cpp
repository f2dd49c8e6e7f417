// huddle check [--format=text|json] [-Wno-CODE…] [-Werror] FILE...
#include <cstdio>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/diagnostic_output.h"
#include "compiler/compile.h"

namespace huddle::cli {

int run_check(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    std::fputs(command_named("check").usage.data(), stdout);
    return kExitOk;
  }
  OutputFormat format = OutputFormat::Text;
  diag::WarningPolicy warnings;
  std::vector<std::string> paths;
  for (std::string_view arg : args) {
    if (arg.starts_with("--format=")) {
      auto parsed = parse_format(arg.substr(9));
      if (!parsed)
        return usage_error("check", "unknown format `" + std::string(arg.substr(9)) + "`");
      format = *parsed;
    } else if (diag::is_warning_flag(arg)) {
      if (auto error = diag::add_warning_flag(arg, warnings)) return usage_error("check", *error);
    } else if (arg.starts_with("-") && arg != "-") {
      return usage_error("check", "unknown option `" + std::string(arg) + "`");
    } else {
      paths.emplace_back(arg);
    }
  }
  if (paths.empty()) return usage_error("check", "no playbook given");

  diag::SourceManager sources;
  std::vector<diag::FileId> files;
  std::vector<diag::Diagnostic> all;
  std::vector<diag::SilencedWarning> silenced;
  bool io_error = false;
  for (const std::string& path : paths) {
    const compiler::FileCompileOutput compiled = compiler::compile_file(sources, path, warnings);
    if (compiled.read_error) {
      std::fprintf(stderr, "huddle check: %s\n", compiled.read_error->c_str());
      io_error = true;
      continue;
    }
    const compiler::CompileOutput& output = compiled.output;
    files.push_back(compiled.file);
    const auto& list = output.diagnostics.all();
    all.insert(all.end(), list.begin(), list.end());
    silenced.insert(silenced.end(), output.silenced.begin(), output.silenced.end());
  }
  const bool has_errors =
      print_diagnostics(all, sources, files, format, stdout, warnings, silenced);
  if (io_error) return kExitUsage;
  return has_errors ? kExitInvalid : kExitOk;
}

}  // namespace huddle::cli
