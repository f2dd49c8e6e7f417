// The summary's SVG plots (report.h, plots()): written as text, no library. Every plot is a
// standalone SVG document with its title, axes with ticks, labels with units, and the figures
// it draws written beside the marks, so that it reads at a glance and its text can be checked.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "experiment/report.h"
#include "experiment/report_format.h"

namespace huddle::experiment {

namespace {

using report_format::escape;
using report_format::fixed;
using report_format::has_mean;
using report_format::has_spread;
using report_format::percent;
using report_format::readable;

constexpr const char* kFont = "font-family=\"sans-serif\"";
constexpr const char* kBarColour = "#4e79a7";
constexpr const char* kNoDataColour = "#d9d9d9";
// Around a heat map's cells, so that the palest still shows on white.
constexpr const char* kCellOutline = "stroke=\"#b0b0b0\" stroke-width=\"1\"";
// Tableau 10: distinct hues for a breakdown's names, repeated past ten.
constexpr const char* kPalette[] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                    "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
constexpr std::size_t kPaletteSize = sizeof kPalette / sizeof kPalette[0];

// Coordinates to a tenth of a pixel.
std::string px(double value) { return fixed(value, 1); }

// An SVG document being written: marks in user units, text escaped.
class Svg {
 public:
  Svg(double width, double height, const std::string& title) {
    out_ = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out_ += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(width) + "\" height=\"" +
            px(height) + "\" viewBox=\"0 0 " + px(width) + " " + px(height) + "\">\n";
    out_ += "<title>" + escape(title) + "</title>\n";
    rect(0, 0, width, height, "#ffffff");
    text(width / 2, 22, title, "middle", 15, "font-weight=\"bold\"");
  }

  // extra: further attributes, written as given.
  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& tooltip = "", const std::string& extra = "") {
    out_ += "<rect x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" + px(std::max(0.0, w)) +
            "\" height=\"" + px(std::max(0.0, h)) + "\" fill=\"" + fill + "\"";
    if (!extra.empty()) out_ += " " + extra;
    if (tooltip.empty()) {
      out_ += "/>\n";
    } else {
      out_ += "><title>" + escape(tooltip) + "</title></rect>\n";
    }
  }

  void line(double x1, double y1, double x2, double y2, const std::string& stroke = "#333333",
            double stroke_width = 1) {
    out_ += "<line x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) + "\" y2=\"" +
            px(y2) + "\" stroke=\"" + stroke + "\" stroke-width=\"" + px(stroke_width) + "\"/>\n";
  }

  // anchor: "start", "middle" or "end"; extra: further attributes, written as given.
  void text(double x, double y, const std::string& content, const std::string& anchor = "middle",
            int size = 12, const std::string& extra = "") {
    out_ += "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" " + kFont + " font-size=\"" +
            std::to_string(size) + "\" text-anchor=\"" + anchor + "\"";
    if (!extra.empty()) out_ += " " + extra;
    out_ += ">" + escape(content) + "</text>\n";
  }

  std::string finish() { return std::move(out_) + "</svg>\n"; }

 private:
  std::string out_;
};

// A width at least `width` that holds the title (15 px bold sans-serif: some 9 px a character).
double fit_title(double width, const std::string& title) {
  return std::max(width, 9.0 * static_cast<double>(title.size()) + 40);
}

// An axis tick's label: the tick's shortest form ("50", "2.5"), rounding error gone.
std::string tick_label(double tick) { return report_format::significant(tick); }

// A linear axis over [low, high] drawn onto [from, to] pixels, with round ticks.
struct Scale {
  double low = 0;
  double high = 1;
  double from = 0;
  double to = 1;

