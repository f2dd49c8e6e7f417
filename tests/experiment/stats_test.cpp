// The summary's statistics against published figures, and their defined answers where the
// figures are degenerate.
#include "experiment/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace huddle::experiment {
namespace {

// Student's sleep data (Cushny & Peebles), R's `sleep` data set: extra hours of sleep under
// two drugs, ten patients each.
const std::vector<double> kSleepDrug1{0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0};
const std::vector<double> kSleepDrug2{1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4};

// NIST/SEMATECH e-Handbook of Statistical Methods, 1.3.5.3 "Two-Sample t-Test for Equal
// Means", AUTO83B.DAT: miles per gallon of US cars (sample 1) and Japanese cars (sample 2), as
// the handbook gives their summary statistics.
const Description kNistUsCars{249, 20.14458, 6.41470, 0, 0};
const Description kNistJapaneseCars{79, 30.48101, 6.10771, 0, 0};

// Within half a unit of the reference's last published digit.
void expect_near(double actual, double reference, double tolerance) {
  EXPECT_NEAR(actual, reference, tolerance) << "reference " << reference;
}

TEST(StatsTest, DescribesASample) {
  const Description d = describe(kSleepDrug1);
  EXPECT_EQ(d.n, 10);
  expect_near(d.mean, 0.75, 1e-12);       // R: mean(sleep$extra[1:10])
  expect_near(d.stddev, 1.789010, 5e-7);  // R: sd(sleep$extra[1:10]) = 1.78901
  EXPECT_EQ(d.min, -1.6);
  EXPECT_EQ(d.max, 3.7);
}

TEST(StatsTest, StudentsTestMatchesR) {
  // R: t.test(extra ~ group, data = sleep, var.equal = TRUE)
  //   t = -1.8608, df = 18, p-value = 0.07919
  const TTest test = student_t_test(describe(kSleepDrug1), describe(kSleepDrug2));
  EXPECT_EQ(test.status, TestStatus::Ok);
  expect_near(test.t, -1.8608, 5e-5);
  EXPECT_EQ(test.df, 18);
  expect_near(test.p, 0.07919, 5e-6);
}

TEST(StatsTest, WelchsTestMatchesR) {
  // R: t.test(extra ~ group, data = sleep)
  //   t = -1.8608, df = 17.776, p-value = 0.07939
  const TTest test = welch_t_test(describe(kSleepDrug1), describe(kSleepDrug2));
  EXPECT_EQ(test.status, TestStatus::Ok);
  expect_near(test.t, -1.8608, 5e-5);
  expect_near(test.df, 17.776, 5e-4);
  expect_near(test.p, 0.07939, 5e-6);
}

TEST(StatsTest, BothTestsMatchNistWhereTheyDiffer) {
  // NIST 1.3.5.3: equal variances T = -12.62059 (df 326); unequal T = -12.94627, df 136.8750.
  const TTest student = student_t_test(kNistUsCars, kNistJapaneseCars);
  expect_near(student.t, -12.62059, 5e-5);
  EXPECT_EQ(student.df, 326);
  const TTest welch = welch_t_test(kNistUsCars, kNistJapaneseCars);
  expect_near(welch.t, -12.94627, 5e-5);
  expect_near(welch.df, 136.8750, 5e-4);
  // Far beyond the handbook's critical value 1.9673 (alpha 0.05): p is tiny but not zero.
  EXPECT_GT(student.p, 0);
  EXPECT_LT(student.p, 1e-20);
  EXPECT_LT(welch.p, 1e-20);
}

TEST(StatsTest, TheTestIsSymmetricInItsSamples) {
  const TTest forward = welch_t_test(kNistUsCars, kNistJapaneseCars);
  const TTest backward = welch_t_test(kNistJapaneseCars, kNistUsCars);
  EXPECT_EQ(forward.t, -backward.t);
  EXPECT_EQ(forward.p, backward.p);
}

TEST(StatsTest, MeanIntervalMatchesR) {
  // R: t.test(sleep$extra[1:10]): 95 percent confidence interval -0.5297804 2.0297804
  const Interval interval = mean_interval(describe(kSleepDrug1), 0.95);
  expect_near(interval.low, -0.5297804, 5e-8);
  expect_near(interval.high, 2.0297804, 5e-8);
}

TEST(StatsTest, NinetyPercentIntervalUsesTheTablesQuantile) {
  // Any t table: t(0.95; 9) = 1.833, t(0.95; 39) = 1.685: the 90 % interval's half width is
  // that many standard errors.
  const Description nine_df{10, 5, 2, 0, 0};
  const Interval nine = mean_interval(nine_df, 0.90);
  expect_near((nine.high - nine.low) / 2 / (2 / std::sqrt(10.0)), 1.833, 5e-4);
  const Description forty_trials{40, 31.06, 6, 0, 0};
  const Interval forty = mean_interval(forty_trials, 0.90);
  expect_near((forty.high - forty.low) / 2 / (6 / std::sqrt(40.0)), 1.685, 5e-4);
  expect_near((forty.high + forty.low) / 2, 31.06, 1e-12);
}

TEST(StatsTest, EmptyAndSingleSamplesHaveDefinedFigures) {
  const Description none = describe({});
  EXPECT_EQ(none.n, 0);
  EXPECT_EQ(none.mean, 0);
  EXPECT_EQ(none.stddev, 0);
  const Interval no_interval = mean_interval(none, 0.9);
  EXPECT_EQ(no_interval.low, 0);
  EXPECT_EQ(no_interval.high, 0);

  const std::vector<double> single{4.5};
  const Description one = describe(single);
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 4.5);
  EXPECT_EQ(one.stddev, 0);
  EXPECT_EQ(one.min, 4.5);
  EXPECT_EQ(one.max, 4.5);
  const Interval point = mean_interval(one, 0.9);
  EXPECT_EQ(point.low, 4.5);
  EXPECT_EQ(point.high, 4.5);
}

