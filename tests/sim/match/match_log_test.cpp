// The log's JSON Lines as a reader of docs/log.md sees them: what is written reads back, numbers
// are rounded as documented, and a broken or foreign log is refused with the line that breaks.
#include "sim/match/match_log.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "sim/match/record_names.h"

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

StateRecord sample_state() {
  StateRecord s;
  s.time = 1.23;
  s.phase = referee::GamePhase::Playing;
  s.half = 1;
  s.half_left = 598.77;
  s.game_left = 1198.77;
  s.score = {1, 0};
  s.ball = {0.123456789, -0.00001};
  RobotRecord r;
  r.team = 0;
  r.number = 1;
  r.pose = {-2.5, 0.25, 3.14159265};
  r.belief = {-2.4, 0.3, 3.1};
  r.ball_belief = Point{0.1, 0.0};
  r.play = "P";
  r.role = "R";
  r.action = behavior::ActionType::Chase;
  r.leader = 1;
  s.robots.push_back(r);
  r.number = 2;
  r.active = false;
  r.penalised = true;
  r.ball_belief.reset();
  r.role = "";
  r.fallback = true;
  r.leader.reset();
  s.robots.push_back(r);
  s.teams[0].playbook = "a.play";
  s.teams[0].play = "P";
  s.teams[0].leader = 1;
  s.teams[0].fallback = {2};
  s.teams[0].network.delivered = 7;
  s.teams[0].network.last_delivery = 1.2;
  s.teams[1].team = 1;
  s.teams[1].playbook = "b.play";
  s.teams[1].timeout_used = true;
  return s;
}

// One event of every kind, each field away from its default.
std::vector<EventRecord> every_kind_of_event() {
  std::vector<EventRecord> events;
  const auto add = [&](auto e) { events.push_back({2.5 + 0.25 * events.size(), std::move(e)}); };
  event::RoleChange role;
  role.team = 1;
  role.number = 2;
  role.to = "R";
  role.reason = coord::Reason::TeamChanged;
  add(role);
  event::PlayChange play;
  play.from = "P";
  play.to = "Q";
  play.reason = coord::Reason::NoLongerApplicable;
  add(play);
  add(event::FallbackEntered{0, 3, "Q", "P", coord::Reason::Fallback});
  add(event::FallbackLeft{1, 4, "P", "Q", coord::Reason::Recovered});
  add(event::ForbidHeld{0, 1, "P", "Q", coord::Reason::Forbidden});
  add(event::LeaderChange{1, 3, 1, std::nullopt, coord::Reason::Takeover});
  add(event::TeamLeaderChange{1, std::nullopt, 2});
  add(event::LeadersSplit{0, {1, 3}});
  add(event::LeadersMerged{0, 1});
  add(event::LeaderCrash{1, 2, CrashRule::LowestActive});
  add(event::LeaderCrash{0, std::nullopt, std::nullopt});
  event::Coach force;
  force.team = 1;
  force.action = CoachAction::ForcePlay;
  force.play = "Q";
  force.hold = 12.5;
  force.scheduled = true;
  force.accepted = true;
  add(force);
  event::Coach weights;
  weights.action = CoachAction::SetWeights;
  weights.weights = {1, 2.5};
  weights.refusal = CoachRefusal::NotAllowed;
  weights.reason = "strategy changes are allowed only at halftime or during a timeout";
  add(weights);
  event::Coach replace;
  replace.action = CoachAction::ReplacePlaybook;
  replace.playbook = "c.play";
  replace.ir_hash = "0123456789abcdef";
  replace.accepted = true;
  add(replace);
  add(event::Goal{1, {0, 1}, {3.0, -0.1}});
  add(event::OutOfPlay{std::nullopt, {1.0, 2.0}});
  add(event::Restart{referee::RestartKind::CornerKick, 0, {3.0, 2.0}});
  add(event::BallDropped{{0.5, 0.5}});
  add(event::Penalty{1, 4, referee::RemovalReason::IllegalDefender, 32.5});
  add(event::Return{1, 4, {0, -2}});
  add(event::Crash{0, 2, referee::RemovalReason::Requested});
  add(event::Timeout{1});
  add(event::Resume{1});
  add(event::HalfTime{});
  add(event::SecondHalf{});
  add(event::FullTime{});
  add(event::NetworkOutageStart{0});
  add(event::NetworkOutageEnd{0});
  add(event::TrialEnd{referee::TrialEndingKind::BackLine});
  return events;
}

std::string written(const std::vector<EventRecord>& events) {
  StringLogSink sink;
  LogWriter writer(sink);
  for (const EventRecord& e : events) writer.write_event(e);
  return sink.take();
}

