// How the summary's outputs (report.h) write numbers and text: fixed formats through
// std::to_chars, which depends on no locale, so that the same summary gives the same bytes on
// every machine; and XML's escapes for the SVG and HTML. Internal to experiment/.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>

#include "experiment/summary.h"

namespace huddle::experiment::report_format {

// Significant digits of the machine-read outputs (CSV, JSON): more than any trial's measure
// can claim, few enough that a value reads at a glance.
inline constexpr int kSignificantDigits = 6;

// `value` with `decimals` digits after the point; never "-0.00", "nan" or "inf" (non-finite
// values are our bug and come out as "0").
inline std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) value = 0;
  char buffer[64];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  std::string text(buffer, result.ptr);
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

// At least three significant digits and at least two decimals, at most six: 31.06, 2.50,
// 0.0123, 1234.50. For people: tables, plot labels.
inline std::string readable(double value) {
  if (!std::isfinite(value) || value == 0) return fixed(0, 2);
  const int magnitude = static_cast<int>(std::floor(std::log10(std::abs(value))));
  return fixed(value, std::clamp(2 - magnitude, 2, 6));
}

// kSignificantDigits significant digits, shortest form ("40", "0.5", "1.5e-30"). For machines.
inline std::string significant(double value) {
  if (!std::isfinite(value)) value = 0;
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value,
                                    std::chars_format::general, kSignificantDigits);
  return std::string(buffer, result.ptr);
}

// `value` rounded to kSignificantDigits, as a double (the JSON writes its shortest form).
inline double rounded(double value) {
  const std::string text = significant(value);
  double parsed = 0;
  std::from_chars(text.data(), text.data() + text.size(), parsed);
  return parsed;
}

// A p-value for people: four decimals, or "<0.0001".
inline std::string p_value(double p) { return p < 0.0001 ? "<0.0001" : fixed(p, 4); }

// Text inside an XML or HTML element or attribute. Control characters, which XML 1.0 allows in
// no form, become '?'.
inline std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') ? '?' : c;
    }
  }
  return out;
}

// The smallest of 1, 2, 2.5, 5 times a power of ten that is at least `raw` (> 0): steps of
// bins and axis ticks a reader can read off an axis.
inline double nice_step(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double step : {1.0, 2.0, 2.5, 5.0}) {
    if (step * power >= raw) return step * power;
  }
  return 10 * power;
}

// What of a measure's figures exist, by the rules of stats.h: none without values, no spread
// or interval from a single value.
inline bool has_mean(const MeasureStats& stats) { return stats.description.n > 0; }
inline bool has_spread(const MeasureStats& stats) { return stats.description.n > 1; }

// The intervals' confidence as people write it: "90 %".
inline std::string percent(double share) {
  std::string text = fixed(share * 100, 1);
  if (text.ends_with(".0")) text.resize(text.size() - 2);
  return text + " %";
}

}  // namespace huddle::experiment::report_format