TEST(StatsTest, TooFewValuesGiveNoEvidence) {
  const std::vector<double> single{4.5};
  for (const TTest& test : {student_t_test(describe(single), describe(kSleepDrug1)),
                            welch_t_test(describe(kSleepDrug1), describe({}))}) {
    EXPECT_EQ(test.status, TestStatus::TooFew);
    EXPECT_EQ(test.t, 0);
    EXPECT_EQ(test.df, 0);
    EXPECT_EQ(test.p, 1);
  }
}

TEST(StatsTest, ConstantSamplesGiveFiniteAnswers) {
  const std::vector<double> threes{3, 3, 3};
  const std::vector<double> fives{5, 5, 5, 5};
  const TTest differ = student_t_test(describe(threes), describe(fives));
  EXPECT_EQ(differ.status, TestStatus::NoVariance);
  EXPECT_EQ(differ.t, 0);
  EXPECT_EQ(differ.df, 5);
  EXPECT_EQ(differ.p, 0);
  const TTest same = welch_t_test(describe(threes), describe(threes));
  EXPECT_EQ(same.status, TestStatus::NoVariance);
  EXPECT_EQ(same.p, 1);
  EXPECT_STREQ(test_status_name(same.status), "no_variance");

  // One constant sample beside a varied one is an ordinary test: Welch's df is the varied
  // sample's n - 1.
  const TTest one_constant = welch_t_test(describe(threes), describe(kSleepDrug1));
  EXPECT_EQ(one_constant.status, TestStatus::Ok);
  expect_near(one_constant.df, 9, 1e-9);
  EXPECT_TRUE(std::isfinite(one_constant.t));
  EXPECT_TRUE(std::isfinite(one_constant.p));
  const Interval flat = mean_interval(describe(threes), 0.9);
  EXPECT_EQ(flat.low, 3);
  EXPECT_EQ(flat.high, 3);
}

}  // namespace
}  // namespace huddle::experiment
