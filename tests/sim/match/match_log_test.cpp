// The log's JSON Lines as a reader of docs/log.md sees them: what is written reads back, numbers
// are rounded as documented, and a broken or foreign log is refused with the line that breaks.
#include "sim/match/match_log.h"

#include <gtest/gtest.h>

#include <string>

namespace huddle::sim::match {
namespace {

LogHeader sample_header() {
  LogHeader h;
  h.seed = 18446744073709551615ULL;  // the largest seed survives the round trip
  h.profile = "legged";
  h.team_size = 2;
  h.half_seconds = 600;
  h.step_seconds = 0.01;
  h.state_rate = 10;
  for (int t = 0; t < 2; ++t) {
    h.teams[static_cast<std::size_t>(t)].team = t;
    h.teams[static_cast<std::size_t>(t)].name = t == 0 ? "a \"quoted\" name.play" : "b.play";
    h.teams[static_cast<std::size_t>(t)].ir_hash = "0123456789abcdef";
    h.teams[static_cast<std::size_t>(t)].scheme = "plays";
    h.teams[static_cast<std::size_t>(t)].team_size = 2;
    h.teams[static_cast<std::size_t>(t)].default_play = "P";
    h.teams[static_cast<std::size_t>(t)].plays = {"P", "Q"};
    h.teams[static_cast<std::size_t>(t)].roles = {"R"};
    h.teams[static_cast<std::size_t>(t)].regions = {{-1, -0.5, -0.7, 0.5}};
  }
  h.configuration_json = R"({"profile":"legged","seed":1})";
  return h;
}

LogState sample_state() {
  LogState s;
  s.time = 1.23;
  s.phase = "playing";
  s.half = 1;
  s.half_time_left = 598.77;
  s.game_time_left = 1198.77;
  s.score = {1, 0};
  s.ball = {0.123456789, -0.00001};
  LogRobot r;
  r.team = 0;
  r.number = 1;
  r.pose = {-2.5, 0.25, 3.14159265};
  r.belief = {-2.4, 0.3, 3.1};
  r.ball_belief = LogPoint{0.1, 0.0};
  r.play = "P";
  r.role = "R";
  r.action = "chase";
  r.leader = 1;
  s.robots.push_back(r);
  r.number = 2;
  r.active = false;
  r.ball_belief.reset();
  r.role = "";
  r.fallback = true;
  r.leader = -1;
  s.robots.push_back(r);
  return s;
}

TEST(MatchLogTest, EveryRecordReadsBackAsWritten) {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_header(sample_header());
  writer.write_state(sample_state());
  LogEvent e;
  e.time = 2.5;
  e.kind = "role_change";
  e.fields = {{"team", std::int64_t{0}},
              {"number", std::int64_t{2}},
              {"from", std::monostate{}},
              {"to", std::string("R")},
              {"until", 32.5},
              {"position", std::vector<double>{1.5, -0.25}},
              {"accepted", true}};
  writer.write_event(e);
  LogEnd end;
  end.time = 1260;
  end.score = {1, 0};
  end.ticks = 126000;
  end.physics_steps = 119000;
  end.finished = true;
  end.network[1].sent = 5;
  end.network[1].mean_latency = 0.05;
  writer.write_end(end);

  std::string error;
  const auto log = read_match_log(sink.text(), error);
  ASSERT_TRUE(log) << error;
  EXPECT_EQ(log->header.seed, 18446744073709551615ULL);
  EXPECT_EQ(log->header.teams[0].name, "a \"quoted\" name.play");
  EXPECT_EQ(log->header.teams[1].plays, (std::vector<std::string>{"P", "Q"}));
  EXPECT_EQ(log->header.configuration_json, R"({"profile":"legged","seed":1})");
  ASSERT_EQ(log->header.teams[1].regions.size(), 1u);
  EXPECT_DOUBLE_EQ(log->header.teams[1].regions[0].x0, -1);
  EXPECT_DOUBLE_EQ(log->header.teams[1].regions[0].y0, -0.5);
  EXPECT_DOUBLE_EQ(log->header.teams[1].regions[0].x1, -0.7);
  EXPECT_DOUBLE_EQ(log->header.teams[1].regions[0].y1, 0.5);
  ASSERT_EQ(log->states.size(), 1u);
  const LogState& s = log->states[0];
  EXPECT_EQ(s.phase, "playing");
  EXPECT_EQ(s.score, (std::array<int, 2>{1, 0}));
  EXPECT_DOUBLE_EQ(s.ball.x, 0.1235);  // rounded to 0.1 mm
  EXPECT_DOUBLE_EQ(s.ball.y, 0.0);     // and never written as -0
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_DOUBLE_EQ(s.robots[0].pose.heading, 3.1416);
  EXPECT_EQ(s.robots[0].action, "chase");
  ASSERT_TRUE(s.robots[0].ball_belief);
  EXPECT_FALSE(s.robots[1].ball_belief);
  EXPECT_FALSE(s.robots[1].active);
  EXPECT_TRUE(s.robots[1].fallback);
  EXPECT_EQ(s.robots[1].leader, -1);
  ASSERT_EQ(log->events.size(), 1u);
  const LogEvent& read = log->events[0];
  EXPECT_EQ(read.kind, "role_change");
  EXPECT_EQ(read.integer("number"), 2);
  EXPECT_EQ(read.text("from"), "");
  EXPECT_EQ(read.text("to"), "R");
  EXPECT_DOUBLE_EQ(read.number("until"), 32.5);
  EXPECT_TRUE(read.flag("accepted"));
  ASSERT_EQ(read.fields.size(), e.fields.size());
  for (std::size_t i = 0; i < e.fields.size(); ++i) EXPECT_EQ(read.fields[i].key, e.fields[i].key);
  ASSERT_TRUE(log->end);
  EXPECT_EQ(log->end->physics_steps, 119000);
  EXPECT_TRUE(log->end->finished);
  EXPECT_EQ(log->end->network[1].sent, 5);
}

TEST(MatchLogTest, HeaderTeamsCarryTheirRolesRegions) {
  StringLogSink sink;
  LogWriter(sink).write_header(sample_header());
  const std::string header = sink.text();
  const std::string region = R"({"x0":-1,"y0":-0.5,"x1":-0.7,"y1":0.5})";
  const std::string regions = R"(,"regions":[)" + region + "]";
  EXPECT_NE(header.find(R"("roles":["R"])" + regions + "}"), std::string::npos) << header;

  // A header written before it carried the regions still reads, with none.
  std::string old = header;
  for (std::size_t at; (at = old.find(regions)) != std::string::npos;) {
    old.erase(at, regions.size());
  }
  ASSERT_EQ(old.find("regions"), std::string::npos);
  std::string error;
  const auto log = read_match_log(old, error);
  ASSERT_TRUE(log) << error;
  EXPECT_EQ(log->header.teams[0].roles, (std::vector<std::string>{"R"}));
  EXPECT_TRUE(log->header.teams[0].regions.empty());

  // One region per role, each with its four numbers.
  std::string short_list = header;
  short_list.erase(short_list.find(region), region.size());
  EXPECT_FALSE(read_match_log(short_list, error));
  EXPECT_EQ(error, "line 1: `regions` must list one region per role");
  std::string no_y1 = header;
  no_y1.replace(no_y1.find(R"(,"y1":0.5})"), std::string_view(R"(,"y1":0.5})").size(), "}");
  EXPECT_FALSE(read_match_log(no_y1, error));
  EXPECT_EQ(error, "line 1: missing `y1`");
}

TEST(MatchLogTest, StateRecordsHaveTheDocumentedShape) {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_state(sample_state());
  EXPECT_EQ(sink.text(),
            R"({"type":"state","t":1.23,"phase":"playing","half":1,"half_left":598.77,)"
            R"("game_left":1198.77,"score":[1,0],"ball":[0.1235,0],"robots":[)"
            R"({"team":0,"number":1,"active":true,"pose":[-2.5,0.25,3.1416],)"
            R"("belief":[-2.4,0.3,3.1],"ball_belief":[0.1,0],"play":"P","role":"R",)"
            R"("action":"chase","fallback":false,"leader":1},)"
            R"({"team":0,"number":2,"active":false,"pose":[-2.5,0.25,3.1416],)"
            R"("belief":[-2.4,0.3,3.1],"ball_belief":null,"play":"P","role":"",)"
            R"("action":"chase","fallback":true,"leader":-1}]})"
            "\n");
}

TEST(MatchLogTest, ACutOffLogReadsWithoutItsEnd) {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_header(sample_header());
  writer.write_state(sample_state());
  std::string error;
  const auto log = read_match_log(sink.text(), error);
  ASSERT_TRUE(log) << error;
  EXPECT_FALSE(log->end);
  EXPECT_EQ(log->states.size(), 1u);
}

TEST(MatchLogTest, RefusesWhatIsNotAVersionOneLog) {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_header(sample_header());
  const std::string header = sink.text();
  std::string error;

  EXPECT_FALSE(read_match_log("", error));
  EXPECT_EQ(error, "empty log: no header");

  StringLogSink state_only;
  LogWriter(state_only).write_state(sample_state());
  EXPECT_FALSE(read_match_log(state_only.text(), error));
  EXPECT_EQ(error, "line 1: the first record must be the header");

  std::string v2 = header;
  v2.replace(v2.find("\"log_version\":1"), 15, "\"log_version\":2");
  EXPECT_FALSE(read_match_log(v2, error));
  EXPECT_NE(error.find("log_version 2 is not supported"), std::string::npos) << error;

  EXPECT_FALSE(read_match_log(header + "{\"type\":\"state\",\"t\":1}\n", error));
  EXPECT_EQ(error, "line 2: missing `phase`");

  EXPECT_FALSE(read_match_log(header + "{not json\n", error));
  EXPECT_EQ(error, "line 2: not valid JSON");

  EXPECT_FALSE(read_match_log(header + "{\"type\":\"lap\"}\n", error));
  EXPECT_EQ(error, "line 2: unknown record type `lap`");
}

TEST(MatchLogTest, HashIsFnv1a64InHex) {
  // The published FNV-1a 64 test vectors.
  EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64_hex("foobar"), "85944171f73967e8");
}

}  // namespace
}  // namespace huddle::sim::match