  double at(double value) const { return from + (value - low) / (high - low) * (to - from); }
};

// A scale from `low` to `high` widened to round ticks, about five of them; the ticks.
std::pair<Scale, std::vector<double>> round_scale(double low, double high, double from, double to) {
  if (high <= low) high = low + 1;
  const double step = report_format::nice_step((high - low) / 5);
  Scale scale{std::floor(low / step) * step, std::ceil(high / step) * step, from, to};
  std::vector<double> ticks;
  for (int i = 0;; ++i) {
    const double tick = scale.low + i * step;
    if (tick > scale.high + step / 2) break;
    ticks.push_back(std::abs(tick) < step / 1e6 ? 0 : tick);
  }
  return {scale, ticks};
}

std::string with_unit(const std::string& label, const std::string& unit) {
  return unit.empty() ? label : label + " (" + unit + ")";
}

// A vertical value axis at x with its ticks, grid lines across to `right`, and a label.
void value_axis(Svg& svg, const Scale& scale, const std::vector<double>& ticks, double x,
                double right, const std::string& label) {
  for (double tick : ticks) {
    const double y = scale.at(tick);
    svg.line(x, y, right, y, "#e6e6e6");
    svg.line(x - 4, y, x, y);
    svg.text(x - 7, y + 4, tick_label(tick), "end", 11);
  }
  svg.line(x, scale.from, x, scale.to);
  const double middle = (scale.from + scale.to) / 2;
  svg.text(16, middle, label, "middle", 12, "transform=\"rotate(-90 16 " + px(middle) + ")\"");
}

// A category's label under the axis at y, turned when the categories are crowded.
void category_label(Svg& svg, double x, double y, const std::string& label, bool crowded) {
  if (crowded) {
    svg.text(x, y + 14, label, "end", 11,
             "transform=\"rotate(-35 " + px(x) + " " + px(y + 14) + ")\"");
  } else {
    svg.text(x, y + 16, label, "middle", 12);
  }
}

std::string plot_id(const std::string& kind, const std::string& measure) {
  std::string id = kind + "-" + measure;
  for (char& c : id) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '-' || c == '_' || c == '.';
    if (!plain) c = '_';
  }
  return id;
}

// Fig. 5 of McMillen & Veloso: the mean per configuration, its interval as an error bar.
Plot bars(const ExperimentSummary& summary, const MeasureSummary& measure) {
  const std::size_t count = measure.configurations.size();
  const bool crowded = count > 6;
  const double left = 80;
  const double slot = crowded ? 48 : 90;
  const std::string title = measure.info.name + ": mean and " + percent(summary.info.confidence) +
                            " interval per configuration";
  const double width =
      fit_title(std::max(420.0, left + 30 + slot * static_cast<double>(count)), title);
  const double top = 50;
  const double bottom_axis = 290;
  const double height = bottom_axis + (crowded ? 110 : 50);
  Svg svg(width, height, title);

  double low = 0;
  double high = 0;
  for (const ConfigurationMeasure& row : measure.configurations) {
    if (!has_mean(row.stats)) continue;
    low = std::min({low, row.stats.interval.low, row.stats.description.mean});
    high = std::max({high, row.stats.interval.high, row.stats.description.mean});
  }
  const auto [scale, ticks] = round_scale(low, high, bottom_axis, top);
  const double right = width - 20;
  value_axis(svg, scale, ticks, left, right,
             with_unit("mean " + measure.info.name, measure.info.unit));
  const double zero = scale.at(0);
  svg.line(left, zero, right, zero);
  // The bars centred in the plot, which a long title may have widened.
  const double first_slot = left + (right - left - slot * static_cast<double>(count)) / 2;

  for (std::size_t i = 0; i < count; ++i) {
    const ConfigurationMeasure& row = measure.configurations[i];
    const MeasureStats& s = row.stats;
    const double centre = first_slot + slot * (static_cast<double>(i) + 0.5);
    category_label(svg, centre, bottom_axis, row.configuration, crowded);
    if (!has_mean(s)) {
      svg.text(centre, zero - 6, "no data", "middle", 11, "fill=\"#777777\"");
      continue;
    }
    const double mean = s.description.mean;
    const double bar_top = scale.at(std::max(mean, 0.0));
    const double bar_bottom = scale.at(std::min(mean, 0.0));
    std::string tooltip =
        row.configuration + ": mean " + readable(mean) + ", n " + std::to_string(s.description.n);
    if (has_spread(s)) {
      tooltip += ", interval " + readable(s.interval.low) + " to " + readable(s.interval.high);
    }
    svg.rect(centre - slot * 0.3, bar_top, slot * 0.6, bar_bottom - bar_top, kBarColour, tooltip);
    double label_y = scale.at(mean) - 6;
    if (has_spread(s)) {
      const double y_low = scale.at(s.interval.low);
      const double y_high = scale.at(s.interval.high);
      svg.line(centre, y_low, centre, y_high, "#222222", 1.5);
      svg.line(centre - 8, y_low, centre + 8, y_low, "#222222", 1.5);
      svg.line(centre - 8, y_high, centre + 8, y_high, "#222222", 1.5);
      label_y = std::min(label_y, y_high - 6);
    }
    svg.text(centre + (has_spread(s) ? 10 : 0), label_y, readable(mean),
             has_spread(s) ? "start" : "middle", 11);
  }
  return {plot_id("bars", measure.info.name), title, svg.finish()};
}

