// The statistics of an experiment's summary: a sample's description (mean, standard deviation,
// extremes), the confidence interval of its mean, and Student's and Welch's two-sample t-tests,
// two-tailed. The distributions are Boost.Math's (students_t); nothing here is a hand-written
// special function. Every answer is finite: the degenerate cases (too few values, no variance)
// have defined answers, documented at each function, and a status that says which case it was.
#pragma once

#include <cstdint>
#include <span>

namespace huddle::experiment {

// A sample's figures. n = 0: every figure is 0; n = 1: stddev is 0 (there is no spread to
// estimate), mean = min = max = the value.
struct Description {
  int n = 0;
  double mean = 0;
  double stddev = 0;  // sample standard deviation (n - 1 in the denominator)
  double min = 0;
  double max = 0;
};

Description describe(std::span<const double> values);

// The interval [low, high] that holds the mean at a given confidence, from the t distribution
// with n - 1 degrees of freedom. n < 2: low = high = mean (0 for n = 0): no interval can be
// estimated, and the outputs show none. Zero variance: low = high = mean.
struct Interval {
  double low = 0;
  double high = 0;
};

// confidence in (0, 1), e.g. 0.90; outside it is our bug (std::invalid_argument).
Interval mean_interval(const Description& sample, double confidence);

enum class TestStatus : std::uint8_t {
  Ok,          // t, df and p as the test defines them
  TooFew,      // a sample has fewer than 2 values: t = 0, df = 0, p = 1 (no evidence)
  NoVariance,  // both samples are constant: t = 0, df as for the test with n - 1 each
               // (Student's), p = 1 if the means are equal and 0 if they differ
};

// The name the outputs write: "ok", "too_few", "no_variance".
const char* test_status_name(TestStatus status);

// A two-sample t-test of "the two means are equal", two-tailed.
struct TTest {
  TestStatus status = TestStatus::TooFew;
  double t = 0;   // (mean a - mean b) / its standard error
  double df = 0;  // degrees of freedom (Welch's: Welch-Satterthwaite, not a whole number)
  double p = 1;   // two-tailed p-value
};

// Student's: the two samples share one variance, estimated pooled; df = n_a + n_b - 2.
TTest student_t_test(const Description& a, const Description& b);
// Welch's: each sample its own variance.
TTest welch_t_test(const Description& a, const Description& b);

}  // namespace huddle::experiment
