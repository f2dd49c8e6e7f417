// Warnings under the user's control, as compilers have them (docs/language.md, "Warnings"):
//   -Wno-PB503               that warning is not reported in this compilation
//   # huddle: allow PB503    on the line before, that one occurrence is not reported
//   -Werror                  every warning still reported is an error (so there is no IR)
// The policy is applied once, by the driver (compiler/compile.cpp), after every phase has
// reported: the phases never know it. What it silenced is kept, so that the JSON output can say.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/diag/diagnostic.h"

namespace huddle::diag {

struct WarningPolicy {
  std::vector<std::string> disabled;  // codes, each a warning's (checked by add_warning_flag)
  bool as_errors = false;
};

// Whether `argument` is a warning flag (`-Werror`, `-Wno-…`), well-formed or not.
bool is_warning_flag(std::string_view argument);

// Reads one warning flag into `policy`; on a bad one (not a warning's code), says why.
std::optional<std::string> add_warning_flag(std::string_view argument, WarningPolicy& policy);

// A warning that was not reported, and what silenced it.
struct SilencedWarning {
  enum class By { Flag, Comment };
  Diagnostic warning;
  By by = By::Flag;
};

// Applies `policy` to `diagnostics`, and the allow comments of `file` to the warnings in it.
// An allow comment that names no warning's code is reported (PB506). Returns what was silenced.
std::vector<SilencedWarning> apply_warning_policy(const WarningPolicy& policy,
                                                  const SourceManager& sources, FileId file,
                                                  Diagnostics& diagnostics);

std::string_view silenced_by_name(SilencedWarning::By by);  // "flag", "comment"

}  // namespace huddle::diag