// The distribution of a Samples measure: one panel per configuration, on the shared bins, each
// bin's height the share of the configuration's samples (so that configurations with more
// samples compare), the same scales in every panel.
Plot histograms(const MeasureSummary& measure) {
  const Bins& bins = measure.bins;
  const std::size_t count = measure.configurations.size();
  const std::size_t columns = count > 1 ? 2 : 1;
  const std::size_t panel_rows = (count + columns - 1) / columns;
  const double panel_width = 380;
  const double panel_height = 190;
  const std::string title = measure.info.name + ": distribution per configuration";
  const double width = fit_title(20 + panel_width * static_cast<double>(columns), title);
  const double height =
      40 + panel_height * static_cast<double>(std::max<std::size_t>(1, panel_rows));
  Svg svg(width, height, title);

  double top_share = 0;
  for (const ConfigurationMeasure& row : measure.configurations) {
    for (int bin_count : row.histogram) {
      if (row.stats.description.n > 0) {
        top_share = std::max(top_share, static_cast<double>(bin_count) / row.stats.description.n);
      }
    }
  }
  const double edge_high = bins.low + bins.width * bins.count;
  for (std::size_t i = 0; i < count; ++i) {
    const ConfigurationMeasure& row = measure.configurations[i];
    const double x0 = 20 + panel_width * static_cast<double>(i % columns);
    const double y0 = 40 + panel_height * static_cast<double>(i / columns);
    const double left = x0 + 60;
    const double right = x0 + panel_width - 20;
    const double plot_top = y0 + 28;
    const double plot_bottom = y0 + panel_height - 48;
    std::string heading = row.configuration + ": n " + std::to_string(row.stats.description.n);
    if (has_mean(row.stats)) heading += ", mean " + readable(row.stats.description.mean);
    if (has_spread(row.stats)) heading += ", stddev " + readable(row.stats.description.stddev);
    svg.text((left + right) / 2, y0 + 16, heading, "middle", 12);
    if (bins.count == 0) {
      svg.text((left + right) / 2, (plot_top + plot_bottom) / 2, "no samples", "middle", 11);
      continue;
    }
    const auto [y_scale, y_ticks] = round_scale(0, top_share * 100, plot_bottom, plot_top);
    for (double tick : y_ticks) {
      const double y = y_scale.at(tick);
      svg.line(left, y, right, y, "#e6e6e6");
      svg.text(left - 5, y + 4, fixed(tick, 0) + " %", "end", 10);
    }
    const Scale x_scale{bins.low, edge_high, left, right};
    for (int b = 0; b < bins.count; ++b) {
      const double lower = bins.low + bins.width * b;
      const int in_bin = row.histogram[static_cast<std::size_t>(b)];
      const double share =
          row.stats.description.n > 0 ? 100.0 * in_bin / row.stats.description.n : 0;
      const double x = x_scale.at(lower);
      const double bar_width = x_scale.at(lower + bins.width) - x;
      svg.rect(x + 0.5, y_scale.at(share), bar_width - 1, plot_bottom - y_scale.at(share),
               kBarColour,
               tick_label(lower) + " to " + tick_label(lower + bins.width) + ": " +
                   std::to_string(in_bin) + " samples");
    }
    svg.line(left, plot_bottom, right, plot_bottom);
    svg.line(left, plot_top, left, plot_bottom);
    // Edge labels: every bin's when they fit, else about five.
    const int label_every = std::max(1, (bins.count + 4) / 5);
    for (int b = 0; b <= bins.count; b += label_every) {
      const double edge = bins.low + bins.width * b;
      svg.line(x_scale.at(edge), plot_bottom, x_scale.at(edge), plot_bottom + 4);
      svg.text(x_scale.at(edge), plot_bottom + 16, tick_label(edge), "middle", 10);
    }
    svg.text((left + right) / 2, plot_bottom + 32, with_unit(measure.info.name, measure.info.unit),
             "middle", 11);
  }
  return {plot_id("histogram", measure.info.name), title, svg.finish()};
}

