#include "compiler/compile.h"

#include <utility>

#include "compiler/lower/lower.h"
#include "compiler/prelude.h"
#include "compiler/sema/analyze.h"
#include "compiler/syntax/parse.h"

namespace huddle::compiler {

namespace {

// The phases before lowering, which `compile` and `analyze_text` share: the prelude is added to
// `sources`, both files are parsed and analysed together, then the warning policy is applied.
diag::FileId front_end(diag::SourceManager& sources, diag::FileId file, ast::Playbook& prelude,
                       ast::Playbook& playbook, sema::SemanticModel& model,
                       diag::Diagnostics& diagnostics, const diag::WarningPolicy& warnings,
                       std::vector<diag::SilencedWarning>& silenced) {
  const diag::FileId prelude_file =
      sources.add(std::string(kPreludePath), std::string(prelude_text()));
  prelude = syntax::parse(sources, prelude_file, diagnostics);
  playbook = syntax::parse(sources, file, diagnostics);
  model = sema::analyze(prelude, playbook, diagnostics);
  silenced = diag::apply_warning_policy(warnings, sources, file, diagnostics);
  return prelude_file;
}

}  // namespace

CompileOutput compile(diag::SourceManager& sources, diag::FileId file,
                      const diag::WarningPolicy& warnings) {
  CompileOutput out;
  ast::Playbook prelude;
  ast::Playbook playbook;
  sema::SemanticModel model;
  front_end(sources, file, prelude, playbook, model, out.diagnostics, warnings, out.silenced);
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

FileCompileOutput compile_file(diag::SourceManager& sources, const std::string& path,
                               const diag::WarningPolicy& warnings) {
  FileCompileOutput out;
  std::string error;
  std::optional<std::string> text = diag::read_file(path, error);
  if (!text) {
    out.read_error = "cannot read " + path + ": " + error;
    return out;
  }
  out.file = sources.add(path, std::move(*text));
  out.output = compile(sources, out.file, warnings);
  return out;
}

std::unique_ptr<const Analysis> analyze_text(std::string path, std::string text,
                                             const diag::WarningPolicy& warnings) {
  auto out = std::make_unique<Analysis>();
  out->file = out->sources.add(std::move(path), std::move(text));
  out->prelude_file = front_end(out->sources, out->file, out->prelude, out->playbook, out->model,
                                out->diagnostics, warnings, out->silenced);
  out->diagnostics.sort_by_position();
  return out;
}

}  // namespace huddle::compiler
