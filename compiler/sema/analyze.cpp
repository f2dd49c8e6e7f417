#include "compiler/sema/analyze.h"

#include "compiler/sema/checks.h"
#include "compiler/sema/dependencies.h"
#include "compiler/sema/references.h"
#include "compiler/sema/scope.h"
#include "compiler/sema/warnings.h"

namespace huddle::sema {

// playbook : declaration* EOF  (both files, as one compilation)
SemanticModel analyze(const ast::Playbook& prelude, const ast::Playbook& playbook,
                      diag::Diagnostics& diagnostics) {
  SemanticModel model;
  model.prelude = &prelude;
  model.playbook = &playbook;
  const bool parsed = !diagnostics.has_errors();
  model.scope = collect_declarations(prelude, playbook, parsed, diagnostics);
  check_settings(model, diagnostics);  // first: plays need the team size
  check_predicates(model, diagnostics);
  order_predicates(model, diagnostics);
  check_roles(model, diagnostics);
  check_plays(model, diagnostics);
  check_adaptation(model, diagnostics);
  report_warnings(model, diagnostics);
  model.references = collect_references(model);
  return model;
}

}  // namespace huddle::sema
