// Where each resolved name is used: the semantic model's cross-reference, for go to definition,
// find references and rename. Computed from what the checks resolved (the expression types'
// predicate and feature nodes) and from the scope's own lookups, so it can never disagree with
// the diagnostics about what a name means.
#pragma once

#include <vector>

#include "compiler/sema/semantic_model.h"

namespace huddle::sema {

// Every use of a name that resolves in `model`, both files, ordered by position. An unknown
// name (already reported) is not a reference.
std::vector<Reference> collect_references(const SemanticModel& model);

}  // namespace huddle::sema
