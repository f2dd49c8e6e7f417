// What people read of an experiment, each made from its summary (summary.h) by a pure function
// that returns text, the same bytes for the same summary: a table for the terminal, CSV, the
// results file's JSON (results_json.cpp, docs/experiments.md "Results"), SVG plots and one
// self-contained HTML report with all of them.
//
// Which plots an experiment gets follows from its measures and sweep (plots()), so that an
// experiment file needs no plot section: every Scalar measure gets bars of its mean per
// configuration with the interval as error bars, or, when the experiment sweeps two or more
// axes, heat maps over the first two (one per value of the configurations' other parameters);
// every Samples measure its histograms, one per configuration on shared bins; every Breakdown
// measure its shares, a stacked bar per configuration.
#pragma once

#include <string>
#include <vector>

#include "experiment/summary.h"

namespace huddle::experiment {

struct Plot {
  std::string id;     // unique in the experiment, usable as a file name and an HTML id
  std::string title;  // one line
  std::string svg;    // a standalone SVG document
};

std::vector<Plot> plots(const ExperimentSummary& summary);

// For the terminal: the experiment's line, then per measure its figures per configuration and
// the tests between every pair, then how the trials ended. Plain ASCII, columns aligned.
std::string table_text(const ExperimentSummary& summary);

// One row per configuration and measure (and name, for a Breakdown), after a header row:
// measure,kind,unit,configuration,name,n,missing,mean,stddev,ci_low,ci_high,min,max,total,share
// Cells that do not apply to the row's kind, or have no value (n = 0; stddev and interval for
// n < 2), are empty.
std::string csv_text(const ExperimentSummary& summary);

// The results file: the whole summary and plots(summary), as docs/experiments.md describes.
std::string results_json(const ExperimentSummary& summary);

// One HTML file that opens from disk: inline style, the tables, the tests and every plot inline.
std::string html_report(const ExperimentSummary& summary);

}  // namespace huddle::experiment