TEST(MatchLogTest, EveryRecordReadsBackAsWritten) {
  StringLogSink sink;
  LogWriter writer(sink);
  writer.write_header(sample_header());
  writer.write_state(sample_state());
  const std::vector<EventRecord> events = every_kind_of_event();
  for (const EventRecord& e : events) writer.write_event(e);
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
  const StateRecord& s = log->states[0];
  EXPECT_EQ(s.phase, referee::GamePhase::Playing);
  EXPECT_EQ(s.score, (std::array<int, 2>{1, 0}));
  EXPECT_DOUBLE_EQ(s.ball.x, 0.1235);  // rounded to 0.1 mm
  EXPECT_DOUBLE_EQ(s.ball.y, 0.0);     // and never written as -0
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_DOUBLE_EQ(s.robots[0].pose.heading, 3.1416);
  EXPECT_EQ(s.robots[0].action, behavior::ActionType::Chase);
  ASSERT_TRUE(s.robots[0].ball_belief);
  EXPECT_FALSE(s.robots[1].ball_belief);
  EXPECT_FALSE(s.robots[1].active);
  EXPECT_TRUE(s.robots[1].penalised);
  EXPECT_TRUE(s.robots[1].fallback);
  EXPECT_EQ(s.robots[1].role, "");
  EXPECT_FALSE(s.robots[1].leader);
  EXPECT_EQ(s.teams[0].fallback, (std::vector<int>{2}));
  EXPECT_EQ(s.teams[0].network.last_delivery, 1.2);
  EXPECT_FALSE(s.teams[1].network.last_delivery);
  EXPECT_TRUE(s.teams[1].timeout_used);
  // Every kind of event reads back to the same record: written again, the same text.
  ASSERT_EQ(log->events.size(), events.size());
  EXPECT_EQ(written(log->events), written(events));
  const auto* role = log->events[0].as<event::RoleChange>();
  ASSERT_NE(role, nullptr);
  EXPECT_EQ(role->number, 2);
  EXPECT_EQ(role->from, "");
  EXPECT_EQ(role->reason, coord::Reason::TeamChanged);
  const auto* force = log->events[11].as<event::Coach>();
  ASSERT_NE(force, nullptr);
  EXPECT_EQ(force->hold, 12.5);
  ASSERT_TRUE(log->end);
  EXPECT_EQ(log->end->physics_steps, 119000);
  EXPECT_TRUE(log->end->finished);
  EXPECT_EQ(log->end->network[1].sent, 5);
}

