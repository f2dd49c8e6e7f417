// The outputs people read of a summary: the SVG plots parse as XML and show their figures, the
// CSV has a row per configuration and measure, the table reads like the papers' figures, the
// JSON holds the summary and its plots, the HTML stands alone, and shuffled trials change none
// of them by a byte.
#include "experiment/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "tests/experiment/sample_trials.h"

namespace huddle::experiment {
namespace {

using testing::ball_advancement;
using testing::ball_advancement_trials;
using testing::network_sweep;
using testing::network_sweep_trials;

// What is wrong with `text` as XML, or "" if it is well-formed: every element closed in order,
// one root, attributes quoted, no bare '<' or '&' in text or attribute values. Declarations,
// comments and the DOCTYPE are skipped. Enough to catch unbalanced or unescaped output.
std::string xml_problem(std::string_view text) {
  std::vector<std::string> open;
  int roots = 0;
  const auto entity_ok = [&](std::size_t at) {
    const std::size_t end = text.find(';', at);
    if (end == std::string_view::npos) return false;
    const std::string_view name = text.substr(at + 1, end - at - 1);
    if (name == "amp" || name == "lt" || name == "gt" || name == "quot" || name == "apos") {
      return true;
    }
    return name.size() > 1 && name[0] == '#' &&
           std::all_of(name.begin() + 1, name.end(), [](char c) { return std::isdigit(c); });
  };
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '&') {
      if (!entity_ok(i)) return "bad entity at " + std::to_string(i);
      ++i;
      continue;
    }
    if (c != '<') {
      ++i;
      continue;
    }
    const std::string_view rest = text.substr(i);
    const auto skip_to = [&](std::string_view end) {
      const std::size_t found = text.find(end, i);
      i = found == std::string_view::npos ? text.size() + 1 : found + end.size();
    };
    if (rest.starts_with("<?")) {
      skip_to("?>");
    } else if (rest.starts_with("<!--")) {
      skip_to("-->");
    } else if (rest.starts_with("<!")) {
      skip_to(">");
    } else if (rest.starts_with("</")) {
      const std::size_t end = text.find('>', i);
      if (end == std::string_view::npos) return "unterminated end tag";
      const std::string name(text.substr(i + 2, end - i - 2));
      if (open.empty() || open.back() != name) return "unexpected </" + name + ">";
      open.pop_back();
      i = end + 1;
    } else {
      std::size_t j = i + 1;
      while (j < text.size() && (std::isalnum(text[j]) || text[j] == '-' || text[j] == ':')) ++j;
      const std::string name(text.substr(i + 1, j - i - 1));
      if (name.empty()) return "bare '<' at " + std::to_string(i);
      bool closed = false;
      while (true) {
        while (j < text.size() && std::isspace(text[j])) ++j;
        if (j >= text.size()) return "unterminated <" + name;
        if (text.substr(j, 2) == "/>") {
          closed = true;
          j += 2;
          break;
        }
        if (text[j] == '>') {
          ++j;
          break;
        }
        const std::size_t equals = text.find('=', j);
        if (equals == std::string_view::npos || equals + 1 >= text.size()) return "bad attribute";
        const char quote = text[equals + 1];
        if (quote != '"' && quote != '\'') return "unquoted attribute in <" + name;
        const std::size_t end = text.find(quote, equals + 2);
        if (end == std::string_view::npos) return "unterminated attribute";
        const std::string_view value = text.substr(equals + 2, end - equals - 2);
        if (value.find('<') != std::string_view::npos) return "'<' in an attribute";
        for (std::size_t k = value.find('&'); k != std::string_view::npos;
             k = value.find('&', k + 1)) {
          if (!entity_ok(equals + 2 + k)) return "bad entity in an attribute";
        }
        j = end + 1;
      }
      if (open.empty()) ++roots;
      if (!closed) open.push_back(name);
      i = j;
    }
  }
  if (i > text.size()) return "unterminated declaration or comment";
  if (!open.empty()) return "<" + open.back() + "> never closed";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

std::vector<Plot> ball_advancement_plots() {
  return plots(summarise(ball_advancement(), ball_advancement_trials()));
}

const Plot& plot(const std::vector<Plot>& all, const std::string& id) {
  for (const Plot& p : all) {
    if (p.id == id) return p;
  }
  throw std::logic_error("no plot " + id);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) out.push_back(line);
  return out;
}

// The text of the element <text …>content</text>: how a label shows in the SVG.
std::string label(const std::string& content) { return ">" + content + "</text>"; }

TEST(ReportTest, TheXmlCheckCatchesBrokenDocuments) {
  EXPECT_EQ(xml_problem("<svg><g/><text x=\"1\">a &amp; b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg><text>a & b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg><text>a < b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg x=1></svg>"), "");
  EXPECT_NE(xml_problem("<svg></svg><svg></svg>"), "");
}

