// The summary of hand-made trials: what is counted, left out, binned, shared and tested.
#include "experiment/summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "tests/experiment/sample_trials.h"

namespace huddle::experiment {
namespace {

using testing::ball_advancement;
using testing::ball_advancement_trials;

const MeasureSummary& measure(const ExperimentSummary& summary, const std::string& name) {
  for (const MeasureSummary& m : summary.measures) {
    if (m.info.name == name) return m;
  }
  throw std::logic_error("no measure " + name);
}

TEST(SummaryTest, AMissingScalarIsLeftOutAndCounted) {
  const ExperimentSummary summary = summarise(ball_advancement(), ball_advancement_trials());
  const MeasureSummary& completion = measure(summary, "completion_seconds");
  ASSERT_EQ(completion.configurations.size(), 3u);
  const ConfigurationMeasure& dsi = completion.configurations[0];
  EXPECT_EQ(dsi.configuration, "DSI");
  EXPECT_EQ(dsi.stats.description.n, 3);
  EXPECT_EQ(dsi.stats.missing, 0);
  EXPECT_DOUBLE_EQ(dsi.stats.description.mean, 31);
  EXPECT_DOUBLE_EQ(dsi.stats.description.stddev, 1);
  EXPECT_LT(dsi.stats.interval.low, 31);
  EXPECT_GT(dsi.stats.interval.high, 31);
  const ConfigurationMeasure& dmi = completion.configurations[1];
  EXPECT_EQ(dmi.configuration, "DMI");
  EXPECT_EQ(dmi.stats.description.n, 2);
  EXPECT_EQ(dmi.stats.missing, 1);
  EXPECT_DOUBLE_EQ(dmi.stats.description.mean, 36);
  EXPECT_EQ(dmi.stats.description.min, 35);
  EXPECT_EQ(dmi.stats.description.max, 37);
}

TEST(SummaryTest, ValuesThatAreNotFiniteCountAsMissing) {
  std::vector<TrialResult> trials = ball_advancement_trials();
  trials[0].values[0].scalar = std::numeric_limits<double>::quiet_NaN();
  const ExperimentSummary summary = summarise(ball_advancement(), trials);
  const ConfigurationMeasure& dsi = measure(summary, "completion_seconds").configurations[0];
  EXPECT_EQ(dsi.stats.description.n, 2);
  EXPECT_EQ(dsi.stats.missing, 1);
  EXPECT_DOUBLE_EQ(dsi.stats.description.mean, 31.5);
}

TEST(SummaryTest, ATrialWithoutTheMeasureIsMissingFromIt) {
  std::vector<TrialResult> trials = ball_advancement_trials();
  trials[1].values.clear();
  const ExperimentSummary summary = summarise(ball_advancement(), trials);
  EXPECT_EQ(measure(summary, "completion_seconds").configurations[0].stats.missing, 1);
  EXPECT_EQ(measure(summary, "between_role_changes").configurations[0].stats.missing, 2);
  EXPECT_EQ(measure(summary, "time_per_play").configurations[0].stats.missing, 1);
}

TEST(SummaryTest, SamplesArePooledOnBinsEveryConfigurationShares) {
  const ExperimentSummary summary = summarise(ball_advancement(), ball_advancement_trials());
  const MeasureSummary& between = measure(summary, "between_role_changes");
  // 0.5 … 9.99 in about five bins of a round width: [0, 2), [2, 4), …, [8, 10].
  EXPECT_EQ(between.bins.low, 0);
  EXPECT_EQ(between.bins.width, 2);
  EXPECT_EQ(between.bins.count, 5);
  EXPECT_EQ(between.configurations[0].histogram, (std::vector<int>{2, 1, 0, 0, 0}));
  EXPECT_EQ(between.configurations[1].histogram, (std::vector<int>{0, 0, 0, 1, 1}));
  EXPECT_EQ(between.configurations[2].histogram, (std::vector<int>{0, 0, 3, 0, 0}));
  const Description& dsi = between.configurations[0].stats.description;
  EXPECT_EQ(dsi.n, 3);
  EXPECT_NEAR(dsi.mean, (0.5 + 1.2 + 3.9) / 3, 1e-12);
  EXPECT_EQ(between.configurations[0].stats.missing, 1);  // the trial without a role change
}

TEST(SummaryTest, TheTopEdgeFallsInTheLastBin) {
  std::vector<TrialResult> trials = ball_advancement_trials();
  trials[0].values[1].samples = {0, 10};
  trials[3].values[1].samples = {};
  trials[4].values[1].samples = {};
  trials[6].values[1].samples = {};
  trials[7].values[1].samples = {};
  trials[1].values[1].samples = {};
  const ExperimentSummary summary = summarise(ball_advancement(), trials);
  const MeasureSummary& between = measure(summary, "between_role_changes");
  EXPECT_EQ(between.bins.width, 2);
  EXPECT_EQ(between.bins.count, 5);
  EXPECT_EQ(between.configurations[0].histogram, (std::vector<int>{1, 0, 0, 0, 1}));
  EXPECT_EQ(between.configurations[1].histogram, (std::vector<int>(5, 0)));
}

TEST(SummaryTest, ALongTailGoesInTheLastBinInsteadOfSqueezingTheRest) {
  std::vector<TrialResult> trials = ball_advancement_trials();
  // 300 samples from 0 to 2.99 s and one of 500 s: the bins reach the 99th percentile.
  std::vector<double> spells;
  for (int i = 0; i < 300; ++i) spells.push_back(i / 100.0);
  spells.push_back(500);
  trials[0].values[1].samples = spells;
  const ExperimentSummary summary = summarise(ball_advancement(), trials);
  const MeasureSummary& between = measure(summary, "between_role_changes");
  EXPECT_LE(between.bins.low + between.bins.width * between.bins.count, 10);
  const std::vector<int>& dsi = between.configurations[0].histogram;
  EXPECT_GE(dsi.size(), 5u);
  EXPECT_LT(dsi.front(), 150) << "most samples squeezed into the first bin";
  EXPECT_GE(dsi.back(), 1) << "the 500 s spell is in the last bin";
}

TEST(SummaryTest, BreakdownsAreTotalledWithTheirShares) {
  const ExperimentSummary summary = summarise(ball_advancement(), ball_advancement_trials());
  const MeasureSummary& plays = measure(summary, "time_per_play");
  EXPECT_TRUE(plays.tests.empty());
  const ConfigurationMeasure& switching = plays.configurations[2];
  EXPECT_EQ(switching.configuration, "switch");
  ASSERT_EQ(switching.breakdown.size(), 4u);
  EXPECT_EQ(switching.breakdown[2].name, "Regroup");  // switch's trial 1, before its trial 2
  EXPECT_EQ(switching.breakdown[3].name, "Kickoff");
  EXPECT_EQ(switching.breakdown[0].name, "DSI");
  EXPECT_DOUBLE_EQ(switching.breakdown[0].total, 51);
  EXPECT_DOUBLE_EQ(switching.breakdown[0].share, 51.0 / 99);
  EXPECT_DOUBLE_EQ(switching.breakdown[1].total, 48);
  EXPECT_DOUBLE_EQ(switching.breakdown_total, 99);
  const ConfigurationMeasure& dsi = plays.configurations[0];
  EXPECT_DOUBLE_EQ(dsi.breakdown[0].share, 1);
  EXPECT_DOUBLE_EQ(dsi.breakdown[1].share, 0);
}

TEST(SummaryTest, EndingsAreCountedInAFixedOrderWithZeros) {
  const ExperimentSummary summary = summarise(ball_advancement(), ball_advancement_trials());
  ASSERT_EQ(summary.endings.size(), 3u);
  const auto names = [](const ConfigurationEndings& row) {
    std::vector<std::string> out;
    for (const EndingCount& e : row.endings) out.push_back(e.ending);
    return out;
  };
  const std::vector<std::string> order{"goal", "back_line", "post", "time_limit"};
  for (const ConfigurationEndings& row : summary.endings) EXPECT_EQ(names(row), order);
  const ConfigurationEndings& dmi = summary.endings[1];
  EXPECT_EQ(dmi.configuration, "DMI");
  EXPECT_EQ(dmi.trials, 3);
  EXPECT_EQ(dmi.endings[0].count, 2);
  EXPECT_EQ(dmi.endings[2].count, 0);
  EXPECT_EQ(dmi.endings[3].count, 1);
}

TEST(SummaryTest, EveryPairIsTestedInTheExperimentsOrder) {
  const ExperimentSummary summary = summarise(ball_advancement(), ball_advancement_trials());
  const MeasureSummary& completion = measure(summary, "completion_seconds");
  ASSERT_EQ(completion.tests.size(), 3u);
  EXPECT_EQ(completion.tests[0].first, "DSI");
  EXPECT_EQ(completion.tests[0].second, "DMI");
  EXPECT_EQ(completion.tests[1].second, "switch");
  EXPECT_EQ(completion.tests[2].first, "DMI");
  const std::vector<double> dsi{30, 32, 31};
  const std::vector<double> dmi{35, 37};
  const TTest student = student_t_test(describe(dsi), describe(dmi));
  EXPECT_DOUBLE_EQ(completion.tests[0].student.t, student.t);
  EXPECT_DOUBLE_EQ(completion.tests[0].student.p, student.p);
  EXPECT_EQ(completion.tests[0].student.df, 3);
  EXPECT_LT(completion.tests[0].welch.t, 0);
  EXPECT_EQ(measure(summary, "between_role_changes").tests.size(), 3u);
}

TEST(SummaryTest, ASweepTestsOnlyThePairsThatDifferInOneThing) {
  const ExperimentInfo info = testing::network_sweep();
  std::vector<TrialResult> trials;
  for (std::size_t c = 0; c < info.configurations.size(); ++c) {
    trials.push_back(testing::trial(info.configurations[c].name, 0, "full_time",
                                    {testing::scalar("goals", static_cast<double>(c))}));
  }
  const ExperimentSummary summary = summarise(info, trials);
  std::vector<std::string> pairs;
  for (const PairwiseTest& t : summary.measures[0].tests) pairs.push_back(t.first + " " + t.second);
  // Two schemes on a 2 x 2 grid: per scheme the grid's four edges, and per cell the two schemes.
  EXPECT_EQ(
      pairs,
      (std::vector<std::string>{
          "plays/0/0 plays/0/0.5", "plays/0/0 plays/2/0", "plays/0/0 utility/0/0",
          "plays/0/0.5 plays/2/0.5", "plays/0/0.5 utility/0/0.5", "plays/2/0 plays/2/0.5",
          "plays/2/0 utility/2/0", "plays/2/0.5 utility/2/0.5", "utility/0/0 utility/0/0.5",
          "utility/0/0 utility/2/0", "utility/0/0.5 utility/2/0.5", "utility/2/0 utility/2/0.5"}));
}

TEST(SummaryTest, TheOrderTheTrialsFinishedInDoesNotMatter) {
  std::vector<TrialResult> shuffled = ball_advancement_trials();
  std::reverse(shuffled.begin(), shuffled.end());
  std::rotate(shuffled.begin(), shuffled.begin() + 4, shuffled.end());
  const ExperimentSummary in_order = summarise(ball_advancement(), ball_advancement_trials());
  const ExperimentSummary out_of_order = summarise(ball_advancement(), shuffled);
  const MeasureSummary& a = measure(in_order, "between_role_changes");
  const MeasureSummary& b = measure(out_of_order, "between_role_changes");
  for (std::size_t c = 0; c < a.configurations.size(); ++c) {
    EXPECT_EQ(a.configurations[c].histogram, b.configurations[c].histogram);
    EXPECT_EQ(a.configurations[c].stats.description.mean,
              b.configurations[c].stats.description.mean);
  }
}

TEST(SummaryTest, TrialsThatDoNotFitTheExperimentAreRefused) {
  std::vector<TrialResult> stranger = ball_advancement_trials();
  stranger[2].configuration = "DXI";
  try {
    summarise(ball_advancement(), stranger);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("`DXI`"), std::string::npos) << error.what();
  }
  std::vector<TrialResult> twice = ball_advancement_trials();
  twice[1].index = 0;
  EXPECT_THROW(summarise(ball_advancement(), twice), std::invalid_argument);
}

TEST(SummaryTest, NoTrialsGiveAnEmptySummary) {
  const ExperimentSummary summary = summarise(ball_advancement(), {});
  const MeasureSummary& between = measure(summary, "between_role_changes");
  EXPECT_EQ(between.bins.count, 0);
  EXPECT_EQ(between.configurations[0].stats.description.n, 0);
  EXPECT_EQ(between.tests[0].student.status, TestStatus::TooFew);
  EXPECT_TRUE(summary.endings[0].endings.empty());
}

// A league's weights: their mean per match over the trials, and per play the trials that ended
// with it heaviest, which the means alone would hide (here: one trial each way, means equal).
TEST(SummaryTest, WeightsAreAveragedPerMatchAndTheHeaviestAtTheEndCounted) {
  ExperimentInfo info;
  info.configurations.push_back({"adaptive", {}});
  info.configurations.push_back({"fixed", {}});
  const auto trial = [](int index, double first, double second) {
    TrialResult t;
    t.configuration = "adaptive";
    t.index = index;
    t.weights_by_match = {{{"Fortress", 1}, {"Hunt", 1}}, {{"Fortress", first}, {"Hunt", second}}};
    return t;
  };
  TrialResult fixed;
  fixed.configuration = "fixed";
  const ExperimentSummary summary =
      summarise(info, {trial(0, 0.5, 1.5), trial(1, 1.5, 0.5), trial(2, 0.4, 1.6), fixed});
  ASSERT_EQ(summary.weights.size(), 1u) << "a team that does not adapt has no weights";
  const WeightsTrajectory& w = summary.weights[0];
  EXPECT_EQ(w.configuration, "adaptive");
  EXPECT_EQ(w.trials, 3);
  EXPECT_EQ(w.plays, (std::vector<std::string>{"Fortress", "Hunt"}));
  ASSERT_EQ(w.mean.size(), 2u);
  EXPECT_DOUBLE_EQ(w.mean[0][0], 1);
  EXPECT_DOUBLE_EQ(w.mean[1][0], 0.8);
  EXPECT_DOUBLE_EQ(w.mean[1][1], 3.6 / 3);
  EXPECT_EQ(w.heaviest_at_end, (std::vector<int>{1, 2}));
}

}  // namespace
}  // namespace huddle::experiment