TEST(MatchLogTest, EventsHaveTheDocumentedShape) {
  const std::vector<EventRecord> events = every_kind_of_event();
  const std::string text = written(events);
  EXPECT_NE(text.find(R"({"type":"event","t":2.5,"event":"role_change","team":1,"number":2,)"
                      R"("from":null,"to":"R","reason":"team-changed"})"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(R"("event":"coach","team":1,"action":"force_play","play":"Q","hold":12.5,)"
                      R"("scheduled":true,"accepted":true,"refusal":null,"reason":null})"),
            std::string::npos);
  EXPECT_NE(text.find(R"("event":"coach","team":0,"action":"set_weights","weights":[1,2.5],)"
                      R"("scheduled":false,"accepted":false,"refusal":"not_allowed",)"
                      R"("reason":"strategy changes)"),
            std::string::npos);
  EXPECT_NE(text.find(R"("event":"trial_end","ending":"back_line"})"), std::string::npos);
  EXPECT_NE(text.find(R"("event":"leaders_split","team":0,"leaders":[1,3]})"), std::string::npos);
  EXPECT_NE(text.find(R"("event":"leader_crash","team":0,"number":null,"rule":null})"),
            std::string::npos);
  EXPECT_NE(text.find(R"("event":"restart","restart":"corner_kick","team":0,"position":[3,2]})"),
            std::string::npos);
  EXPECT_NE(text.find(R"("event":"half_time"})"), std::string::npos);
}

TEST(MatchLogTest, TextThatIsNotUtf8IsWrittenAsReplacementCharacters) {
  event::Coach call;
  call.action = CoachAction::ReplacePlaybook;
  call.playbook = "caf\xc3\xa9 \xff\xc3.play";  // é, a stray byte, a sequence cut short
  const std::string text = written({EventRecord{1, call}});
  EXPECT_NE(text.find("\"caf\xc3\xa9 \xef\xbf\xbd\xef\xbf\xbd.play\""), std::string::npos) << text;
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
  StateRecord state = sample_state();
  state.teams[0].adaptation = AdaptationRecord{{1, 2.5}, 3, true};
  writer.write_state(state);
  const std::string network_0 =
      R"({"sent":0,"rate_capped":0,"delivered":7,"lost":0,"blacked_out":0,"overflowed":0,)"
      R"("mean_latency":0,"last_delivery":1.2})";
  const std::string network_1 =
      R"({"sent":0,"rate_capped":0,"delivered":0,"lost":0,"blacked_out":0,"overflowed":0,)"
      R"("mean_latency":0,"last_delivery":null})";
  EXPECT_EQ(sink.text(),
            R"({"type":"state","t":1.23,"phase":"playing","half":1,"half_left":598.77,)"
            R"("game_left":1198.77,"pause_left":0,"score":[1,0],"ball":[0.1235,0],)"
            R"("ball_velocity":[0,0],"robots":[)"
            R"({"team":0,"number":1,"active":true,"penalised":false,"crashed":false,)"
            R"("pose":[-2.5,0.25,3.1416],"belief":[-2.4,0.3,3.1],"ball_belief":[0.1,0],)"
            R"("play":"P","role":"R","action":"chase","fallback":false,"leader":1},)"
            R"({"team":0,"number":2,"active":false,"penalised":true,"crashed":false,)"
            R"("pose":[-2.5,0.25,3.1416],"belief":[-2.4,0.3,3.1],"ball_belief":null,)"
            R"("play":"P","role":null,"action":"chase","fallback":true,"leader":null}],)"
            R"("teams":[{"team":0,"playbook":"a.play","play":"P","leader":1,"fallback":[2],)"
            R"("timeout_used":false,"network":)" +
                network_0 +
                R"(,"adaptation":{"weights":[1,2.5],"version":3,"frozen":true}},)"
                R"({"team":1,"playbook":"b.play","play":null,"leader":null,"fallback":[],)"
                R"("timeout_used":true,"network":)" +
                network_1 + R"(,"adaptation":null}]})" + "\n");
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

TEST(MatchLogTest, RefusesWhatIsNotAVersionThreeLog) {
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
  v2.replace(v2.find("\"log_version\":3"), 15, "\"log_version\":2");
  EXPECT_FALSE(read_match_log(v2, error));
  EXPECT_NE(error.find("log_version 2 is not supported"), std::string::npos) << error;

  EXPECT_FALSE(read_match_log(header + "{\"type\":\"state\",\"t\":1}\n", error));
  EXPECT_EQ(error, "line 2: missing `phase`");

  EXPECT_FALSE(read_match_log(header + "{not json\n", error));
  EXPECT_EQ(error, "line 2: not valid JSON");

  EXPECT_FALSE(read_match_log(header + R"({"type":"event","t":1,"event":"lap"})" + "\n", error));
  EXPECT_EQ(error, "line 2: unknown event `lap`");

  EXPECT_FALSE(read_match_log(
      header + R"({"type":"event","t":1,"event":"timeout","team":"home"})" + "\n", error));
  EXPECT_EQ(error, "line 2: `team` must be an integer");

  EXPECT_FALSE(read_match_log(
      header + R"({"type":"event","t":1,"event":"crash","team":0,"number":1,"reason":"rust"})" +
          "\n",
      error));
  EXPECT_EQ(error, "line 2: unknown `reason`: `rust`");

  EXPECT_FALSE(read_match_log(header + "{\"type\":\"lap\"}\n", error));
  EXPECT_EQ(error, "line 2: unknown record type `lap`");
}

// Every value of every enumeration a record carries has a name of its own that reads back to it.
template <class Enum>
void expect_names_distinct_and_readable() {
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < all_names<Enum>().size(); ++i) {
    const auto value = static_cast<Enum>(i);
    names.insert(name(value));
    EXPECT_EQ(find_name<Enum>(name(value)), value) << name(value);
  }
  EXPECT_EQ(names.size(), all_names<Enum>().size());
  EXPECT_EQ(names.count("?"), 0u);
  EXPECT_EQ(name(static_cast<Enum>(all_names<Enum>().size())), "?");
  EXPECT_FALSE(find_name<Enum>("?"));
}

TEST(RecordNamesTest, EveryEnumerationHasDistinctNamesThatReadBack) {
  expect_names_distinct_and_readable<EventKind>();
  expect_names_distinct_and_readable<referee::GamePhase>();
  expect_names_distinct_and_readable<referee::RestartKind>();
  expect_names_distinct_and_readable<referee::RemovalReason>();
  expect_names_distinct_and_readable<coord::Reason>();
  expect_names_distinct_and_readable<behavior::ActionType>();
  expect_names_distinct_and_readable<CoachAction>();
  expect_names_distinct_and_readable<CrashRule>();
  EXPECT_EQ(all_names<EventKind>().size(), std::variant_size_v<EventBody>);
  EXPECT_EQ(name(EventKind::HalfTime), name(referee::GamePhase::HalfTime)) << "one spelling";
  EXPECT_EQ(name(coord::Reason::NoLongerApplicable), "no-longer-applicable");
}

TEST(MatchLogTest, HashIsFnv1a64InHex) {
  // The published FNV-1a 64 test vectors.
  EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(fnv1a64_hex("foobar"), "85944171f73967e8");
}

}  // namespace
}  // namespace huddle::sim::match
