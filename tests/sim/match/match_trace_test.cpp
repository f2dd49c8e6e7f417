// The match itself, apart from how its records are written: a digest of every tick's true
// positions, activity, plays, roles, score and events, held against a golden figure. The log's
// format may change (its own golden hash in match_test.cpp changes with it); this digest must
// not, unless the simulation does: the same seed plays the same match.
//
// The golden figure was recorded before the match records became typed (log version 1), from
// that code's snapshots and event lines; the records' redesign kept it. To re-record it after a
// change of the simulation made on purpose:
//   UPDATE_DETERMINISM_HASH=1 build/dev/tests/sim/match/sim_match_test
//       --gtest_filter='MatchTraceTest.*'   (one command)
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "match_test_support.h"
#include "sim/match/record_names.h"

namespace huddle::sim::match {
namespace {

using namespace testing_support;

const char* const kGoldenPath = HUDDLE_SOURCE_DIR "/tests/sim/match/testdata/match_trace_hash.txt";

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
  void add(double value) {  // bit for bit
    char text[32];
    std::snprintf(text, sizeof text, "%a", value);
    add(text);
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
  }
};

// An event as the log writes it. (Recorded from version 1 of the log, whose event lines were
// those of version 2 but for the name `halftime`, since `half_time`: the digest took the new name.)
// Keys added to an event since the digest was recorded are left out of it: a coach event's
// `refusal`.
std::string event_line(const EventRecord& e) {
  StringLogSink sink;
  LogWriter(sink).write_event(e);
  std::string line = sink.take();
  if (const auto* call = e.as<event::Coach>()) {
    const std::string added =
        std::string(",\"refusal\":") +
        (call->refusal ? "\"" + std::string(name(*call->refusal)) + "\"" : "null");
    if (const auto at = line.find(added); at != std::string::npos) line.erase(at, added.size());
  }
  return line;
}

// Every tick of a match with each kind of fault and of coach call, both schemes playing.
std::string trace_digest() {
  MatchConfig config = short_config("cmpack_legged.play", "clockwork_orange_2002.play", 8);
  config.faults.network_outages.push_back({1, 2.0, 3.5, {}});
  config.faults.network_outages.push_back({0, 9.0, 10.0, {1, 2}});
  config.faults.leader_crashes.push_back({0, 3.0});
  config.faults.robot_faults.push_back({physics::RobotId{1, 3}, 1.5, 2.0, false});
  Match match(std::move(config));
  Digest digest;
  bool coached = false;
  while (!match.finished()) {
    match.tick();
    const StateRecord s = match.state();
    digest.add(std::to_string(match.ticks()) + " " + std::to_string(s.score[0]) + ":" +
               std::to_string(s.score[1]));
    digest.add(s.ball.x);
    digest.add(s.ball.y);
    for (const RobotRecord& r : s.robots) {
      digest.add(std::to_string(r.team) + "/" + std::to_string(r.number) + " " +
                 (r.active ? "on " : "off ") + r.play + "/" + r.role);
      digest.add(r.pose.x);
      digest.add(r.pose.y);
      digest.add(r.pose.heading);
    }
    for (const EventRecord& e : match.recent_events()) digest.add(event_line(e));
    if (!coached && match.time() >= 5.0) {
      coached = true;
      EXPECT_TRUE(match.request_timeout(1).accepted);
      match.tick();
      EXPECT_TRUE(match.force_play(1, "Intercept").accepted);
      EXPECT_FALSE(match.force_play(1, "NoSuchPlay").accepted);
      match.tick();
      EXPECT_TRUE(match.set_weights(0, every_play_weighted(match, 0, 2.0)).accepted);
      EXPECT_TRUE(match.replace_playbook(0, compile_play("cmpack_legged.play")).accepted);
      for (int i = 0; i < 50; ++i) match.tick();
      EXPECT_TRUE(match.resume(1).accepted);
    }
  }
  return digest.hex();
}

TEST(MatchTraceTest, TheSameSeedPlaysTheSameMatchAsBefore) {
  const std::string hash = trace_digest();
  if (std::getenv("UPDATE_DETERMINISM_HASH") != nullptr) {
    std::ofstream(kGoldenPath) << hash << "\n";
    GTEST_SKIP() << "wrote " << kGoldenPath << ": " << hash;
  }
  std::ifstream in(kGoldenPath);
  std::string golden;
  in >> golden;
  ASSERT_FALSE(golden.empty()) << "no golden digest at " << kGoldenPath;
  EXPECT_EQ(hash, golden) << "the match changed: positions, activity, plays, roles, score or "
                             "events differ at some tick";
}

}  // namespace
}  // namespace huddle::sim::match
