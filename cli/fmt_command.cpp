// huddle fmt [--check] [FILE...]
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/diagnostic_output.h"
#include "compiler/diag/source.h"
#include "compiler/syntax/format.h"

namespace huddle::cli {
namespace {

constexpr std::string_view kStdin = "-";

std::string read_stdin() {
  std::ostringstream text;
  text << std::cin.rdbuf();
  return std::move(text).str();
}

}  // namespace

int run_fmt(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    std::fputs(command_named("fmt").usage.data(), stdout);
    return kExitOk;
  }
  bool check = false;
  std::vector<std::string> paths;
  for (std::string_view arg : args) {
    if (arg == "--check") {
      check = true;
    } else if (arg.starts_with("-") && arg != kStdin) {
      return usage_error("fmt", "unknown option `" + std::string(arg) + "`");
    } else {
      paths.emplace_back(arg);
    }
  }
  if (paths.empty()) paths.emplace_back(kStdin);

  diag::SourceManager sources;
  bool io_error = false;
  bool invalid = false;
  bool would_change = false;
  for (const std::string& path : paths) {
    const bool from_stdin = path == kStdin;
    std::string error;
    std::optional<std::string> text = from_stdin ? read_stdin() : diag::read_file(path, error);
    if (!text) {
      std::fprintf(stderr, "huddle fmt: cannot read %s: %s\n", path.c_str(), error.c_str());
      io_error = true;
      continue;
    }
    const diag::FileId file = sources.add(from_stdin ? "<stdin>" : path, std::move(*text));
    diag::Diagnostics diagnostics;
    const std::optional<std::string> formatted = syntax::format(sources, file, diagnostics);
    if (!formatted) {  // syntax errors: reported, and the file stays as it was
      print_diagnostics(diagnostics.all(), sources, {file}, OutputFormat::Text, stdout);
      invalid = true;
      continue;
    }
    const bool changed = *formatted != sources.file(file).text;
    if (check) {
      if (changed) std::printf("%s\n", sources.file(file).path.c_str());
      would_change = would_change || changed;
    } else if (from_stdin) {
      std::fwrite(formatted->data(), 1, formatted->size(), stdout);
    } else if (changed && !diag::write_file_atomically(path, *formatted, error)) {
      std::fprintf(stderr, "huddle fmt: cannot write %s: %s\n", path.c_str(), error.c_str());
      io_error = true;
    }
  }
  if (io_error) return kExitUsage;
  return invalid || would_change ? kExitInvalid : kExitOk;
}

}  // namespace huddle::cli
