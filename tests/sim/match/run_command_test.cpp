// `huddle run` as a user runs it: its exit codes, its errors and its summary.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "run_command_support.h"
#include "sim/match/match_log.h"
#include "sim/match/metrics.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;

TEST(RunCommandTest, HelpDescribesEveryFlag) {
  const CommandResult run = huddle("run --help", scratch_dir());
  EXPECT_EQ(run.exit_code, 0);
  for (const char* flag :
       {"--home", "--away", "--profile", "--seed", "--half-seconds", "--latency", "--jitter",
        "--loss", "--log", "--json", "--penalise", "--crash", "--crash-leader", "--radio-out",
        "--penalty-rate", "--crash-rate", "--faults"}) {
    EXPECT_NE(run.out.find(flag), std::string::npos) << flag;
  }
}

TEST(RunCommandTest, BadFlagsAreUsageErrors) {
  const auto dir = scratch_dir();
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"run --colour red", "huddle run: unknown option `--colour`"},
      {"run --seed -3", "huddle run: `--seed` needs a whole number >= 0, not `-3`"},
      {"run --loss 1.5", "huddle run: `--loss` needs a fraction from 0 to 1, not `1.5`"},
      {"run --profile underwater", "huddle run: `--profile` needs legged or midsize"},
      {"run --half-seconds", "huddle run: `--half-seconds` needs a value"},
      {"run plays/cmpack_legged.play", "unexpected argument `plays/cmpack_legged.play`"},
  };
  for (const auto& c : cases) {
    const CommandResult run = huddle(c.args, dir);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.args << ": " << run.err;
    EXPECT_EQ(run.out, "") << c.args;
  }
}

TEST(RunCommandTest, AnUnreadablePlaybookIsAnIoError) {
  const auto dir = scratch_dir();
  const CommandResult run = huddle("run --home no/such/file.play", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("huddle run: cannot read no/such/file.play: No such file or directory"),
            std::string::npos)
      << run.err;
}