// A Breakdown's shares: one bar per configuration split by name, a legend below.
Plot shares(const MeasureSummary& measure) {
  const std::size_t count = measure.configurations.size();
  std::vector<std::string> names;
  if (!measure.configurations.empty()) {
    for (const BreakdownShare& share : measure.configurations.front().breakdown) {
      names.push_back(share.name);
    }
  }
  const double left = 150;
  const double bar_right = 700;
  const double row_height = 30;
  const double legend_top = 50 + row_height * static_cast<double>(count) + 36;
  const std::size_t legend_columns = 4;
  const double legend_rows =
      static_cast<double>((names.size() + legend_columns - 1) / legend_columns);
  const std::string title = measure.info.name + ": share of the total per configuration";
  const double width = fit_title(bar_right + 30, title);
  const double height = legend_top + 20 * legend_rows + 20;
  Svg svg(width, height, title);
  const Scale scale{0, 1, left, bar_right};

  for (std::size_t i = 0; i < count; ++i) {
    const ConfigurationMeasure& row = measure.configurations[i];
    const double y = 50 + row_height * static_cast<double>(i);
    svg.text(left - 8, y + row_height / 2 + 4, row.configuration, "end", 12);
    if (row.breakdown_total == 0) {
      svg.rect(left, y + 4, bar_right - left, row_height - 8, kNoDataColour);
      svg.text((left + bar_right) / 2, y + row_height / 2 + 4, "no data", "middle", 11);
      continue;
    }
    double start = 0;
    for (std::size_t n = 0; n < row.breakdown.size(); ++n) {
      const BreakdownShare& share = row.breakdown[n];
      const double x = scale.at(start);
      const double w = scale.at(start + share.share) - x;
      svg.rect(x, y + 4, w, row_height - 8, kPalette[n % kPaletteSize],
               row.configuration + ", " + share.name + ": " + percent(share.share) + " (" +
                   readable(share.total) + (measure.info.unit.empty() ? "" : " ") +
                   measure.info.unit + ")");
      // The share written on its segment when the segment has room for it.
      if (w > 38) {
        svg.text(x + w / 2, y + row_height / 2 + 4, percent(share.share), "middle", 10,
                 "fill=\"#ffffff\"");
      }
      start += share.share;
    }
  }
  const double axis_y = 50 + row_height * static_cast<double>(count) + 4;
  svg.line(left, axis_y, bar_right, axis_y);
  for (int tick = 0; tick <= 4; ++tick) {
    const double x = scale.at(tick / 4.0);
    svg.line(x, axis_y, x, axis_y + 4);
    svg.text(x, axis_y + 16, percent(tick / 4.0), "middle", 10);
  }
  for (std::size_t n = 0; n < names.size(); ++n) {
    const double x = 20 + (width - 40) / legend_columns * static_cast<double>(n % legend_columns);
    const double y = legend_top + 20 * static_cast<double>(n / legend_columns);
    svg.rect(x, y - 10, 12, 12, kPalette[n % kPaletteSize]);
    svg.text(x + 18, y, names[n], "start", 11);
  }
  return {plot_id("shares", measure.info.name), title, svg.finish()};
}

