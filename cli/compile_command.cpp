// huddle compile [--format=text|json] [-Wno-CODE…] [-Werror] FILE [-o OUT]
#include <cstdio>
#include <string>

#include "cli/command.h"
#include "cli/diagnostic_output.h"
#include "compiler/compile.h"
#include "ir/ir_json.h"

namespace huddle::cli {

int run_compile(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    std::fputs(command_named("compile").usage.data(), stdout);
    return kExitOk;
  }
  OutputFormat format = OutputFormat::Text;
  diag::WarningPolicy warnings;
  std::string path;
  std::string out_path;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (arg == "-o") {
      if (i + 1 >= args.size()) return usage_error("compile", "`-o` needs a file name");
      out_path = std::string(args[++i]);
    } else if (arg.starts_with("--format=")) {
      auto parsed = parse_format(arg.substr(9));
      if (!parsed)
        return usage_error("compile", "unknown format `" + std::string(arg.substr(9)) + "`");
      format = *parsed;
    } else if (diag::is_warning_flag(arg)) {
      if (auto error = diag::add_warning_flag(arg, warnings)) return usage_error("compile", *error);
    } else if (arg.starts_with("-")) {
      return usage_error("compile", "unknown option `" + std::string(arg) + "`");
    } else if (path.empty()) {
      path = std::string(arg);
    } else {
      return usage_error("compile", "one playbook at a time");
    }
  }
  if (path.empty()) return usage_error("compile", "no playbook given");

  diag::SourceManager sources;
  compiler::FileCompileOutput compiled = compiler::compile_file(sources, path, warnings);
  if (compiled.read_error) {
    std::fprintf(stderr, "huddle compile: %s\n", compiled.read_error->c_str());
    return kExitUsage;
  }
  const diag::FileId file = compiled.file;
  compiler::CompileOutput& output = compiled.output;
  // Diagnostics go to stderr in both formats: stdout carries the IR.
  const bool has_errors = print_diagnostics(output.diagnostics.all(), sources, {file}, format,
                                            stderr, warnings, output.silenced);
  if (has_errors || !output.playbook) return kExitInvalid;

  const std::string ir_text = ir::to_json_text(*output.playbook);
  if (out_path.empty()) {
    std::fwrite(ir_text.data(), 1, ir_text.size(), stdout);
    return kExitOk;
  }
  std::string error;
  if (!diag::write_file_atomically(out_path, ir_text, error)) {
    std::fprintf(stderr, "huddle compile: cannot write %s: %s\n", out_path.c_str(), error.c_str());
    return kExitUsage;
  }
  return kExitOk;
}

}  // namespace huddle::cli
