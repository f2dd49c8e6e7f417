// The semantic phase: from the ASTs of the prelude and the playbook to a SemanticModel, every
// rule of docs/language.md checked. Never throws on a user's error and never stops at the
// first: each is reported and the rest is still checked, with cascades silenced.
#pragma once

#include "compiler/diag/diagnostic.h"
#include "compiler/sema/semantic_model.h"
#include "compiler/syntax/ast.h"

namespace huddle::sema {

// Both ASTs must outlive the model, which points into them. `diagnostics` may already hold the
// parser's: a file that failed to parse is not also told that it declares no play.
SemanticModel analyze(const ast::Playbook& prelude, const ast::Playbook& playbook,
                      diag::Diagnostics& diagnostics);

}  // namespace huddle::sema