// ---- Heat maps over two sweep axes ----

const std::string* parameter(const ConfigurationInfo& configuration, const std::string& name) {
  for (const Parameter& p : configuration.parameters) {
    if (p.name == name) return &p.value;
  }
  return nullptr;
}

bool as_number(const std::string& text, double& value) {
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  return result.ec == std::errc() && result.ptr == text.data() + text.size();
}

// An axis's values in order: by number when all are numbers, else as first met.
std::vector<std::string> axis_values(const ExperimentInfo& info, const std::string& axis) {
  std::vector<std::string> values;
  for (const ConfigurationInfo& configuration : info.configurations) {
    const std::string* value = parameter(configuration, axis);
    if (value != nullptr && std::find(values.begin(), values.end(), *value) == values.end()) {
      values.push_back(*value);
    }
  }
  double ignored = 0;
  const bool numeric = std::all_of(values.begin(), values.end(),
                                   [&](const std::string& v) { return as_number(v, ignored); });
  if (numeric) {
    std::stable_sort(values.begin(), values.end(), [](const std::string& a, const std::string& b) {
      double x = 0;
      double y = 0;
      as_number(a, x);
      as_number(b, y);
      return x < y;
    });
  }
  return values;
}

// The configurations' parameters other than the two axes, as a heat map's subtitle
// ("scheme = plays"); configurations with the same ones share a heat map.
std::string others(const ConfigurationInfo& configuration, const std::string& x_axis,
                   const std::string& y_axis) {
  std::string text;
  for (const Parameter& p : configuration.parameters) {
    if (p.name == x_axis || p.name == y_axis) continue;
    text += (text.empty() ? "" : ", ") + p.name + " = " + p.value;
  }
  return text;
}

// From white-blue (low) to dark blue (high): t in [0, 1].
std::string blue(double t) {
  const auto mix = [&](int from, int to) {
    return static_cast<int>(std::lround(from + (to - from) * std::clamp(t, 0.0, 1.0)));
  };
  char buffer[8];
  const int r = mix(0xf7, 0x08);
  const int g = mix(0xfb, 0x30);
  const int b = mix(0xff, 0x6b);
  constexpr const char* kHex = "0123456789abcdef";
  buffer[0] = '#';
  buffer[1] = kHex[r / 16];
  buffer[2] = kHex[r % 16];
  buffer[3] = kHex[g / 16];
  buffer[4] = kHex[g % 16];
  buffer[5] = kHex[b / 16];
  buffer[6] = kHex[b % 16];
  return std::string(buffer, 7);
}

