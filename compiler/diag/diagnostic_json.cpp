#include "compiler/diag/diagnostic_json.h"

#include <nlohmann/json.hpp>

namespace huddle::diag {
namespace {

using Json = nlohmann::ordered_json;

Json span_json(const SourceRange& range, const SourceManager& sources) {
  // clang-format off
  return Json{{"file", sources.file(range.file).path},
              {"line_start", range.line},
              {"column_start", range.column},
              {"line_end", range.end_line},
              {"column_end", range.end_column},
              {"is_primary", true}};
  // clang-format on
}

Json diagnostic_json(const Diagnostic& d, const SourceManager& sources) {
  Json spans = Json::array();
  if (d.range.valid()) spans.push_back(span_json(d.range, sources));
  Json children = Json::array();
  for (const Diagnostic& note : d.notes) children.push_back(diagnostic_json(note, sources));
  Json out{{"code", d.code},
           {"level", severity_name(d.severity)},
           {"message", d.message},
           {"spans", std::move(spans)},
           {"children", std::move(children)}};
  if (d.promoted) out["promoted_from"] = "warning";
  return out;
}

}  // namespace

std::string render_json(const std::vector<Diagnostic>& diagnostics, const SourceManager& sources,
                        const std::vector<FileId>& files, const WarningPolicy& policy,
                        const std::vector<SilencedWarning>& silenced) {
  Json out;
  out["version"] = 1;
  Json file_list = Json::array();
  for (FileId id : files) file_list.push_back(sources.file(id).path);
  out["files"] = std::move(file_list);
  Json list = Json::array();
  std::size_t errors = 0;
  std::size_t warnings = 0;
  for (const Diagnostic& d : diagnostics) {
    errors += d.severity == Severity::Error;
    warnings += d.severity == Severity::Warning;
    list.push_back(diagnostic_json(d, sources));
  }
  out["diagnostics"] = std::move(list);
  out["errors"] = errors;
  out["warnings"] = warnings;
  out["warning_policy"] =
      Json{{"disabled", policy.disabled}, {"warnings_as_errors", policy.as_errors}};
  Json quiet = Json::array();
  for (const SilencedWarning& s : silenced) {
    Json entry = diagnostic_json(s.warning, sources);
    entry["silenced_by"] = silenced_by_name(s.by);
    quiet.push_back(std::move(entry));
  }
  out["silenced"] = std::move(quiet);
  // Paths and messages may hold bytes that are not UTF-8 (a file name, a quoted character):
  // replace them rather than throw.
  return out.dump(2, ' ', false, Json::error_handler_t::replace) + '\n';
}

}  // namespace huddle::diag
