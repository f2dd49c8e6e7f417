// The compiler's driver: a playbook file in, its IR and every diagnostic out.
//   prelude + file --syntax::parse--> ASTs --sema::analyze--> SemanticModel --lower--> ir::Playbook
#pragma once

#include <optional>
#include <string>

#include "compiler/diag/diagnostic.h"
#include "compiler/ir/ir.h"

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

}  // namespace huddle::compiler
