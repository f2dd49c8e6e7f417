// Declarations: the prelude's and the playbook's plays, predicates and roles gathered into one
// scope per namespace, with the playbook's replacing the prelude's of the same name.
#pragma once

#include <string_view>

#include "compiler/diag/diagnostic.h"
#include "compiler/sema/semantic_model.h"
#include "compiler/syntax/ast.h"

namespace huddle::sema {

// Builds the scope of one compilation. Reports a name declared twice in one file (PB207 with a
// PB901 note at the first), a predicate named like a built-in (PB213) and, unless
// `report_no_plays` is false (the file already failed to parse), a playbook without plays
// (PB210). The prelude's plays and settings, if it had any, are not part of the scope.
Scope collect_declarations(const ast::Playbook& prelude, const ast::Playbook& playbook,
                           bool report_no_plays, diag::Diagnostics& diagnostics);

// True for every name an expression gives a meaning of its own: features (`half`, `ball`),
// possession constants (`ours`), functions (`distance`) and objects with members (`field`).
bool is_builtin_name(std::string_view name);

}  // namespace huddle::sema