TEST(ReportTest, EachKindOfMeasureGetsItsPlot) {
  std::vector<std::string> ids;
  for (const Plot& p : ball_advancement_plots()) ids.push_back(p.id);
  EXPECT_EQ(ids,
            (std::vector<std::string>{"bars-completion_seconds", "histogram-between_role_changes",
                                      "shares-time_per_play"}));
}

TEST(ReportTest, EveryPlotAndTheHtmlAreWellFormed) {
  const ExperimentInfo sweep = network_sweep();
  std::vector<Plot> all = ball_advancement_plots();
  for (Plot& p : plots(summarise(sweep, network_sweep_trials(sweep)))) all.push_back(p);
  for (const Plot& p : all) {
    EXPECT_TRUE(p.svg.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg ")) << p.id;
    EXPECT_EQ(xml_problem(p.svg), "") << p.id;
  }
  const std::string html = html_report(summarise(ball_advancement(), ball_advancement_trials()));
  EXPECT_EQ(xml_problem(html), "");
}

TEST(ReportTest, BarsShowEachConfigurationsMeanWithItsInterval) {
  const std::vector<Plot> all = ball_advancement_plots();
  const Plot& bars = plot(all, "bars-completion_seconds");
  EXPECT_EQ(bars.title, "completion_seconds: mean and 90 % interval per configuration");
  for (const char* text : {"DSI", "DMI", "switch", "31.00", "36.00", "33.00"}) {
    EXPECT_NE(bars.svg.find(label(text)), std::string::npos) << text;
  }
  EXPECT_NE(bars.svg.find(label("mean completion_seconds (s)")), std::string::npos);
  // Each configuration's interval in its bar's tooltip: DMI's 36 +- t(0.95; 1) * 1.
  EXPECT_NE(bars.svg.find("DMI: mean 36.00, n 2, interval 29.69 to 42.31"), std::string::npos);
}

TEST(ReportTest, HistogramsShowEveryConfigurationOnTheSameBins) {
  const std::vector<Plot> all = ball_advancement_plots();
  const Plot& histogram = plot(all, "histogram-between_role_changes");
  for (const char* text : {"DSI: n 3, mean 1.87, stddev 1.80", "DMI: n 2, mean 8.79, stddev 1.69",
                           "switch: n 3, mean 5.00, stddev 0.00"}) {
    EXPECT_NE(histogram.svg.find(label(text)), std::string::npos) << text;
  }
  // Three panels with the edges 0 … 10 each.
  std::size_t edges = 0;
  for (std::size_t at = histogram.svg.find(label("10")); at != std::string::npos;
       at = histogram.svg.find(label("10"), at + 1)) {
    ++edges;
  }
  EXPECT_EQ(edges, 3u);
  EXPECT_NE(histogram.svg.find("4 to 6: 3 samples"), std::string::npos);
}

TEST(ReportTest, SharesShowEachNamesShareOfEachConfiguration) {
  const std::vector<Plot> all = ball_advancement_plots();
  const Plot& shares = plot(all, "shares-time_per_play");
  EXPECT_NE(shares.svg.find(label("51.5 %")), std::string::npos);
  EXPECT_NE(shares.svg.find(label("48.5 %")), std::string::npos);
  EXPECT_NE(shares.svg.find("switch, DSI: 51.5 % (51.00 s)"), std::string::npos);
  EXPECT_NE(shares.svg.find(label("DMI")), std::string::npos);
}

TEST(ReportTest, ASweepOverTwoAxesGetsAHeatMapPerValueOfTheOtherParameters) {
  const ExperimentInfo info = network_sweep();
  const std::vector<Plot> maps = plots(summarise(info, network_sweep_trials(info)));
  ASSERT_EQ(maps.size(), 2u);
  EXPECT_EQ(maps[0].id, "heat-goals-1");
  EXPECT_EQ(maps[0].title, "goals over latency and loss: scheme = plays");
  EXPECT_EQ(maps[1].title, "goals over latency and loss: scheme = utility");
  // plays: goals 1, 2, 3 and no value at latency 2, loss 0.5; utility: 5 to 8.
  for (const char* text : {"1.00", "2.00", "3.00", "-", "0.5", "latency", "loss"}) {
    EXPECT_NE(maps[0].svg.find(label(text)), std::string::npos) << text;
  }
  EXPECT_EQ(maps[0].svg.find(label("5.00")), std::string::npos);
  EXPECT_NE(maps[1].svg.find(label("8.00")), std::string::npos);
  EXPECT_NE(maps[0].svg.find("plays/2/0.5: no data"), std::string::npos);
}

TEST(ReportTest, WithoutATwoAxisSweepAScalarGetsBars) {
  ExperimentInfo info = network_sweep();
  info.sweep_axes = {"latency"};
  const std::vector<Plot> all = plots(summarise(info, network_sweep_trials(info)));
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].id, "bars-goals");
}

