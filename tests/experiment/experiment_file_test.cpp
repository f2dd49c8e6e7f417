// The experiment file as a user writes it: every shipped experiment reads, and each kind of
// mistake is reported once, at its file:line:col, with its code, and gives no experiment.
#include "experiment/experiment_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "experiment/trial.h"

namespace huddle::experiment {
namespace {

// Playbooks are named from the repository root, where the tests run.
ExperimentFileOutput read(const std::string& text, diag::SourceManager& sources) {
  return read_experiment_text(sources, "test.toml", text, "plays");
}

// "LINE:COL CODE message" of each problem, for exact comparisons.
std::vector<std::string> problems(const ExperimentFileOutput& out) {
  std::vector<std::string> lines;
  for (const diag::Diagnostic& d : out.problems) {
    lines.push_back(std::to_string(d.range.line) + ":" + std::to_string(d.range.column) + " " +
                    d.code + " " + d.message);
  }
  return lines;
}

bool has_problem(const std::vector<std::string>& problems, const std::string& prefix) {
  return std::any_of(problems.begin(), problems.end(),
                     [&](const std::string& line) { return line.starts_with(prefix); });
}

const std::string kHead =
    "title = \"t\"\n"
    "seed = 3\n"
    "trials = 2\n"
    "measures = [\"completion_seconds\"]\n";

TEST(ExperimentFileTest, EveryShippedExperimentReadsWithoutAProblem) {
  for (const char* name : {"ball_advancement", "role_stability", "network_sweep",
                           "adaptation_scouting", "adaptation"}) {
    diag::SourceManager sources;
    const ReadExperimentOutput out =
        read_experiment_file(sources, std::string("experiments/") + name + ".toml");
    ASSERT_FALSE(out.read_error) << *out.read_error;
    EXPECT_TRUE(out.output.experiment)
        << name << ": " << testing::PrintToString(problems(out.output));
  }
}

TEST(ExperimentFileTest, BallAdvancementDeclaresThePapersThreeConfigurationsAndTheirSetUp) {
  diag::SourceManager sources;
  const auto out = read_experiment_file(sources, "experiments/ball_advancement.toml");
  ASSERT_TRUE(out.output.experiment);
  const ExperimentSpec& spec = *out.output.experiment;
  EXPECT_EQ(spec.info.name, "ball_advancement");
  EXPECT_EQ(spec.info.trials, 40);
  EXPECT_DOUBLE_EQ(spec.info.confidence, 0.90);
  ASSERT_EQ(spec.configurations.size(), 3u);
  EXPECT_EQ(spec.configurations[0].info.name, "DSI");
  EXPECT_EQ(spec.configurations[2].info.name, "Switching");
  for (const ConfigurationSpec& c : spec.configurations) {
    ASSERT_TRUE(c.trial) << c.info.name;
    EXPECT_FALSE(c.trial->opponents);
    EXPECT_EQ(c.trial->start.size(), 3u);
    ASSERT_TRUE(c.teams[0].playbook);
    EXPECT_EQ(c.teams[0].playbook->team_size, 3);
    EXPECT_FALSE(c.teams[1].playbook);  // no opponents, no away playbook
  }
  EXPECT_EQ(spec.configurations[2].schedule.alternate.size(), 2u);
  EXPECT_DOUBLE_EQ(spec.configurations[2].schedule.alternate_every, 5);
}

TEST(ExperimentFileTest, ASweepPlaysEveryConfigurationAtEveryCombinationFirstAxisSlowest) {
  diag::SourceManager sources;
  const auto out = read(kHead +
                            "[defaults]\naway = \"clockwork_orange_2001.play\"\n"
                            "[sweep]\nlatency = [0, 1]\nloss = [0, 0.5, 0.25]\n"
                            "[configuration.a]\nhome = \"cmpack_legged.play\"\n"
                            "[configuration.b]\nhome = \"greedy_baseline.play\"\n",
                        sources);
  ASSERT_TRUE(out.experiment) << testing::PrintToString(problems(out));
  const auto& c = out.experiment->configurations;
  ASSERT_EQ(c.size(), 12u);
  EXPECT_EQ(c[0].info.name, "a latency=0 loss=0");
  EXPECT_EQ(c[1].info.name, "a latency=0 loss=0.5");
  EXPECT_EQ(c[3].info.name, "a latency=1 loss=0");
  EXPECT_EQ(c[6].info.name, "b latency=0 loss=0");
  EXPECT_DOUBLE_EQ(*c[5].options.latency, 1);
  EXPECT_DOUBLE_EQ(*c[5].options.loss, 0.25);
  EXPECT_EQ(out.experiment->info.sweep_axes, (std::vector<std::string>{"latency", "loss"}));
  // The parameters: the configuration's own keys, then the sweep's.
  ASSERT_EQ(c[5].info.parameters.size(), 3u);
  EXPECT_EQ(c[5].info.parameters[0].name, "home");
  EXPECT_EQ(c[5].info.parameters[2].value, "0.25");
}

TEST(ExperimentFileTest, EachMistakeIsReportedAtItsPlaceWithItsCode) {
  diag::SourceManager sources;
  const auto out = read(
      "title = \"t\"\n"
      "seed = 3\n"
      "trials = 0\n"                                      // 3: out of range
      "measures = [\"completion_seconds\", \"speed\"]\n"  // 4: unknown measure
      "colour = \"red\"\n"                                // 5: unknown key
      "[defaults]\n"
      "loss = \"high\"\n"  // 7: wrong type
      "latency = -1\n"     // 8: out of range
      "[configuration.a]\n"
      "home = \"no_such.play\"\n"  // 10: unreadable playbook
      "[configuration.b]\n"
      "home = \"ball_advancement_switch.play\"\n"
      "force = [[3, \"Attack\"]]\n"  // 13: unknown play
      "ball = [0, 0]\n"              // 14: a trial key in a match
      "[plots]\n",                   // 15: unknown table
      sources);
  EXPECT_FALSE(out.experiment);
  const std::vector<std::string> got = problems(out);
  auto has = [&](const std::string& prefix) { return has_problem(got, prefix); };
  EXPECT_TRUE(has("3:10 EX203 `trials` must be a whole number from 1 to 100000, not 0"));
  EXPECT_TRUE(has("4:35 EX205 unknown measure `speed`"));
  EXPECT_TRUE(has("5:1 EX201 unknown key `colour` in the experiment"));
  EXPECT_TRUE(has("7:8 EX202 `loss` must be a number, not a string"));
  EXPECT_TRUE(has("8:11 EX203 `latency` must be >= 0 (s), not -1"));
  EXPECT_TRUE(has("10:8 EX301 cannot read plays/no_such.play"));
  EXPECT_TRUE(has("13:14 EX206 unknown play `Attack` in the home playbook"));
  EXPECT_TRUE(has("14:1 EX203 `ball` sets up a trial, but `b` is a match: add `trial = true`"));
  EXPECT_TRUE(has("15:1 EX207 unknown table `[plots]`"));
  // The defaults' problems are the same for both configurations: reported once.
  EXPECT_EQ(std::count_if(got.begin(), got.end(),
                          [](const std::string& l) { return l.starts_with("7:8 "); }),
            1);
}

TEST(ExperimentFileTest, SyntaxErrorsSayWhatWasExpectedAndReadingGoesOn) {
  diag::SourceManager sources;
  const auto out = read(kHead +
                            "seed 4\n"            // 5: no `=`
                            "title = \"open\n"    // 6: unclosed string
                            "trials = [1, 2\n"    // 7: unclosed array
                            "[configuration.a\n"  // 8: read as the array's next item
                            "trials = 1 2\n",     // 9: junk after the value
                        sources);
  EXPECT_FALSE(out.experiment);
  const std::vector<std::string> got = problems(out);
  // Line 7's array is not closed, so it runs on into line 8, where `[` is no value.
  EXPECT_EQ(got,
            (std::vector<std::string>{"5:6 EX101 expected `=` after the key `seed`, found `4`",
                                      "6:9 EX101 this string has no closing `\"` on its line",
                                      "8:1 EX101 expected `,` or `]` in this array, found `[`",
                                      "9:1 EX102 key `trials` is given twice",
                                      "9:12 EX101 expected the end of the line, found `2`",
                                      "1:1 EX204 the experiment has no `[configuration.NAME]`"}));
}

TEST(ExperimentFileTest, ATrialWithoutOpponentsNeedsNoAwayPlaybookButAMatchDoes) {
  diag::SourceManager sources;
  const auto trial = read(kHead +
                              "[configuration.t]\ntrial = true\nhome = "
                              "\"ball_advancement_dsi.play\"\n",
                          sources);
  EXPECT_TRUE(trial.experiment) << testing::PrintToString(problems(trial));
  const auto match = read(kHead + "[configuration.m]\nhome = \"cmpack_legged.play\"\n", sources);
  EXPECT_FALSE(match.experiment);
  EXPECT_EQ(problems(match),
            (std::vector<std::string>{"5:1 EX204 configuration `m` names no `away` playbook"}));
}

TEST(ExperimentFileTest, APlaybookWithErrorsIsReportedWithItsOwnDiagnostics) {
  diag::SourceManager sources;
  const auto out = read(kHead +
                            "[configuration.a]\ntrial = true\nhome = \"../tests/compiler/"
                            "testdata/sema/unknown_role.play\"\n",
                        sources);
  EXPECT_FALSE(out.experiment);
  ASSERT_GE(out.problems.size(), 2u);
  EXPECT_EQ(out.problems[0].code, "EX301");
  EXPECT_TRUE(out.problems[1].code.starts_with("PB")) << out.problems[1].code;
}

TEST(ExperimentFileTest, EveryMeasureHasAKindAUnitWordAndADescription) {
  const auto measures = known_measures();
  EXPECT_GE(measures.size(), 20u);
  for (const MeasureInfo& m : measures) EXPECT_FALSE(m.description.empty()) << m.name;
  EXPECT_TRUE(std::any_of(measures.begin(), measures.end(), [](const MeasureInfo& m) {
    return m.name == "away.time_per_play" && m.kind == MeasureKind::Breakdown;
  }));
}

// A match between the two example playbooks (TEAM 4 each), its faults as the test gives them.
const std::string kFaultsMatch = kHead +
                                 "[defaults]\n"
                                 "home = \"cmpack_legged.play\"\n"
                                 "away = \"clockwork_orange_2001.play\"\n"
                                 "[configuration.a]\n";

TEST(ExperimentFileTest, FaultsAreAFaultFilesLinesAndAConfigurationsReplaceTheDefaults) {
  diag::SourceManager sources;
  const auto out = read(kHead +
                            "[defaults]\n"
                            "home = \"cmpack_legged.play\"\n"
                            "away = \"clockwork_orange_2001.play\"\n"
                            "faults = [\"crash home:1@5\"]\n"
                            "[configuration.a]\n"
                            "faults = [\"crash away:3@120\", \"radio-out home@30-60\",\n"
                            "          \"penalise home:2@60+30\", \"crash-leader away@200\",\n"
                            "          \"penalty-rate 0.5\"]\n"
                            "[configuration.b]\n",
                        sources);
  ASSERT_TRUE(out.experiment) << testing::PrintToString(problems(out));
  const auto& a = out.experiment->configurations[0].options;
  ASSERT_EQ(a.faults.robot_faults.size(), 2u);  // the defaults' crash replaced
  EXPECT_EQ(a.faults.robot_faults[0].robot, (sim::physics::RobotId{1, 3}));
  EXPECT_DOUBLE_EQ(a.faults.robot_faults[0].at, 120);
  EXPECT_TRUE(a.faults.robot_faults[0].for_good);
  EXPECT_EQ(a.faults.robot_faults[1].robot, (sim::physics::RobotId{0, 2}));
  EXPECT_DOUBLE_EQ(a.faults.robot_faults[1].duration, 30);
  EXPECT_FALSE(a.faults.robot_faults[1].for_good);
  ASSERT_EQ(a.faults.network_outages.size(), 1u);
  EXPECT_EQ(a.faults.network_outages[0].team, 0);
  EXPECT_DOUBLE_EQ(a.faults.network_outages[0].start, 30);
  EXPECT_DOUBLE_EQ(a.faults.network_outages[0].end, 60);
  ASSERT_EQ(a.faults.leader_crashes.size(), 1u);
  EXPECT_EQ(a.faults.leader_crashes[0].team, 1);
  EXPECT_EQ(a.penalty_rate, 0.5);
  const auto& b = out.experiment->configurations[1].options;  // the defaults' alone
  ASSERT_EQ(b.faults.robot_faults.size(), 1u);
  EXPECT_EQ(b.faults.robot_faults[0].robot, (sim::physics::RobotId{0, 1}));
  EXPECT_FALSE(b.penalty_rate);
}

TEST(ExperimentFileTest, EachBadFaultIsReportedAtItsItemWithTheFormItNeeds) {
  diag::SourceManager sources;
  const auto out =
      read(kFaultsMatch +
               "faults = [\"crash away:3@120\", \"crash away:3\", \"explode home:1@3\",\n"  // 9
               "  \"crash home:2@10 away:1@5\", \"radio-out home@60-30\", \"\", 3,\n"       // 10
               "  \"penalty-rate often\"]\n"                                                // 11
               "[configuration.b]\n"
               "faults = \"crash away:3@120\"\n",  // 13: not an array
           sources);
  EXPECT_FALSE(out.experiment);
  const std::string numbers = "TEAM home or away, NUMBER 1 to 6";
  EXPECT_EQ(problems(out),
            (std::vector<std::string>{
                "9:31 EX203 `faults`: `crash` needs TEAM:NUMBER@SECONDS, " + numbers +
                    " (e.g. away:3@120), not `away:3`",
                "9:47 EX203 `faults`: unknown fault `explode` (the faults: penalise, crash, "
                "crash-leader, radio-out, penalty-rate, crash-rate)",
                "10:3 EX203 `faults`: `crash` needs one value",
                "10:31 EX203 `faults`: `radio-out` needs TEAM@FROM-TO, TEAM home or away, FROM < "
                "TO seconds (e.g. away@100-130), not `home@60-30`",
                "10:55 EX203 `faults`: no fault: a fault is its word and its value (the faults: "
                "penalise, crash, crash-leader, radio-out, penalty-rate, crash-rate)",
                "10:59 EX202 `faults` must be a string, not a number",
                "11:3 EX203 `faults`: `penalty-rate` needs a rate per robot per minute of play "
                ">= 0, not `often`",
                "13:10 EX202 `faults` must be an array of faults, each \"WORD VALUE\" (e.g. "
                "\"crash away:3@120\"), not a string",
            }));
}

TEST(ExperimentFileTest, AFaultOnARobotBeyondItsTeamIsReportedAtItsItem) {
  diag::SourceManager sources;
  const auto match =
      read(kFaultsMatch + "faults = [\"crash home:1@3\", \"penalise away:5@10\"]\n", sources);
  EXPECT_FALSE(match.experiment);
  EXPECT_EQ(problems(match),
            (std::vector<std::string>{"9:29 EX203 `faults`: no robot 5 in the away team: "
                                      "`clockwork_orange_2001.play` fields TEAM 4"}));
  const auto trial = read(kHead +
                              "[configuration.t]\n"
                              "trial = true\n"
                              "home = \"ball_advancement_dsi.play\"\n"
                              "faults = [\"crash away:1@3\"]\n",
                          sources);
  EXPECT_FALSE(trial.experiment);
  EXPECT_EQ(problems(trial), (std::vector<std::string>{
                                 "8:11 EX203 `faults`: the away team fields no robot in a trial "
                                 "without opponents"}));
}

TEST(ExperimentFileTest, FaultsCannotBeSwept) {
  diag::SourceManager sources;
  const auto out =
      read(kFaultsMatch + "[sweep]\nfaults = [\"crash home:1@3\", \"crash home:2@3\"]\n", sources);
  EXPECT_FALSE(out.experiment);
  EXPECT_EQ(problems(out),
            (std::vector<std::string>{"10:1 EX203 `faults` cannot be swept: give each set of "
                                      "faults its own `[configuration.NAME]`"}));
}

// The file's crash reaches the trial: a robot crashed at 1 s plays no more, so the team's
// robot-seconds of play (the sum of its time per role) fall by what the crash took.
TEST(ExperimentFileTest, ACrashInTheFileTakesItsRobotOutOfTheTrial) {
  diag::SourceManager sources;
  const auto out = read(
      "title = \"t\"\nseed = 3\ntrials = 1\n"
      "measures = [\"home.time_per_role\"]\n"
      "[defaults]\n"
      "trial = true\n"
      "home = \"ball_advancement_dsi.play\"\n"
      "ball = [-0.55, 0.3]\n"
      "start = [[1, -0.85, 0.0, 0.0], [2, -0.6, -0.5, 0.0], [3, -0.3, 0.55, 0]]\n"
      "time_limit = 3\n"
      "[configuration.whole]\n"
      "[configuration.crash]\n"
      "faults = [\"crash home:2@1\"]\n",
      sources);
  ASSERT_TRUE(out.experiment) << testing::PrintToString(problems(out));
  std::vector<double> robot_seconds;
  for (std::size_t configuration = 0; configuration < 2; ++configuration) {
    const auto trial = run_trial(*out.experiment, configuration, 0);
    ASSERT_TRUE(trial);
    ASSERT_EQ(trial->ending, "time_limit");
    double sum = 0;
    for (const NamedValue& role : trial->values.at(0).breakdown) sum += role.value;
    robot_seconds.push_back(sum);
  }
  EXPECT_NEAR(robot_seconds[0], 3 * 3.0, 0.2);
  EXPECT_NEAR(robot_seconds[1], 3 * 3.0 - 2.0, 0.2);  // robot 2 out for the last 2 s
}

// A league's measures are its matches' means, the `late.` ones over its later half only, and it
// records the learnt weights after each match: a league of two starts with the one-match
// trial's match (the same seed), so its second match's goal difference is what the league
// adds to the first's, and it is the late measure alone.
TEST(ExperimentFileTest, ALeaguesMeasuresAreItsMatchesMeansAndLateOnesItsLaterHalfs) {
  const std::string text =
      "title = \"t\"\nseed = 5\ntrials = 1\n"
      "measures = [\"goal_difference\", \"late.goal_difference\", \"home.goals\"]\n"
      "[defaults]\n"
      "home = \"adaptation.play\"\n"
      "away = \"opponent_highpress.play\"\n"
      "profile = \"legged\"\n"
      "half_seconds = 40\n"
      "halftime_seconds = 0\n"
      "[configuration.one]\n"
      "[configuration.two]\n"
      "league = 2\n";
  diag::SourceManager sources;
  const auto out = read(text, sources);
  ASSERT_TRUE(out.experiment) << testing::PrintToString(problems(out));
  const auto one = run_trial(*out.experiment, 0, 0);
  const auto two = run_trial(*out.experiment, 1, 0);
  ASSERT_TRUE(one && two);
  const double first = *one->values.at(0).scalar;
  EXPECT_EQ(*one->values.at(1).scalar, first) << "one match: late is the match's own";
  const double second = *two->values.at(1).scalar;
  EXPECT_DOUBLE_EQ(*two->values.at(0).scalar, (first + second) / 2);
  EXPECT_EQ(two->values.at(1).measure, "late.goal_difference");
  EXPECT_GT(two->seconds, one->seconds);
  ASSERT_EQ(two->weights_by_match.size(), 2u);
  ASSERT_EQ(two->weights_by_match[0].size(), 3u);
  EXPECT_EQ(two->weights_by_match[0][0].name, "Fortress");
  // Goals for and against came (high press: both teams score) and moved the weights off 1.
  double moved = 0;
  for (const NamedValue& w : two->weights_by_match[1]) moved += std::abs(w.value - 1);
  EXPECT_GT(moved, 0.01);
}

// Whatever the bytes, the file is read without a crash or a throw: every prefix of a real
// experiment file, and copies with bytes replaced (a fixed seed), give problems or an experiment.
TEST(ExperimentFileTest, AnyBytesGiveProblemsNeverACrash) {
  std::string error;
  const std::string text = *diag::read_file("experiments/network_sweep.toml", error) +
                           "\n[x]\ny = [[[[[[[[[1]]]]]]]]]\n";
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return state >> 33;
  };
  const std::string alphabet = "[]=\"\\,.#\n \t-+e0123456789abcxyz\xff\xc3";
  for (int round = 0; round < 300; ++round) {
    std::string variant = text.substr(0, next() % (text.size() + 1));
    for (int k = 0; k < 4 && !variant.empty(); ++k) {
      variant[next() % variant.size()] = alphabet[next() % alphabet.size()];
    }
    diag::SourceManager sources;
    ExperimentFileOutput out;
    EXPECT_NO_THROW(out = read_experiment_text(sources, "fuzz.toml", variant, "experiments"));
    EXPECT_TRUE(out.experiment.has_value() || !out.problems.empty());
  }
}

}  // namespace
}  // namespace huddle::experiment
