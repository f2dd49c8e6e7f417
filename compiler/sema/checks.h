// The rules on declarations (docs/language.md): playbook-level settings, FIXED and FORBID,
// predicates' options, roles' clauses and plays' directives. Each check reports what is wrong
// and records in the model what is right, so that later checks and lowering read the model.
#pragma once

#include "compiler/diag/diagnostic.h"
#include "compiler/sema/semantic_model.h"

namespace huddle::sema {

// TEAM, COMM_TIMEOUT, COORDINATION, LEADER, SELECTION, ADAPT, OUTCOME, DEFAULT, FIXED and
// FORBID: fills model.settings.
// Needs model.scope; runs before the plays are checked (they need the team size).
void check_settings(SemanticModel& model, diag::Diagnostics& diagnostics);

// Every predicate in scope and every repeated one of the playbook: its expression (types,
// names) and its HYSTERESIS and HOLD. Fills model.predicates, including depends_on.
void check_predicates(SemanticModel& model, diag::Diagnostics& diagnostics);

// Every role in scope and every repeated one: BEHAVIOR, REGION, UTILITY. Fills model.roles.
void check_roles(SemanticModel& model, diag::Diagnostics& diagnostics);

// Every play: WEIGHT, DURATION, APPLICABLE, ROLES, ORDER. Fills model.plays.
void check_plays(SemanticModel& model, diag::Diagnostics& diagnostics);

// ADAPT against the plays: how many there are, and every WEIGHT within the BOUNDS.
// Runs after check_plays.
void check_adaptation(const SemanticModel& model, diag::Diagnostics& diagnostics);

}  // namespace huddle::sema