TEST(ReportTest, TextInThePlotsIsEscaped) {
  ExperimentInfo info = ball_advancement();
  info.configurations[0].name = "A<B & \"C\"";
  std::vector<TrialResult> trials = ball_advancement_trials();
  for (TrialResult& t : trials) {
    if (t.configuration == "DSI") t.configuration = info.configurations[0].name;
  }
  const ExperimentSummary summary = summarise(info, trials);
  for (const Plot& p : plots(summary)) {
    EXPECT_EQ(xml_problem(p.svg), "") << p.id;
    EXPECT_NE(p.svg.find("A&lt;B &amp; &quot;C&quot;"), std::string::npos) << p.id;
  }
  EXPECT_EQ(xml_problem(html_report(summary)), "");
  EXPECT_NE(csv_text(summary).find("\"A<B & \"\"C\"\"\""), std::string::npos);
}

TEST(ReportTest, TheCsvHasARowPerConfigurationAndMeasure) {
  const std::vector<std::string> rows =
      lines(csv_text(summarise(ball_advancement(), ball_advancement_trials())));
  // 3 configurations x (1 scalar + 1 samples + 4 names of the breakdown), and the header.
  ASSERT_EQ(rows.size(), 1u + 3 + 3 + 3 * 4);
  EXPECT_EQ(rows[0],
            "measure,kind,unit,configuration,name,n,missing,mean,stddev,ci_low,ci_high,min,max,"
            "total,share");
  EXPECT_EQ(rows[2], "completion_seconds,scalar,s,DMI,,2,1,36,1.41421,29.6862,42.3138,35,37,,");
  EXPECT_EQ(rows[6], "between_role_changes,samples,s,switch,,3,1,5,0,5,5,5,5,,");
  EXPECT_EQ(rows[15], "time_per_play,breakdown,s,switch,DSI,,0,,,,,,,51,0.515152");
  EXPECT_EQ(rows[17], "time_per_play,breakdown,s,switch,Regroup,,0,,,,,,,0,0");
  EXPECT_EQ(rows[18], "time_per_play,breakdown,s,switch,Kickoff,,0,,,,,,,0,0");
  for (const std::string& row : rows) {
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), 14) << row;
  }
}

TEST(ReportTest, AMeasureWithoutValuesLeavesItsCellsEmpty) {
  const ExperimentInfo info = network_sweep();
  const std::vector<std::string> rows =
      lines(csv_text(summarise(info, network_sweep_trials(info))));
  EXPECT_EQ(rows[4], "goals,scalar,,plays/2/0.5,,0,1,,,,,,,,");
  // A single value: its mean and extremes, no spread, no interval.
  EXPECT_EQ(rows[1], "goals,scalar,,plays/0/0,,1,0,1,,,,1,1,,");
}

TEST(ReportTest, TheTableReadsLikeTheFigure) {
  const std::string table = table_text(summarise(ball_advancement(), ball_advancement_trials()));
  const std::vector<std::string> rows = lines(table);
  EXPECT_EQ(rows[0],
            "Ball advancement (ball_advancement): 3 configurations, 3 trials each, seed 7, "
            "intervals at 90 %");
  EXPECT_EQ(rows[3],
            "  configuration  n  missing   mean   90 % interval  stddev  fastest  slowest");
  EXPECT_EQ(rows[4],
            "  DSI            3        0  31.00  [29.31, 32.69]    1.00    30.00    32.00");
  EXPECT_EQ(rows[6],
            "  switch         3        0  33.00  [31.31, 34.69]    1.00    32.00    34.00");
  // Student's t between DSI and DMI: t = -4.743 with 3 degrees of freedom, p = 0.0178.
  EXPECT_NE(table.find("  DSI vs DMI        -4.743   3  0.0178"), std::string::npos) << table;
  EXPECT_NE(table.find("  switch          99.00  51.5 %  48.5 %"), std::string::npos) << table;
  EXPECT_NE(table.find("  DMI                 3     2          0     0           1"),
            std::string::npos)
      << table;
}

