// The JSON emitter: diagnostics in rustc's shape (code, level, message, spans with lines and
// columns, children). `huddle check --format=json` prints it and the viewer's editor reads it.
#pragma once

#include <string>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/diag/warning_policy.h"

namespace huddle::diag {

// {"version":1,"files":[…],"diagnostics":[…],"errors":N,"warnings":N,"warning_policy":{…},
// "silenced":[…]} — see docs/language.md. `policy` and `silenced` are what the driver applied
// (warning_policy.h).
std::string render_json(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                        const std::vector<FileId>& files, const WarningPolicy& policy = {},
                        const std::vector<SilencedWarning>& silenced = {});

}  // namespace huddle::diag
