#include "experiment/outputs.h"

#include <filesystem>
#include <system_error>

#include "compiler/diag/source.h"
#include "experiment/report.h"
#include "experiment/summary.h"

namespace huddle::experiment {

std::string write_outputs(const std::string& dir, const ExperimentInfo& info,
                          const std::vector<TrialResult>& trials) {
  namespace fs = std::filesystem;
  const ExperimentSummary summary = summarise(info, trials);
  std::string error;
  auto write = [&](const fs::path& path, const std::string& text) {
    if (!error.empty()) return;
    std::string why;
    if (!diag::write_file_atomically(path.string(), text, why)) {
      error = "cannot write " + path.string() + ": " + why;
    }
  };
  const fs::path folder(dir);
  write(folder / kTableFile, table_text(summary));
  write(folder / kResultsJsonFile, results_json(summary));
  write(folder / kResultsCsvFile, csv_text(summary));
  write(folder / kReportFile, html_report(summary));
  std::error_code ec;
  fs::create_directories(folder / kPlotsFolder, ec);
  if (ec) return "cannot create " + (folder / kPlotsFolder).string() + ": " + ec.message();
  for (const Plot& plot : plots(summary))
    write(folder / kPlotsFolder / (plot.id + ".svg"), plot.svg);
  return error;
}

}  // namespace huddle::experiment
