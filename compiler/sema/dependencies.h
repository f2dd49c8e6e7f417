// The predicates' dependency graph: which predicate reads which, the order the IR lists them in
// (each after those it reads) and the cycles, which no order can satisfy.
#pragma once

#include "compiler/diag/diagnostic.h"
#include "compiler/sema/semantic_model.h"

namespace huddle::sema {

// Fills model.predicate_order from each PredicateInfo::depends_on and marks the members of
// every cycle (PredicateInfo::in_cycle), reporting each cycle once (PB212) at the member
// declared first in the playbook (or, for a cycle inside the prelude, in the prelude).
// Linear in predicates plus references, and without recursion.
void order_predicates(SemanticModel& model, diag::Diagnostics& diagnostics);

}  // namespace huddle::sema