TEST(ReportTest, TheResultsFileHoldsTheSummaryAndItsPlots) {
  const ExperimentSummary summary = summarise(ball_advancement(), ball_advancement_trials());
  const nlohmann::json results = nlohmann::json::parse(results_json(summary));
  EXPECT_EQ(results["results_version"], 1);
  EXPECT_EQ(results["experiment"]["name"], "ball_advancement");
  EXPECT_EQ(results["experiment"]["configurations"][1]["parameters"]["playbook"],
            "ball_advancement_dmi.play");
  const nlohmann::json& completion = results["measures"][0];
  EXPECT_EQ(completion["kind"], "scalar");
  EXPECT_EQ(completion["configurations"][1]["configuration"], "DMI");
  EXPECT_EQ(completion["configurations"][1]["missing"], 1);
  EXPECT_EQ(completion["configurations"][1]["mean"], 36.0);
  EXPECT_EQ(completion["configurations"][1]["ci_low"], 29.6862);
  EXPECT_EQ(completion["tests"][0]["student"]["status"], "ok");
  EXPECT_EQ(completion["tests"][0]["student"]["df"], 3.0);
  EXPECT_EQ(completion["tests"][0]["welch"]["status"], "ok");
  EXPECT_EQ(completion["tests"][0]["second"], "DMI");
  EXPECT_EQ(results["measures"][1]["bins"]["width"], 2.0);
  EXPECT_EQ(results["measures"][1]["configurations"][2]["histogram"],
            nlohmann::json::array({0, 0, 3, 0, 0}));
  EXPECT_EQ(results["measures"][2]["configurations"][2]["shares"][0]["share"], 0.515152);
  EXPECT_EQ(results["endings"][2]["counts"]["post"], 1);
  const std::vector<Plot> expected = plots(summary);
  ASSERT_EQ(results["plots"].size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(results["plots"][i]["id"], expected[i].id);
    EXPECT_EQ(results["plots"][i]["title"], expected[i].title);
    EXPECT_EQ(results["plots"][i]["svg"], expected[i].svg);
  }
}

TEST(ReportTest, UndefinedFiguresAreNullNeverNan) {
  const ExperimentInfo info = network_sweep();
  const std::string text = results_json(summarise(info, network_sweep_trials(info)));
  const nlohmann::json results = nlohmann::json::parse(text);
  const nlohmann::json& none = results["measures"][0]["configurations"][3];
  EXPECT_EQ(none["configuration"], "plays/2/0.5");
  EXPECT_EQ(none["n"], 0);
  EXPECT_TRUE(none["mean"].is_null());
  EXPECT_TRUE(none["min"].is_null());
  const nlohmann::json& single = results["measures"][0]["configurations"][0];
  EXPECT_EQ(single["mean"], 1.0);
  EXPECT_TRUE(single["stddev"].is_null());
  EXPECT_TRUE(single["ci_high"].is_null());
  EXPECT_EQ(results["measures"][0]["tests"][0]["student"]["status"], "too_few");
  EXPECT_EQ(results["measures"][0]["tests"][0]["student"]["p"], 1.0);
  for (const char* word : {"nan", "NaN", "inf"}) {
    EXPECT_EQ(text.find(word), std::string::npos) << word;
  }
}

TEST(ReportTest, TheHtmlReportStandsAlone) {
  const ExperimentSummary summary = summarise(ball_advancement(), ball_advancement_trials());
  const std::string html = html_report(summary);
  EXPECT_TRUE(html.starts_with("<!DOCTYPE html>\n"));
  EXPECT_NE(html.find("<title>Ball advancement</title>"), std::string::npos);
  EXPECT_NE(html.find("<style>"), std::string::npos);
  EXPECT_NE(html.find("<caption>completion_seconds: two-tailed t-tests between configurations"),
            std::string::npos);
  EXPECT_NE(html.find("<td>0.0178</td>"), std::string::npos);
  for (const Plot& p : plots(summary)) {
    EXPECT_NE(html.find("<figure id=\"" + p.id + "\">"), std::string::npos) << p.id;
    EXPECT_NE(html.find(p.svg.substr(p.svg.find("<svg "))), std::string::npos) << p.id;
  }
  // Nothing to fetch: no links, scripts or images from elsewhere, one XML declaration none.
  for (const char* outside : {"href=", "src=", "<script", "<link", "<?xml"}) {
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  }
}

TEST(ReportTest, ShuffledTrialsGiveTheSameOutputsByteForByte) {
  std::vector<TrialResult> shuffled = ball_advancement_trials();
  std::reverse(shuffled.begin(), shuffled.end());
  std::swap(shuffled[1], shuffled[5]);
  const ExperimentSummary in_order = summarise(ball_advancement(), ball_advancement_trials());
  const ExperimentSummary out_of_order = summarise(ball_advancement(), shuffled);
  EXPECT_EQ(results_json(in_order), results_json(out_of_order));
  EXPECT_EQ(csv_text(in_order), csv_text(out_of_order));
  EXPECT_EQ(table_text(in_order), table_text(out_of_order));
  EXPECT_EQ(html_report(in_order), html_report(out_of_order));
}

}  // namespace
}  // namespace huddle::experiment