TEST(RunCommandTest, APlaybookWithErrorsPrintsItsDiagnosticsAndExitsOne) {
  const auto dir = scratch_dir();
  const auto broken = dir / "broken.play";
  std::ofstream(broken) << "TEAM 4\nPLAY Lonely\n  ROLES 1 Golie\n";
  const CommandResult run = huddle("run --home " + broken.string(), dir);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(broken.string() + ":3:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("error["), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(RunCommandTest, PlaybooksOfDifferentSizesCannotMeet) {
  const CommandResult run = huddle("run --away plays/ball_advancement_dsi.play", scratch_dir());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("home TEAM 4, away TEAM 3"), std::string::npos) << run.err;
}

TEST(RunCommandTest, PlaysTheDefaultMatchAndWritesItsLog) {
  const auto dir = scratch_dir();
  const auto log_path = dir / "match.jsonl";
  const CommandResult run =
      huddle(std::string("run ") + kQuick + " --seed 4 --log " + log_path.string(), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_EQ(run.out.find("cmpack_legged.play (home) "), 0u) << run.out;
  for (const char* part :
       {"clockwork_orange_2001.play (away)", "seed 4", "time per play:", "time per role",
        "robot 4:", "role changes:", "time between role changes:", "oscillations",
        "fallback:", "leader changes:"}) {
    EXPECT_NE(run.out.find(part), std::string::npos) << part << "\n" << run.out;
  }
  std::string error;
  const auto log = read_match_log(read_text(log_path), error);
  ASSERT_TRUE(log) << error;
  EXPECT_EQ(log->header.seed, 4u);
  ASSERT_TRUE(log->end);
  EXPECT_TRUE(log->end->finished);

  // The same flags, the same log.
  const auto again = dir / "again.jsonl";
  ASSERT_EQ(
      huddle(std::string("run ") + kQuick + " --seed 4 --log " + again.string(), dir).exit_code, 0);
  EXPECT_TRUE(read_text(again) == read_text(log_path));
}

// The fault flags reach the match: its log's configuration holds them, the referee acts on them,
// and a fault file in the same words scripts the same match, byte for byte.
TEST(RunCommandTest, FaultFlagsAndAFaultFileScriptTheSameMatch) {
  const auto dir = scratch_dir();
  const std::string faults =
      " --penalise away:1@2.5+3 --crash home:2@2.2 --crash-leader away@2.8"
      " --radio-out home@2.1-4.5 --penalty-rate 0.5 --crash-rate 0.25";
  const auto flags_log = dir / "flags.jsonl";
  const CommandResult run =
      huddle(std::string("run ") + kQuick + faults + " --seed 3 --log " + flags_log.string(), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string error;
  const auto log = read_match_log(read_text(flags_log), error);
  ASSERT_TRUE(log) << error;
  const std::string& configuration = log->header.configuration_json;
  for (const char* part : {R"("random_penalty_rate":0.5)", R"("random_crash_rate":0.25)",
                           R"({"team":1,"number":1,"at":2.5,"duration":3,"for_good":false})",
                           R"({"team":0,"number":2,"at":2.2,"duration":0,"for_good":true})",
                           R"("network_outages":[{"team":0,"start":2.1,"end":4.5,"robots":[]}])",
                           R"("leader_crashes":[{"team":1,"at":2.8}])"}) {
    EXPECT_NE(configuration.find(part), std::string::npos) << part << "\n" << configuration;
  }
  bool crashed = false;
  bool penalised = false;
  bool outage = false;
  bool leader = false;
  for (const EventRecord& e : log->events) {
    const auto* crash = e.as<event::Crash>();
    crashed |= crash != nullptr && crash->team == 0 && crash->number == 2;
    const auto* penalty = e.as<event::Penalty>();
    penalised |= penalty != nullptr && penalty->team == 1 && penalty->number == 1;
    const auto* start = e.as<event::NetworkOutageStart>();
    outage |= start != nullptr && start->team == 0;
    const auto* leader_crash = e.as<event::LeaderCrash>();
    leader |= leader_crash != nullptr && leader_crash->team == 1;
  }
  EXPECT_TRUE(crashed);
  EXPECT_TRUE(penalised);
  EXPECT_TRUE(outage);
  EXPECT_TRUE(leader);

  const auto file = dir / "faults.txt";
  std::ofstream(file) << "# the same faults as the flags\n"
                         "penalise away:1@2.5+3\n"
                         "  crash   home:2@2.2   # the home team's number 2 for good\n"
                         "\n"
                         "crash-leader away@2.8\n"
                         "radio-out home@2.1-4.5\n"
                         "penalty-rate 0.5\n"
                         "crash-rate 0.25\n";
  const auto file_log = dir / "file.jsonl";
  ASSERT_EQ(huddle(std::string("run ") + kQuick + " --faults " + file.string() +
                       " --seed 3 --log " + file_log.string(),
                   dir)
                .exit_code,
            0);
  EXPECT_TRUE(read_text(file_log) == read_text(flags_log));
}

// The summary's lines, one by one, each matched whole against what it must say.
class SummaryReader {
 public:
  explicit SummaryReader(const std::string& text) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
  }
  // The next line, which must match `pattern` whole; its groups (empty on a mismatch).
  std::vector<std::string> next(const std::string& pattern) {
    if (at_ >= lines_.size()) {
      ADD_FAILURE() << "the summary ends before a line like " << pattern;
      return {};
    }
    const std::string& line = lines_[at_++];
    std::smatch match;
    if (!std::regex_match(line, match, std::regex(pattern))) {
      ADD_FAILURE() << "line " << at_ << " `" << line << "` is not like " << pattern;
      return {};
    }
    return {match.begin() + 1, match.end()};
  }
  bool done() const { return at_ == lines_.size(); }

 private:
  std::vector<std::string> lines_;
  std::size_t at_ = 0;
};

const std::string kNumber = "(-?[0-9]+(?:\\.[0-9]+)?)";

// A figure printed with `decimals` decimals is the metric rounded.
void expect_printed(const std::vector<std::string>& groups, std::size_t index, double value,
                    int decimals, const std::string& what) {
  ASSERT_LT(index, groups.size()) << what;
  EXPECT_NEAR(std::stod(groups[index]), value, 0.5 * std::pow(10.0, -decimals) + 1e-9) << what;
}

std::string escaped(const std::string& text) {
  return std::regex_replace(text, std::regex(R"([.()+*?\[\]{}|^$\\])"), R"(\$&)");
}

// Every figure of the text summary is the metrics of the match's own log, rounded as printed:
// the score, the clocks, and per team every play, robot, role and count.
TEST(RunCommandTest, TheSummarysFiguresAreTheMetricsOfItsLog) {
  const auto dir = scratch_dir();
  const auto log_path = dir / "match.jsonl";
  const CommandResult run =
      huddle(std::string("run ") + kEventful + " --log " + log_path.string(), dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::string error;
  const auto log = read_match_log(read_text(log_path), error);
  ASSERT_TRUE(log) << error;
  const MatchMetrics m = compute_metrics(*log);
  const auto& home = m.teams[0];
  const auto& away = m.teams[1];

  SummaryReader summary(run.out);
  std::vector<std::string> g = summary.next(
      escaped(home.name) + " \\(home\\) ([0-9]+) - ([0-9]+) " + escaped(away.name) + " \\(away\\)");
  ASSERT_EQ(g.size(), 2u) << run.out;
  EXPECT_EQ(std::stoi(g[0]), m.score[0]);
  EXPECT_EQ(std::stoi(g[1]), m.score[1]);
  g = summary.next("profile legged, 4 a side, seed 5: " + kNumber + " s of match time, " + kNumber +
                   " s of play");
  expect_printed(g, 0, m.match_seconds, 1, "match time");
  expect_printed(g, 1, m.played_seconds, 1, "time of play");
  for (const TeamMetrics& t : m.teams) {
    const std::string side = t.team == 0 ? "home" : "away";
    summary.next("");
    g = summary.next(side + ": " + escaped(t.name) + ", coordination " + t.scheme + ", ([0-9]+) " +
                     (t.goals == 1 ? "goal" : "goals"));
    ASSERT_EQ(g.size(), 1u) << run.out;
    EXPECT_EQ(std::stoi(g[0]), t.goals) << side;
    summary.next("  time per play:");
    for (const NamedTime& play : t.time_per_play) {
      const std::string name = play.name.empty() ? std::string(kNoneName) : play.name;
      g = summary.next("    " + escaped(name) + " +" + kNumber + " s +" + kNumber + " %");
      expect_printed(g, 0, play.seconds, 1, side + " " + name);
      expect_printed(g, 1, 100 * play.seconds / m.played_seconds, 1, side + " " + name + " %");
    }
    g = summary.next("  field players on the same play: " + kNumber + " % of the time of play");
    expect_printed(g, 0, 100 * t.strategy_agreement, 1, side + " agreement");
    summary.next("  time per role \\(s of play on the field\\):");
    for (const RobotMetrics& r : t.robots) {
      std::string roles;
      for (const NamedTime& role : r.time_per_role) {
        if (role.seconds <= 0) continue;
        roles += std::string(roles.empty() ? "" : ",") + " " +
                 escaped(role.name.empty() ? std::string(kNoneName) : role.name) + " " + kNumber;
      }
      if (roles.empty()) roles = " -";
      const std::string off = r.off_seconds > 0 ? "; off the field " + kNumber : "";
      const std::string robot = side + " robot " + std::to_string(r.number);
      g = summary.next("    robot " + std::to_string(r.number) + ":" + roles + off);
      std::size_t i = 0;
      for (const NamedTime& role : r.time_per_role) {
        if (role.seconds > 0) expect_printed(g, i++, role.seconds, 1, robot + " " + role.name);
      }
      if (r.off_seconds > 0) expect_printed(g, i, r.off_seconds, 1, robot + " off");
    }
    g = summary.next("  role changes: ([0-9]+) \\(" + kNumber + " per minute\\)");
    ASSERT_EQ(g.size(), 2u) << run.out;
    EXPECT_EQ(std::stoi(g[0]), t.role_changes) << side;
    expect_printed(g, 1, t.role_switches_per_minute, 2, side + " per minute");
    const Summary& b = t.between_role_changes;
    if (b.count == 0) {
      summary.next("  time between role changes: - \\(fewer than two changes per robot\\)");
    } else {
      g = summary.next("  time between role changes: " + kNumber + " \\+- " + kNumber +
                       " s of play \\(([0-9]+) intervals?\\)");
      ASSERT_EQ(g.size(), 3u) << run.out;
      expect_printed(g, 0, b.mean, 2, side + " mean");
      expect_printed(g, 1, b.stddev, 2, side + " stddev");
      EXPECT_EQ(std::stoi(g[2]), b.count) << side;
    }
    g = summary.next("  oscillations \\(A -> B -> A within 2 s of play\\): ([0-9]+), " + kNumber +
                     " % of ([0-9]+) changes after a change");
    ASSERT_EQ(g.size(), 3u) << run.out;
    EXPECT_EQ(std::stoi(g[0]), t.oscillations) << side;
    expect_printed(g, 1, 100 * t.oscillation_share, 1, side + " oscillation share");
    EXPECT_EQ(std::stoi(g[2]), b.count) << side;
    g = summary.next("  fallback: " + kNumber + " robot-seconds of play, ([0-9]+) times? entered");
    ASSERT_EQ(g.size(), 2u) << run.out;
    expect_printed(g, 0, t.fallback_seconds, 1, side + " fallback");
    EXPECT_EQ(std::stoi(g[1]), t.fallback_entries) << side;
    g = summary.next("  leader changes: ([0-9]+)");
    ASSERT_EQ(g.size(), 1u) << run.out;
    EXPECT_EQ(std::stoi(g[0]), t.leader_changes) << side;
    g = summary.next(
        "  radio: ([0-9]+) sent, ([0-9]+) delivered, ([0-9]+) lost, ([0-9]+) blacked "
        "out, mean latency " +
        kNumber + " s");
    ASSERT_EQ(g.size(), 5u) << run.out;
    EXPECT_EQ(std::stoll(g[0]), t.network.sent) << side;
    EXPECT_EQ(std::stoll(g[1]), t.network.delivered) << side;
    EXPECT_EQ(std::stoll(g[2]), t.network.lost) << side;
    EXPECT_EQ(std::stoll(g[3]), t.network.blacked_out) << side;
    expect_printed(g, 4, t.network.mean_latency, 3, side + " latency");
  }
  EXPECT_TRUE(summary.done()) << run.out;
  // The faults reached the figures: the summary is not checked on zeros alone.
  EXPECT_GT(home.robots[2].off_seconds, 5.0);
  EXPECT_GT(home.leader_changes, 0);
  EXPECT_GT(home.fallback_entries, 0);
  EXPECT_GT(away.between_role_changes.count, 1);
  EXPECT_GT(away.oscillations, 0);
}

// A fault for a robot the playbooks do not field is caught once the TEAM is known.
TEST(RunCommandTest, AFaultForARobotTheTeamDoesNotFieldIsAUsageError) {
  const CommandResult run =
      huddle(std::string("run ") + kQuick + " --crash away:5@1", scratch_dir());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("fault script: no robot 5 in the away team (TEAM 4)"), std::string::npos)
      << run.err;
  EXPECT_EQ(run.out, "");
}

}  // namespace
}  // namespace huddle::sim::match
