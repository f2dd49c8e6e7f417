// The match itself, apart from how its log is written: pinned matches, each held against a trace
// a person can read and diff (testdata/traces/). Per second of match time the trace has the
// phase, the score, the ball, every robot's play, role and position (to the centimetre), and a
// digest of every tick of that second bit for bit; between them, every event as it happens. The
// same seed plays the same match, so a trace changes only when the simulation does; its diff
// then shows the second where the match first went another way.
//
// The pinned matches cover both profiles, the three schemes (plays, utility, greedy), every kind
// of fault and every kind of coach call. To re-record them after a change of the simulation made
// on purpose (review the diff before committing it):
//   UPDATE_MATCH_TRACES=1 build/dev/tests/sim/match/sim_match_test
//       --gtest_filter='MatchTraceTest.*'   (one command)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "match_test_support.h"
#include "sim/match/record_names.h"
#include "tests/golden_file.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;

// FNV-1a 64 over the exact bits of what a tick shows.
struct Digest {
  std::uint64_t hash = 1469598103934665603ull;
  void add(std::string_view text) {
    for (unsigned char c : text) {
      hash ^= c;
      hash *= 1099511628211ull;
    }
    hash ^= '\n';
    hash *= 1099511628211ull;
  }
  void add(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%a", value);
    add(text);
  }
  std::string hex8() const {
    char text[9];
    std::snprintf(text, sizeof text, "%08llx", static_cast<unsigned long long>(hash >> 32));
    return text;
  }
};

std::string fixed(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  std::string s = text;
  if (s == "-0.00" || s == "-0.000") s.erase(0, 1);  // a robot on the line, either side of it
  return s;
}

// One event as its log line says it, without the keys every event has: `@t kind {fields}`.
std::string event_line(const EventRecord& e) {
  StringLogSink sink;
  LogWriter(sink).write_event(e);
  nlohmann::ordered_json line = nlohmann::ordered_json::parse(sink.take());
  const std::string kind = line["event"];
  for (const char* key : {"type", "t", "event"}) line.erase(key);
  return "    @" + fixed(e.time, 3) + " " + kind + (line.empty() ? "" : " " + line.dump());
}

// A second of the match as the trace shows it: the state, then the digest of its ticks.
std::string second_line(const StateRecord& s, const Digest& ticks) {
  std::string out = fixed(s.time, 1) + " " + std::string(name(s.phase)) + " " +
                    std::to_string(s.score[0]) + ":" + std::to_string(s.score[1]) + " ball " +
                    fixed(s.ball.x, 2) + " " + fixed(s.ball.y, 2) + "  ticks " + ticks.hex8() +
                    "\n";
  for (int team = 0; team < 2; ++team) {
    out += team == 0 ? "  home" : "  away";
    for (const RobotRecord& r : s.robots) {
      if (r.team != team) continue;
      out += "  " + std::to_string(r.number) + " ";
      out += r.active ? (r.play.empty() ? "-" : r.play) + "/" + (r.role.empty() ? "-" : r.role)
                      : std::string(r.crashed ? "crashed" : "penalised");
      out += " " + fixed(r.pose.x, 2) + "," + fixed(r.pose.y, 2);
    }
    out += "\n";
  }
  return out;
}

void add_tick(Digest& digest, const Match& match) {
  const StateRecord s = match.state();
  digest.add(std::to_string(s.score[0]) + ":" + std::to_string(s.score[1]));
  digest.add(s.ball.x);
  digest.add(s.ball.y);
  for (const RobotRecord& r : s.robots) {
    digest.add(std::string(r.active ? "on " : "off ") + r.play + "/" + r.role);
    digest.add(r.pose.x);
    digest.add(r.pose.y);
    digest.add(r.pose.heading);
  }
}

// The trace of a whole match; `coach` is called after every tick and may call the coach's
// commands.
std::string trace(MatchConfig config, const std::string& title,
                  const std::function<void(Match&)>& coach = {}) {
  std::string out = "# " + title + "\n# seed " + std::to_string(config.seed) + ", " +
                    config.profile + ", halves of " + fixed(*config.half_seconds, 0) + " s\n";
  Match match(std::move(config));
  Digest ticks;
  double next_second = 0;
  while (!match.finished()) {
    match.tick();
    add_tick(ticks, match);
    for (const EventRecord& e : match.recent_events()) out += event_line(e) + "\n";
    if (match.time() >= next_second - 1e-9 || match.finished()) {
      out += second_line(match.state(), ticks);
      ticks = Digest{};
      next_second = std::floor(match.time() + 1e-9) + 1;
    }
    if (coach) coach(match);
  }
  return out;
}

// The pinned match of every kind of fault and coach call (match_test_support.h).
TEST(MatchTraceTest, LeggedPlaysAgainstUtilityWithFaultsAndCoachCalls) {
  const std::string text =
      trace(every_fault_config(),
            "cmpack_legged.play (plays) vs clockwork_orange_2002.play (utility); away outage "
            "2-3.5 s, home partition {1,2} 9-10 s, home leader crash at 3 s, away #3 penalised "
            "1.5 s for 2 s; away timeout at 5 s: force Intercept, a refused force, home weights "
            "and playbook, resume",
            CoachCallsAtFiveSeconds{});
  golden::expect_matches("tests/sim/match/testdata/traces/legged_faults_and_coach.trace", text,
                         "UPDATE_MATCH_TRACES");
}

// Midsize, Clockwork Orange 2001's utility against the greedy baseline with hysteresis, a
// penalty and a return.
TEST(MatchTraceTest, MidsizeUtilityAgainstGreedyWithAPenalty) {
  MatchConfig config =
      short_config("clockwork_orange_2001.play", "greedy_baseline.play", 8, "midsize");
  config.seed = 11;
  config.faults.robot_faults.push_back({physics::RobotId{0, 2}, 4.0, 3.0, false});
  const std::string text = trace(std::move(config),
                                 "clockwork_orange_2001.play (utility) vs greedy_baseline.play "
                                 "(greedy); home #2 penalised at 4 s for 3 s");
  golden::expect_matches("tests/sim/match/testdata/traces/midsize_utility_vs_greedy.trace", text,
                         "UPDATE_MATCH_TRACES");
}

// Legged, three a side: a playbook of plays with a halftime coach's new weights.
TEST(MatchTraceTest, LeggedThreeASideWithHalftimeWeights) {
  MatchConfig config = short_config("ball_advancement_switch.play", "ball_advancement_dmi.play", 8);
  config.seed = 3;
  bool coached = false;
  const std::string text =
      trace(std::move(config),
            "ball_advancement_switch.play vs ball_advancement_dmi.play (plays, three a side); home "
            "weights every play 3 at halftime",
            [&](Match& match) {
              if (coached || match.state().phase != referee::GamePhase::HalfTime) return;
              coached = true;
              EXPECT_TRUE(match.set_weights(0, every_play_weighted(match, 0, 3.0)).accepted);
            });
  golden::expect_matches("tests/sim/match/testdata/traces/legged_three_a_side.trace", text,
                         "UPDATE_MATCH_TRACES");
}

}  // namespace
}  // namespace huddle::sim::match
