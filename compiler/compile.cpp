#include "compiler/compile.h"

#include <utility>

#include "compiler/lower/lower.h"
#include "compiler/prelude.h"
#include "compiler/sema/analyze.h"
#include "compiler/syntax/parse.h"

namespace huddle::compiler {

namespace {

// The phases before lowering, which `compile` and `analyze_text` share: the prelude is added to
// `sources`, then both files are parsed and analysed together.
diag::FileId front_end(diag::SourceManager& sources, diag::FileId file, ast::Playbook& prelude,
                       ast::Playbook& playbook, sema::SemanticModel& model,
                       diag::Diagnostics& diagnostics) {
  const diag::FileId prelude_file =
      sources.add(std::string(kPreludePath), std::string(prelude_text()));
  prelude = syntax::parse(sources, prelude_file, diagnostics);
  playbook = syntax::parse(sources, file, diagnostics);
  model = sema::analyze(prelude, playbook, diagnostics);
  return prelude_file;
}

}  // namespace

CompileOutput compile(diag::SourceManager& sources, diag::FileId file) {
  CompileOutput out;
  ast::Playbook prelude;
  ast::Playbook playbook;
  sema::SemanticModel model;
  front_end(sources, file, prelude, playbook, model, out.diagnostics);
  if (!out.diagnostics.has_errors()) {
    out.playbook = lower::lower(model, sources.file(file).path);
  }
  out.diagnostics.sort_by_position();
  return out;
}

CompileOutput compile_text(diag::SourceManager& sources, std::string path, std::string text) {
  const diag::FileId file = sources.add(std::move(path), std::move(text));
  return compile(sources, file);
}

std::unique_ptr<const Analysis> analyze_text(std::string path, std::string text) {
  auto out = std::make_unique<Analysis>();
  out->file = out->sources.add(std::move(path), std::move(text));
  out->prelude_file = front_end(out->sources, out->file, out->prelude, out->playbook, out->model,
                                out->diagnostics);
  out->diagnostics.sort_by_position();
  return out;
}

}  // namespace huddle::compiler
