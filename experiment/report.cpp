// The summary's tables for the terminal and the HTML report, its CSV, and the HTML report
// itself (report.h). The tables are made once, as rows of cells, and written twice: aligned
// text and HTML.
#include "experiment/report.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "experiment/report_format.h"

namespace huddle::experiment {

namespace {

using report_format::escape;
using report_format::fixed;
using report_format::has_mean;
using report_format::has_spread;
using report_format::p_value;
using report_format::percent;
using report_format::readable;
using report_format::significant;

// The pairs a table lists in full: every pair of ten configurations. A sweep has far more, and
// the results file (and the CSV's figures) hold them all.
constexpr std::size_t kMaxListedPairs = 45;

// A caption, a header row and rows of cells; the first column is text, the others figures,
// right-aligned; a note below it.
struct Table {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string note;
};

std::string unit_and_kind(const MeasureInfo& info) {
  std::string text = info.name + " (";
  if (!info.unit.empty()) text += info.unit + ", ";
  return text + measure_kind_name(info.kind) + ")";
}

// "fastest" and "slowest" for a time a trial takes, as the papers' figures say it.
bool is_trial_time(const MeasureInfo& info) {
  return info.kind == MeasureKind::Scalar && info.unit == "s";
}

std::string interval_cell(const MeasureStats& stats) {
  if (!has_spread(stats)) return "-";
  return "[" + readable(stats.interval.low) + ", " + readable(stats.interval.high) + "]";
}

Table figures_table(const ExperimentSummary& summary, const MeasureSummary& measure) {
  const bool samples = measure.info.kind == MeasureKind::Samples;
  const bool trial_time = is_trial_time(measure.info);
  Table table;
  table.caption = unit_and_kind(measure.info);
  if (!measure.info.description.empty()) table.caption += ": " + measure.info.description;
  table.header = {"configuration",
                  samples ? "samples" : "n",
                  samples ? "trials without" : "missing",
                  "mean",
                  percent(summary.info.confidence) + " interval",
                  "stddev",
                  trial_time ? "fastest" : "min",
                  trial_time ? "slowest" : "max"};
  for (const ConfigurationMeasure& row : measure.configurations) {
    const MeasureStats& s = row.stats;
    const auto figure = [&](bool defined, double value) {
      return defined ? readable(value) : std::string("-");
    };
    table.rows.push_back({row.configuration, std::to_string(s.description.n),
                          std::to_string(s.missing), figure(has_mean(s), s.description.mean),
                          interval_cell(s), figure(has_spread(s), s.description.stddev),
                          figure(has_mean(s), s.description.min),
                          figure(has_mean(s), s.description.max)});
  }
  return table;
}

std::string statistic_cell(const TTest& test) {
  switch (test.status) {
    case TestStatus::Ok:
      return fixed(test.t, 3);
    case TestStatus::TooFew:
      return "too few";
    case TestStatus::NoVariance:
      return "constant";
  }
  return "-";
}

std::string df_cell(const TTest& test, int decimals) {
  return test.status == TestStatus::TooFew ? "-" : fixed(test.df, decimals);
}

Table tests_table(const MeasureSummary& measure) {
  Table table;
  table.caption = measure.info.name + ": two-tailed t-tests between configurations";
  table.header = {"pair", "Student t", "df", "p", "Welch t", "df", "p"};
  for (std::size_t i = 0; i < measure.tests.size() && i < kMaxListedPairs; ++i) {
    const PairwiseTest& test = measure.tests[i];
    table.rows.push_back({test.first + " vs " + test.second, statistic_cell(test.student),
                          df_cell(test.student, 0), p_value(test.student.p),
                          statistic_cell(test.welch), df_cell(test.welch, 1),
                          p_value(test.welch.p)});
  }
  if (measure.tests.size() > kMaxListedPairs) {
    table.note = "the first " + std::to_string(kMaxListedPairs) + " of " +
                 std::to_string(measure.tests.size()) + " pairs; results.json has them all";
  }
  return table;
}

Table breakdown_table(const MeasureSummary& measure) {
  Table table;
  table.caption = unit_and_kind(measure.info) + ", share of the total";
  if (!measure.info.description.empty()) table.caption += ": " + measure.info.description;
  table.header = {"configuration", "total"};
  if (!measure.configurations.empty()) {
    for (const BreakdownShare& share : measure.configurations.front().breakdown) {
      table.header.push_back(share.name);
    }
  }
  for (const ConfigurationMeasure& row : measure.configurations) {
    std::vector<std::string> cells{row.configuration, readable(row.breakdown_total)};
    for (const BreakdownShare& share : row.breakdown) cells.push_back(percent(share.share));
    table.rows.push_back(std::move(cells));
  }
  return table;
}

Table endings_table(const ExperimentSummary& summary) {
  Table table;
  table.caption = "endings: how the trials ended";
  table.header = {"configuration", "trials"};
  if (!summary.endings.empty()) {
    for (const EndingCount& ending : summary.endings.front().endings) {
      table.header.push_back(ending.ending);
    }
  }
  for (const ConfigurationEndings& row : summary.endings) {
    std::vector<std::string> cells{row.configuration, std::to_string(row.trials)};
    for (const EndingCount& ending : row.endings) cells.push_back(std::to_string(ending.count));
    table.rows.push_back(std::move(cells));
  }
  return table;
}

// Every table of the summary, in the order the outputs show them.
std::vector<Table> tables(const ExperimentSummary& summary) {
  std::vector<Table> all;
  for (const MeasureSummary& measure : summary.measures) {
    if (measure.info.kind == MeasureKind::Breakdown) {
      all.push_back(breakdown_table(measure));
      continue;
    }
    all.push_back(figures_table(summary, measure));
    if (!measure.tests.empty()) all.push_back(tests_table(measure));
  }
  all.push_back(endings_table(summary));
  return all;
}

std::string headline(const ExperimentSummary& summary) {
  const ExperimentInfo& info = summary.info;
  std::string line = info.title.empty() ? info.name : info.title + " (" + info.name + ")";
  return line + ": " + std::to_string(info.configurations.size()) + " configurations, " +
         std::to_string(info.trials) + (info.trials == 1 ? " trial" : " trials") + " each, seed " +
         std::to_string(info.seed) + ", intervals at " + percent(info.confidence);
}

void write_text(const Table& table, std::string& out) {
  std::vector<std::size_t> widths(table.header.size(), 0);
  const auto measure = [&](const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size() && i < widths.size(); ++i) {
      widths[i] = std::max(widths[i], cells[i].size());
    }
  };
  measure(table.header);
  for (const auto& row : table.rows) measure(row);
  const auto line = [&](const std::vector<std::string>& cells) {
    std::string text = " ";
    for (std::size_t i = 0; i < cells.size() && i < widths.size(); ++i) {
      const std::string padding(widths[i] - cells[i].size(), ' ');
      text += ' ';
      text += i == 0 ? cells[i] + padding : padding + cells[i];
      if (i + 1 < cells.size()) text += ' ';
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out += text + '\n';
  };
  out += table.caption + '\n';
  line(table.header);
  for (const auto& row : table.rows) line(row);
  if (!table.note.empty()) out += "  (" + table.note + ")\n";
}

void write_html(const Table& table, std::string& out) {
  out += "<table>\n<caption>" + escape(table.caption) + "</caption>\n<tr>";
  for (const std::string& cell : table.header) out += "<th>" + escape(cell) + "</th>";
  out += "</tr>\n";
  for (const auto& row : table.rows) {
    out += "<tr>";
    for (std::size_t i = 0; i < row.size(); ++i) {
      out +=
          (i == 0 ? "<th scope=\"row\">" : "<td>") + escape(row[i]) + (i == 0 ? "</th>" : "</td>");
    }
    out += "</tr>\n";
  }
  out += "</table>\n";
  if (!table.note.empty()) out += "<p class=\"note\">" + escape(table.note) + "</p>\n";
}

// A CSV cell: quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

void csv_row(const std::vector<std::string>& cells, std::string& out) {
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) out += ',';
    out += csv_cell(cells[i]);
  }
  out += '\n';
}

