// How the commands print diagnostics: console text on stderr or one JSON document on stdout.
#pragma once

#include <cstdio>
#include <optional>
#include <string_view>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/diag/warning_policy.h"

namespace huddle::cli {

enum class OutputFormat { Text, Json };

std::optional<OutputFormat> parse_format(std::string_view name);

// Prints `diagnostics` of `files`: as text on stderr, or as one JSON document on `json_out`,
// with what the warning policy silenced (counted in the text, listed in the JSON). Returns
// whether any is an error.
bool print_diagnostics(const std::vector<diag::Diagnostic>& diagnostics,
                       const diag::SourceManager& sources, const std::vector<diag::FileId>& files,
                       OutputFormat format, std::FILE* json_out,
                       const diag::WarningPolicy& policy = {},
                       const std::vector<diag::SilencedWarning>& silenced = {});

}  // namespace huddle::cli
