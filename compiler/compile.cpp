#include "compiler/compile.h"

#include <utility>

#include "compiler/lower/lower.h"
#include "compiler/prelude.h"
#include "compiler/sema/analyze.h"
#include "compiler/syntax/parse.h"

namespace huddle::compiler {

CompileOutput compile(diag::SourceManager& sources, diag::FileId file,
                      const diag::WarningPolicy& warnings) {
  CompileOutput out;
  const diag::FileId prelude_file =
      sources.add(std::string(kPreludePath), std::string(prelude_text()));
  const ast::Playbook prelude = syntax::parse(sources, prelude_file, out.diagnostics);
  const ast::Playbook playbook = syntax::parse(sources, file, out.diagnostics);
  const sema::SemanticModel model = sema::analyze(prelude, playbook, out.diagnostics);
  out.silenced = diag::apply_warning_policy(warnings, sources, file, out.diagnostics);
  if (!out.diagnostics.has_errors()) {
    out.playbook = lower::lower(model, sources.file(file).path);
  }
  out.diagnostics.sort_by_position();
  return out;
}

CompileOutput compile_text(diag::SourceManager& sources, std::string path, std::string text,
                           const diag::WarningPolicy& warnings) {
  const diag::FileId file = sources.add(std::move(path), std::move(text));
  return compile(sources, file, warnings);
}

}  // namespace huddle::compiler
