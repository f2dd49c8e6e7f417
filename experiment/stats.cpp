// The summary's statistics (stats.h) through Boost.Math's Student's t distribution.
#include "experiment/stats.h"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <stdexcept>

namespace huddle::experiment {

namespace {

// Two-tailed p of a t statistic with df degrees of freedom: P(|T| >= |t|).
double two_tailed_p(double t, double df) {
  const boost::math::students_t distribution(df);
  return std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(distribution, std::abs(t))));
}

double variance(const Description& sample) { return sample.stddev * sample.stddev; }

// Whether a and b are a degenerate case of both tests (stats.h, TestStatus); if so, `out` is
// the defined answer. df_if_constant: the test's df for two constant samples.
bool degenerate(const Description& a, const Description& b, double df_if_constant, TTest& out) {
  if (a.n < 2 || b.n < 2) {
    out = TTest{TestStatus::TooFew, 0, 0, 1};
    return true;
  }
  if (a.stddev == 0 && b.stddev == 0) {
    out = TTest{TestStatus::NoVariance, 0, df_if_constant, a.mean == b.mean ? 1.0 : 0.0};
    return true;
  }
  return false;
}

}  // namespace

Description describe(std::span<const double> values) {
  Description d;
  d.n = static_cast<int>(values.size());
  if (values.empty()) return d;
  // Two passes: the mean first, then the squared deviations from it, which keeps the variance
  // of large, close values (match times of some 30 s) accurate.
  double sum = 0;
  d.min = d.max = values.front();
  for (double v : values) {
    sum += v;
    d.min = std::min(d.min, v);
    d.max = std::max(d.max, v);
  }
  d.mean = sum / d.n;
  if (d.n < 2) return d;
  double squares = 0;
  for (double v : values) squares += (v - d.mean) * (v - d.mean);
  d.stddev = std::sqrt(squares / (d.n - 1));
  return d;
}

Interval mean_interval(const Description& sample, double confidence) {
  if (!(confidence > 0 && confidence < 1)) {
    throw std::invalid_argument("mean_interval: confidence must be in (0, 1)");
  }
  if (sample.n < 2 || sample.stddev == 0) return {sample.mean, sample.mean};
  const boost::math::students_t distribution(sample.n - 1);
  const double t = boost::math::quantile(distribution, 0.5 + confidence / 2);
  const double half_width = t * sample.stddev / std::sqrt(static_cast<double>(sample.n));
  return {sample.mean - half_width, sample.mean + half_width};
}

const char* test_status_name(TestStatus status) {
  switch (status) {
    case TestStatus::Ok:
      return "ok";
    case TestStatus::TooFew:
      return "too_few";
    case TestStatus::NoVariance:
      return "no_variance";
  }
  return "ok";
}

TTest student_t_test(const Description& a, const Description& b) {
  const double df = a.n + b.n - 2.0;
  TTest out;
  if (degenerate(a, b, df, out)) return out;
  const double pooled = ((a.n - 1) * variance(a) + (b.n - 1) * variance(b)) / df;
  const double standard_error = std::sqrt(pooled * (1.0 / a.n + 1.0 / b.n));
  out.status = TestStatus::Ok;
  out.t = (a.mean - b.mean) / standard_error;
  out.df = df;
  out.p = two_tailed_p(out.t, df);
  return out;
}

TTest welch_t_test(const Description& a, const Description& b) {
  TTest out;
  if (degenerate(a, b, a.n + b.n - 2.0, out)) return out;
  const double share_a = variance(a) / a.n;
  const double share_b = variance(b) / b.n;
  const double standard_error = std::sqrt(share_a + share_b);
  out.status = TestStatus::Ok;
  out.t = (a.mean - b.mean) / standard_error;
  // Welch-Satterthwaite; one constant sample contributes nothing and the other's n - 1 remains.
  out.df = (share_a + share_b) * (share_a + share_b) /
           (share_a * share_a / (a.n - 1) + share_b * share_b / (b.n - 1));
  out.p = two_tailed_p(out.t, out.df);
  return out;
}

}  // namespace huddle::experiment
