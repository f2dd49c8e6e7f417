// The compiler's driver: a playbook file in, its IR and every diagnostic out.
//   prelude + file --syntax::parse--> ASTs --sema::analyze--> SemanticModel --lower--> ir::Playbook
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/diag/warning_policy.h"
#include "compiler/sema/semantic_model.h"
#include "compiler/syntax/ast.h"
#include "ir/ir.h"

namespace huddle::compiler {

struct CompileOutput {
  std::optional<ir::Playbook> playbook;         // present iff there is no error
  diag::Diagnostics diagnostics;                // sorted by position (file, line, column)
  std::vector<diag::SilencedWarning> silenced;  // the warnings `warnings` kept quiet
};

// Compiles `file` of `sources` against the prelude, which it adds to `sources` (as
// kPreludePath) so that diagnostics and notes can quote it, then applies the warning policy
// (with -Werror a warning is an error, so there is no IR). Never throws on any input.
CompileOutput compile(diag::SourceManager& sources, diag::FileId file,
                      const diag::WarningPolicy& warnings = {});

// Adds `text` to `sources` under `path`, then compiles it.
CompileOutput compile_text(diag::SourceManager& sources, std::string path, std::string text,
                           const diag::WarningPolicy& warnings = {});

// What compile_file made of a playbook file.
struct FileCompileOutput {
  // "cannot read PATH: REASON" when the file could not be read; then nothing was added to the
  // sources and `output` is empty (no IR, no diagnostics).
  std::optional<std::string> read_error;
  diag::FileId file = 0;  // the file in the sources, when it was read
  CompileOutput output;
};

// Reads the file at `path` whole (diag::read_file) and compiles it under that path, as
// `compile_text` does. Never throws: an unreadable file is `read_error`.
FileCompileOutput compile_file(diag::SourceManager& sources, const std::string& path,
                               const diag::WarningPolicy& warnings = {});

// The front end's whole result for one file, kept for the tools that ask about names and
// positions (the language server): the same phases and diagnostics as `compile`, without
// lowering. The model points into the ASTs, so an Analysis stays where it was made.
struct Analysis {
  diag::SourceManager sources;  // the file, then the prelude
  diag::FileId file = 0;
  diag::FileId prelude_file = 0;
  ast::Playbook prelude;
  ast::Playbook playbook;
  sema::SemanticModel model;
  diag::Diagnostics diagnostics;  // exactly `compile`'s, sorted by position
  std::vector<diag::SilencedWarning> silenced;

  Analysis() = default;
  Analysis(const Analysis&) = delete;
  Analysis& operator=(const Analysis&) = delete;
};

// Parses and analyses `text` (under `path`) against the prelude, then applies the warning
// policy as `compile` does. Never throws on any input.
std::unique_ptr<const Analysis> analyze_text(std::string path, std::string text,
                                             const diag::WarningPolicy& warnings = {});

}  // namespace huddle::compiler
