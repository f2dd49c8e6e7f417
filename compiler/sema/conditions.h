// PB502: APPLICABLE lines that can never hold. A line is a conjunction of predicates; each
// predicate is inlined into the atoms it guarantees (a bound on a number feature or on the
// difference of two, a set of possession values, the held value of another predicate), and
// the atoms of the whole line are intersected. An empty intersection is a line no world state
// satisfies, so its play can never be selected through it. docs/language.md states the rules.
#pragma once

#include "compiler/diag/diagnostic.h"
#include "compiler/sema/semantic_model.h"

namespace huddle::sema {

// Reports PB502 (with PB906 notes at the predicates involved) for every contradictory
// APPLICABLE line of the playbook's plays. Needs the types and the predicate order.
//
// Sound but incomplete: a warning means the line truly cannot hold; what the analysis cannot
// see through (`or`, arithmetic other than a difference of two features, functions, predicates
// with HOLD, whose held value may lag) is left out, never guessed. HYSTERESIS widens each
// banded comparison by half its band, since the held result may lag by that much.
void check_conditions(const SemanticModel& model, diag::Diagnostics& diagnostics);

}  // namespace huddle::sema
