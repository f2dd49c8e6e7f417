// The compiler's driver: a playbook file in, its IR and every diagnostic out.
//   prelude + file --syntax::parse--> ASTs --sema::analyze--> SemanticModel --lower--> ir::Playbook
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "compiler/diag/diagnostic.h"
#include "compiler/ir/ir.h"
#include "compiler/sema/semantic_model.h"
#include "compiler/syntax/ast.h"

namespace huddle::compiler {

struct CompileOutput {
  std::optional<ir::Playbook> playbook;  // present iff there is no error
  diag::Diagnostics diagnostics;         // sorted by position (file, line, column)
};

// Compiles `file` of `sources` against the prelude, which it adds to `sources` (as
// kPreludePath) so that diagnostics and notes can quote it. Never throws on any input.
CompileOutput compile(diag::SourceManager& sources, diag::FileId file);

// Adds `text` to `sources` under `path`, then compiles it.
CompileOutput compile_text(diag::SourceManager& sources, std::string path, std::string text);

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

  Analysis() = default;
  Analysis(const Analysis&) = delete;
  Analysis& operator=(const Analysis&) = delete;
};

// Parses and analyses `text` (under `path`) against the prelude. Never throws on any input.
std::unique_ptr<const Analysis> analyze_text(std::string path, std::string text);

}  // namespace huddle::compiler
