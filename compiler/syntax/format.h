// `huddle fmt`: one canonical layout of a playbook (docs/language.md, "Layout"). It rewrites only
// the spaces, line breaks and indentation between the scanner's tokens, comments included, so
// the tokens and their order, and hence the IR, never change.
#pragma once

#include <optional>
#include <string>

#include "compiler/diag/diagnostic.h"

namespace huddle::syntax {

// The canonical layout of `file`. A file with a syntax error is not formatted: its errors go to
// `diagnostics` and the result is nullopt. Formatting the result again gives the result.
std::optional<std::string> format(const diag::SourceManager& sources, diag::FileId file,
                                  diag::Diagnostics& diagnostics);

}  // namespace huddle::syntax