constexpr const char* kHtmlStyle = R"(body{font-family:system-ui,sans-serif;margin:2em auto;
max-width:70em;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:2em}
table{border-collapse:collapse;margin:1em 0;font-variant-numeric:tabular-nums}
caption{text-align:left;font-weight:bold;padding:.3em 0}
th,td{border-bottom:1px solid #ddd;padding:.25em .7em;text-align:right}
th[scope=row],tr:first-child th:first-child{text-align:left}
.note{color:#666;font-size:.9em}figure{margin:1.5em 0}
svg{max-width:100%;height:auto})";

}  // namespace

std::string table_text(const ExperimentSummary& summary) {
  std::string out = headline(summary) + "\n";
  for (const Table& table : tables(summary)) {
    out += '\n';
    write_text(table, out);
  }
  return out;
}

std::string csv_text(const ExperimentSummary& summary) {
  std::string out;
  csv_row({"measure", "kind", "unit", "configuration", "name", "n", "missing", "mean", "stddev",
           "ci_low", "ci_high", "min", "max", "total", "share"},
          out);
  for (const MeasureSummary& measure : summary.measures) {
    const std::vector<std::string> about{measure.info.name, measure_kind_name(measure.info.kind),
                                         measure.info.unit};
    for (const ConfigurationMeasure& row : measure.configurations) {
      std::vector<std::string> cells = about;
      cells.push_back(row.configuration);
      const MeasureStats& s = row.stats;
      if (measure.info.kind == MeasureKind::Breakdown) {
        for (const BreakdownShare& share : row.breakdown) {
          std::vector<std::string> named = cells;
          named.insert(named.end(), {share.name, "", std::to_string(s.missing), "", "", "", "", "",
                                     "", significant(share.total), significant(share.share)});
          csv_row(named, out);
        }
        continue;
      }
      const auto figure = [](bool defined, double value) {
        return defined ? significant(value) : std::string();
      };
      cells.insert(
          cells.end(),
          {"", std::to_string(s.description.n), std::to_string(s.missing),
           figure(has_mean(s), s.description.mean), figure(has_spread(s), s.description.stddev),
           figure(has_spread(s), s.interval.low), figure(has_spread(s), s.interval.high),
           figure(has_mean(s), s.description.min), figure(has_mean(s), s.description.max), "", ""});
      csv_row(cells, out);
    }
  }
  return out;
}

