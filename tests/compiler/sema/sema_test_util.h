// Shared by the tests of tests/compiler/sema/: compile a text, pick out diagnostics.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"

namespace huddle::testing_util {

struct Compiled {
  diag::SourceManager sources;
  compiler::CompileOutput output;

  const ir::Playbook& ir() const { return *output.playbook; }
  const std::vector<diag::Diagnostic>& diagnostics() const { return output.diagnostics.all(); }

  // The diagnostics with `code`, in position order.
  std::vector<const diag::Diagnostic*> with_code(std::string_view code) const {
    std::vector<const diag::Diagnostic*> found;
    for (const diag::Diagnostic& d : diagnostics()) {
      if (d.code == code) found.push_back(&d);
    }
    return found;
  }

  // "CODE message" of every diagnostic, for a readable failure.
  std::string dump() const {
    std::string out;
    for (const diag::Diagnostic& d : diagnostics()) out += diag::render_console(d, sources);
    return out;
  }
};

inline Compiled compile(std::string text, std::string path = "tests/test.play") {
  Compiled c;
  c.output = compiler::compile_text(c.sources, std::move(path), std::move(text));
  return c;
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline std::filesystem::path source_dir() { return HUDDLE_SOURCE_DIR; }

}  // namespace huddle::testing_util
