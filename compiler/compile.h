// The compiler's driver: a playbook file in, its IR and every diagnostic out.
//   prelude + file --syntax::parse--> ASTs --sema::analyze--> SemanticModel --lower--> ir::Playbook
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/diag/warning_policy.h"
#include "compiler/ir/ir.h"

namespace huddle::compiler {

struct CompileOutput {
  std::optional<ir::Playbook> playbook;  // present iff there is no error
  diag::Diagnostics diagnostics;         // sorted by position (file, line, column)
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

}  // namespace huddle::compiler
