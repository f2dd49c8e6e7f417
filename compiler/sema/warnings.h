// The warnings (PB5xx): what compiles but cannot work as the coach meant it.
#pragma once

#include "compiler/diag/diagnostic.h"
#include "compiler/sema/semantic_model.h"

namespace huddle::sema {

// PB501 a play that can never be selected (Fig. 3 moves only to a strictly greater weight),
// PB502 an APPLICABLE line that can never hold (compiler/sema/conditions.h),
// PB503 a comparison on a continuous feature with neither HYSTERESIS nor HOLD,
// PB504 a play the FORBID lines leave with no way out,
// PB505 a HYSTERESIS that bands no comparison.
// Runs after every check: it reads the types, the settings and the predicate order.
void report_warnings(const SemanticModel& model, diag::Diagnostics& diagnostics);

}  // namespace huddle::sema
