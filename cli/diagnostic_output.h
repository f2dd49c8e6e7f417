// How the commands print diagnostics: console text on stderr or one JSON document on stdout.
#pragma once

#include <cstdio>
#include <optional>
#include <string_view>
#include <vector>

#include "compiler/diag/diagnostic.h"

namespace huddle::cli {

enum class OutputFormat { Text, Json };

std::optional<OutputFormat> parse_format(std::string_view name);

// Prints `diagnostics` of `files`: as text on stderr, or as one JSON document on `json_out`.
// Returns whether any is an error.
bool print_diagnostics(const std::vector<diag::Diagnostic>& diagnostics,
                       const diag::SourceManager& sources, const std::vector<diag::FileId>& files,
                       OutputFormat format, std::FILE* json_out);

}  // namespace huddle::cli
