// The JSON emitter: diagnostics in rustc's shape (code, level, message, spans with lines and
// columns, children). `huddle check --format=json` prints it and the viewer's editor reads it.
#pragma once

#include <string>
#include <vector>

#include "compiler/diag/diagnostic.h"

namespace huddle::diag {

// {"version":1,"files":[…],"diagnostics":[…],"errors":N,"warnings":N} — see docs/language.md.
std::string render_json(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                        const std::vector<FileId>& files);

}  // namespace huddle::diag