// One heat map per group of configurations that differ only in the two axes; every map of the
// measure on the same colour scale, so that they compare. None when no configuration holds
// both axes.
std::vector<Plot> heat_maps(const ExperimentSummary& summary, const MeasureSummary& measure) {
  const ExperimentInfo& info = summary.info;
  const std::string& x_axis = info.sweep_axes[0];
  const std::string& y_axis = info.sweep_axes[1];
  const std::vector<std::string> xs = axis_values(info, x_axis);
  const std::vector<std::string> ys = axis_values(info, y_axis);
  // group subtitle -> (x, y) -> the configuration's figures
  std::vector<std::pair<std::string,
                        std::map<std::pair<std::string, std::string>, const ConfigurationMeasure*>>>
      groups;
  double low = 0;
  double high = 0;
  bool any = false;
  for (std::size_t c = 0; c < info.configurations.size(); ++c) {
    const ConfigurationInfo& configuration = info.configurations[c];
    const std::string* x = parameter(configuration, x_axis);
    const std::string* y = parameter(configuration, y_axis);
    if (x == nullptr || y == nullptr) continue;
    const std::string group = others(configuration, x_axis, y_axis);
    auto found = std::find_if(groups.begin(), groups.end(),
                              [&](const auto& entry) { return entry.first == group; });
    if (found == groups.end()) found = groups.insert(groups.end(), {group, {}});
    const ConfigurationMeasure& row = measure.configurations[c];
    found->second[{*x, *y}] = &row;
    if (has_mean(row.stats)) {
      const double mean = row.stats.description.mean;
      low = any ? std::min(low, mean) : mean;
      high = any ? std::max(high, mean) : mean;
      any = true;
    }
  }
  std::vector<Plot> maps;
  const double cell_width = 70;
  const double cell_height = 34;
  const double left = 110;
  const double top = 70;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& [group, cells] = groups[g];
    const double grid_width = cell_width * static_cast<double>(xs.size());
    const double grid_height = cell_height * static_cast<double>(ys.size());
    std::string title = measure.info.name + " over " + x_axis + " and " + y_axis;
    if (!group.empty()) title += ": " + group;
    const double width = fit_title(std::max(460.0, left + grid_width + 130), title);
    const double height = top + grid_height + 60;
    Svg svg(width, height, title);
    svg.text(left + grid_width / 2, 44, "mean " + with_unit(measure.info.name, measure.info.unit),
             "middle", 11, "fill=\"#555555\"");
    for (std::size_t yi = 0; yi < ys.size(); ++yi) {
      const double y = top + cell_height * static_cast<double>(yi);
      svg.text(left - 8, y + cell_height / 2 + 4, ys[yi], "end", 11);
      for (std::size_t xi = 0; xi < xs.size(); ++xi) {
        const double x = left + cell_width * static_cast<double>(xi);
        const auto cell = cells.find({xs[xi], ys[yi]});
        if (cell == cells.end() || !has_mean(cell->second->stats)) {
          const std::string where = cell == cells.end()
                                        ? x_axis + " " + xs[xi] + ", " + y_axis + " " + ys[yi]
                                        : cell->second->configuration;
          svg.rect(x + 1, y + 1, cell_width - 2, cell_height - 2, kNoDataColour,
                   where + ": no data");
          svg.text(x + cell_width / 2, y + cell_height / 2 + 4, "-", "middle", 11);
          continue;
        }
        const double mean = cell->second->stats.description.mean;
        const double t = high > low ? (mean - low) / (high - low) : 0.5;
        svg.rect(x + 1, y + 1, cell_width - 2, cell_height - 2, blue(t),
                 cell->second->configuration + ": mean " + readable(mean) + ", n " +
                     std::to_string(cell->second->stats.description.n),
                 kCellOutline);
        svg.text(x + cell_width / 2, y + cell_height / 2 + 4, readable(mean), "middle", 11,
                 t > 0.55 ? "fill=\"#ffffff\"" : "fill=\"#111111\"");
      }
    }
    for (std::size_t xi = 0; xi < xs.size(); ++xi) {
      svg.text(left + cell_width * (static_cast<double>(xi) + 0.5), top + grid_height + 16, xs[xi],
               "middle", 11);
    }
    svg.text(left + grid_width / 2, top + grid_height + 38, x_axis, "middle", 12);
    const double y_middle = top + grid_height / 2;
    svg.text(24, y_middle, y_axis, "middle", 12,
             "transform=\"rotate(-90 24 " + px(y_middle) + ")\"");
    // The colour scale: five steps from the lowest mean of every map to the highest.
    const double legend_x = left + grid_width + 30;
    for (int step = 0; step < 5; ++step) {
      const double t = step / 4.0;
      const double y = top + 22.0 * (4 - step);
      svg.rect(legend_x, y, 18, 20, blue(t), "", kCellOutline);
      svg.text(legend_x + 24, y + 14, readable(any ? low + (high - low) * t : 0), "start", 10);
    }
    maps.push_back(
        {plot_id("heat", measure.info.name) + "-" + std::to_string(g + 1), title, svg.finish()});
  }
  return maps;
}

}  // namespace

