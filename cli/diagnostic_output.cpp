#include "cli/diagnostic_output.h"

#include <cstdio>

#include "compiler/diag/diagnostic_json.h"

namespace huddle::cli {

std::optional<OutputFormat> parse_format(std::string_view name) {
  if (name == "text") return OutputFormat::Text;
  if (name == "json") return OutputFormat::Json;
  return std::nullopt;
}

bool print_diagnostics(const std::vector<diag::Diagnostic>& diagnostics,
                       const diag::SourceManager& sources, const std::vector<diag::FileId>& files,
                       OutputFormat format, std::FILE* json_out, const diag::WarningPolicy& policy,
                       const std::vector<diag::SilencedWarning>& silenced) {
  std::size_t errors = 0;
  std::size_t warnings = 0;
  for (const diag::Diagnostic& d : diagnostics) {
    errors += d.severity == diag::Severity::Error;
    warnings += d.severity == diag::Severity::Warning;
  }
  if (format == OutputFormat::Json) {
    const std::string json = diag::render_json(diagnostics, sources, files, policy, silenced);
    std::fwrite(json.data(), 1, json.size(), json_out);
    return errors > 0;
  }
  for (const diag::Diagnostic& d : diagnostics) {
    const std::string text = diag::render_console(d, sources);
    std::fwrite(text.data(), 1, text.size(), stderr);
  }
  if (errors + warnings + silenced.size() > 0) {
    std::fprintf(stderr, "%zu error%s and %zu warning%s", errors, errors == 1 ? "" : "s", warnings,
                 warnings == 1 ? "" : "s");
    if (!silenced.empty()) {
      std::fprintf(stderr, " (%zu more silenced)", silenced.size());
    }
    std::fputc('\n', stderr);
  }
  return errors > 0;
}

}  // namespace huddle::cli
