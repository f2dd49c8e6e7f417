// libFuzzer target: any bytes through the whole compiler and both diagnostic emitters, which quote
// the user's bytes back. ARCHITECTURE.md's first invariant: the compiler never crashes, hangs or
// reads outside the files it was given, whatever the input. Besides the sanitizers' findings, the
// checks below abort on what a coach would notice: IR for a file with errors, a file rejected
// without an error, a diagnostic pointing at a line the file does not have. Run it with
// scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "compiler/diag/diagnostic_json.h"

namespace {

using huddle::diag::Diagnostic;
using huddle::diag::SourceManager;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "compiler_fuzz: invariant violated: %s\n", what);
  std::abort();
}

std::uint32_t line_count(std::string_view text) {
  std::uint32_t lines = 1;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  return lines;
}

// A diagnostic either concerns a whole file (no position) or points inside one of the files the
// compilation was given: its lines and columns exist and its span runs forwards.
void check_position(const Diagnostic& d, const SourceManager& sources) {
  if (!d.range.valid()) return;
  std::uint32_t lines = 0;
  try {
    lines = line_count(sources.file(d.range.file).text);
  } catch (const std::out_of_range&) {
    fail("diagnostic in a file that was never added");
  }
  if (d.range.line > lines || d.range.end_line > lines) fail("diagnostic past the last line");
  // Columns count code points; one past the last is where a caret at the end of a line goes.
  const auto columns = [&](std::uint32_t line) {
    std::uint32_t count = 1;
    for (const char c : sources.line_text(d.range.file, line)) {
      count += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
    }
    return count;
  };
  if (d.range.column == 0 || d.range.column > columns(d.range.line)) {
    fail("diagnostic starts at a column its line does not have");
  }
  if (d.range.end_line < d.range.line ||
      (d.range.end_line == d.range.line && d.range.end_column < d.range.column)) {
    fail("diagnostic span runs backwards");
  }
  if (d.range.end_column > columns(d.range.end_line) + 1) {
    fail("diagnostic span ends past its line");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  SourceManager sources;
  const huddle::diag::FileId file =
      sources.add("fuzz.play", std::string(reinterpret_cast<const char*>(data), size));
  const huddle::compiler::CompileOutput output = huddle::compiler::compile(sources, file);

  const auto& all = output.diagnostics.all();
  if (output.playbook.has_value() && output.diagnostics.has_errors()) fail("IR despite errors");
  if (!output.playbook.has_value() && !output.diagnostics.has_errors()) {
    fail("no IR and no error");
  }
  std::size_t rendered = 0;
  for (const Diagnostic& d : all) {
    check_position(d, sources);
    for (const Diagnostic& note : d.notes) check_position(note, sources);
    rendered += huddle::diag::render_console(d, sources).size();
  }
  rendered += huddle::diag::render_json(all, sources, {file}).size();
  if (!all.empty() && rendered == 0) fail("diagnostics rendered to nothing");
  return 0;
}