// ADAPT: the home team's mean weight of each play after each match of its trials, one line per
// play, on a log scale (the updates multiply).
Plot weights_plot(const WeightsTrajectory& trajectory) {
  const std::string title = trajectory.configuration + ": home weights after each match (mean of " +
                            std::to_string(trajectory.trials) + " trial" +
                            (trajectory.trials == 1 ? "" : "s") + ")";
  const double left = 80;
  const double top = 50;
  const double bottom_axis = 290;
  const double width = fit_title(560, title);
  const double right = width - 130;
  const double height = bottom_axis + 50;
  Svg svg(width, height, title);
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const std::vector<double>& match : trajectory.mean) {
    for (double w : match) {
      if (w <= 0) continue;
      low = std::min(low, w);
      high = std::max(high, w);
    }
  }
  if (!(low <= high)) low = high = 1;
  const auto [scale, ticks] = round_scale(std::log10(low), std::log10(high), bottom_axis, top);
  svg.line(left, top, left, bottom_axis);
  for (double tick : ticks) {
    const double y = scale.at(tick);
    svg.line(left - 4, y, left, y);
    svg.text(left - 8, y + 4, readable(std::pow(10.0, tick)), "end", 11);
  }
  svg.text(24, (top + bottom_axis) / 2, "mean weight (log scale)", "middle", 12,
           "transform=\"rotate(-90 24 " + px((top + bottom_axis) / 2) + ")\"");
  const std::size_t matches = trajectory.mean.size();
  const auto x_at = [&](std::size_t k) {
    return matches <= 1
               ? (left + right) / 2
               : left + (right - left) * static_cast<double>(k) / static_cast<double>(matches - 1);
  };
  svg.line(left, bottom_axis, right, bottom_axis);
  const std::size_t step = std::max<std::size_t>(1, (matches + 9) / 10);
  for (std::size_t k = 0; k < matches; k += step) {
    svg.text(x_at(k), bottom_axis + 16, std::to_string(k + 1), "middle", 11);
  }
  svg.text((left + right) / 2, bottom_axis + 38, "match", "middle", 12);
  for (std::size_t p = 0; p < trajectory.plays.size(); ++p) {
    const std::string colour = kPalette[p % kPaletteSize];
    for (std::size_t k = 0; k + 1 < matches; ++k) {
      const double a = trajectory.mean[k][p];
      const double b = trajectory.mean[k + 1][p];
      if (a <= 0 || b <= 0) continue;
      svg.line(x_at(k), scale.at(std::log10(a)), x_at(k + 1), scale.at(std::log10(b)), colour, 2);
    }
    const double y = top + 18.0 * static_cast<double>(p);
    svg.rect(right + 16, y - 10, 12, 12, colour);
    const double last = matches > 0 ? trajectory.mean.back()[p] : 0;
    svg.text(right + 34, y, trajectory.plays[p] + " " + readable(last), "start", 11);
  }
  return {plot_id("weights", trajectory.configuration), title, svg.finish()};
}

std::vector<Plot> plots(const ExperimentSummary& summary) {
  std::vector<Plot> all;
  const bool sweep = summary.info.sweep_axes.size() >= 2;
  for (const MeasureSummary& measure : summary.measures) {
    switch (measure.info.kind) {
      case MeasureKind::Scalar: {
        std::vector<Plot> maps;
        if (sweep) maps = heat_maps(summary, measure);
        if (maps.empty()) {
          all.push_back(bars(summary, measure));
        } else {
          for (Plot& map : maps) all.push_back(std::move(map));
        }
        break;
      }
      case MeasureKind::Samples:
        all.push_back(histograms(measure));
        break;
      case MeasureKind::Breakdown:
        all.push_back(shares(measure));
        break;
    }
  }
  for (const WeightsTrajectory& trajectory : summary.weights) {
    all.push_back(weights_plot(trajectory));
  }
  return all;
}

}  // namespace huddle::experiment