std::string html_report(const ExperimentSummary& summary) {
  const ExperimentInfo& info = summary.info;
  const std::string title = info.title.empty() ? info.name : info.title;
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n";
  out += "<title>" + escape(title) + "</title>\n<style>\n" + kHtmlStyle + "\n</style>\n";
  out += "</head>\n<body>\n<h1>" + escape(title) + "</h1>\n";
  out += "<p>" + escape(headline(summary)) + "</p>\n";
  if (!info.configurations.empty()) {
    out += "<h2>Configurations</h2>\n<ul>\n";
    for (const ConfigurationInfo& configuration : info.configurations) {
      out += "<li><b>" + escape(configuration.name) + "</b>";
      for (std::size_t i = 0; i < configuration.parameters.size(); ++i) {
        const Parameter& parameter = configuration.parameters[i];
        out += (i == 0 ? ": " : ", ") + escape(parameter.name) + " = " + escape(parameter.value);
      }
      out += "</li>\n";
    }
    out += "</ul>\n";
  }
  out += "<h2>Figures and tests</h2>\n";
  for (const Table& table : tables(summary)) write_html(table, out);
  out += "<h2>Plots</h2>\n";
  for (const Plot& plot : plots(summary)) {
    // The SVG inline: its own document minus the XML declaration.
    std::string svg = plot.svg;
    if (svg.starts_with("<?xml")) svg.erase(0, svg.find('\n') + 1);
    // Its title is drawn in it: the figure needs no caption.
    out += "<figure id=\"" + escape(plot.id) + "\">\n" + svg + "</figure>\n";
  }
  out += "</body>\n</html>\n";
  return out;
}

}  // namespace huddle::experiment
