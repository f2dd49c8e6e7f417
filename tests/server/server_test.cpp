// The server as a user meets it: a real server on an ephemeral loopback port, in-process, and
// real WebSocket and HTTP clients (Beast, server_fixture.h). Each test checks behaviour a viewer
// or a coach would notice; timing bounds are generous (a Debug build on a shared machine).
#include <set>
#include <thread>

#include "sim/match/match_config.h"
#include "sim/match/match_log.h"
#include "sim/physics/profile.h"
#include "tests/server/server_fixture.h"

namespace huddle::server {
namespace {

using namespace huddle::server::test_support;

TEST_F(ServerTest, HelloNamesTheRoleTheMatchAndWhatASpectatorMayDo) {
  start();
  Client viewer(port());
  const json hello = viewer.next();
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["protocol"], 3);
  EXPECT_EQ(hello["role"], "spectator");
  EXPECT_TRUE(hello["team"].is_null());
  EXPECT_EQ(hello["allowed"], json::array({"auth"}));
  EXPECT_EQ(hello["state_rate"], 20);
  const json& match = hello["match"];
  EXPECT_EQ(match["profile"], "legged");
  EXPECT_EQ(match["team_size"], 4);
  EXPECT_EQ(match["field"]["length"], 6.0);
  ASSERT_EQ(match["teams"].size(), 2u);
  EXPECT_EQ(match["teams"][0]["playbook"], "cmpack_legged.play");
  EXPECT_EQ(match["teams"][1]["playbook"], "clockwork_orange_2001.play");
  EXPECT_EQ(match["teams"][0]["plays"][0], "Balanced");
  EXPECT_EQ(match["teams"][0]["weights"].size(), match["teams"][0]["plays"].size());
  EXPECT_EQ(viewer.last_text().find(kHomeToken), std::string::npos);
  EXPECT_EQ(viewer.last_text().find(kAwayToken), std::string::npos);

  viewer.send({{"type", "auth"}, {"token", kAwayToken}});
  const json coach = viewer.next_of("hello");  // the first was read above: this is auth's
  EXPECT_EQ(coach["role"], "coach");
  EXPECT_EQ(coach["team"], 1);
  EXPECT_NE(std::find(coach["allowed"].begin(), coach["allowed"].end(), "timeout"),
            coach["allowed"].end());
  EXPECT_EQ(viewer.last_text().find(kAwayToken), std::string::npos);
  EXPECT_EQ(viewer.last_text().find(kHomeToken), std::string::npos);
}

// The server's own clocks over consecutive state frames: the median of the `sent_at` spacing (s)
// and the match seconds per second of wall time over them. Both are the server's stamps, so a
// test thread that reads late changes neither; the median ignores the frame that a stall of the
// server put late (a loaded machine only ever delays a frame, and the next is back on its grid).
struct FrameClocks {
  double spacing = 0;
  double speed = 0;
};

FrameClocks frame_clocks(Client& viewer, std::size_t spacings_wanted) {
  viewer.next_of("state");  // the newest frame at connection may be older than the next ones
  std::vector<double> spacings;
  double match_seconds = 0;
  double wall_seconds = 0;
  json previous = viewer.next_of("state");
  while (spacings.size() < spacings_wanted) {
    json state = viewer.next_of("state");
    if (state["seq"].get<std::int64_t>() == previous["seq"].get<std::int64_t>() + 1) {
      const double wall = state["sent_at"].get<double>() - previous["sent_at"].get<double>();
      spacings.push_back(wall);
      match_seconds += state["t"].get<double>() - previous["t"].get<double>();
      wall_seconds += wall;
    }
    previous = std::move(state);
  }
  std::nth_element(spacings.begin(), spacings.begin() + spacings.size() / 2, spacings.end());
  return {spacings[spacings.size() / 2], match_seconds / wall_seconds};
}

TEST_F(ServerTest, StateFramesArriveAtAboutTheConfiguredRate) {
  start([](ServeOptions& o) { o.rate = 25; });
  Client viewer(port());
  EXPECT_EQ(viewer.next_of("hello")["state_rate"], 25);
  // 40 ms apart: neither 20 Hz (50 ms) nor 30 Hz (33 ms).
  const double spacing = frame_clocks(viewer, 40).spacing;
  EXPECT_GE(spacing, 0.85 / 25);
  EXPECT_LE(spacing, 1.15 / 25);
  const json a = viewer.next_of("state");
  const json b = viewer.next_of("state");
  EXPECT_EQ(b["seq"].get<int>(), a["seq"].get<int>() + 1);
  EXPECT_EQ(a["robots"].size(), 8u);
  EXPECT_EQ(a["teams"].size(), 2u);
  EXPECT_TRUE(a["sent_at"].is_number());
}

TEST_F(ServerTest, AWrongTokenIsRefusedAndCoachCommandsNeedAuth) {
  start();
  Client viewer(port());
  const json refused = viewer.command({{"type", "auth"}, {"token", "guess"}, {"id", 4}});
  EXPECT_EQ(refused["code"], "bad_token");
  EXPECT_EQ(refused["id"], 4);
  const json unauthorised = viewer.command({{"type", "timeout"}, {"id", 5}});
  EXPECT_EQ(unauthorised["code"], "not_authorised");
  EXPECT_EQ(unauthorised["id"], 5);
  // Neither was carried out: the home team still has its timeout.
  const json state = viewer.next_of("state");
  EXPECT_EQ(state["teams"][0]["timeout_used"], false);
  EXPECT_EQ(state["teams"][1]["timeout_used"], false);
}

TEST_F(ServerTest, OneTeamsTokenCannotCommandTheOtherTeam) {
  start();
  auto home = coach_in_timeout(0);
  Client away(port());
  away.auth(kAwayToken);
  // The away coach cannot end home's timeout, nor change strategy for home: its commands act on
  // its own team only.
  const json resume = away.command({{"type", "resume"}, {"id", 2}});
  EXPECT_EQ(resume["code"], "not_allowed");
  EXPECT_NE(resume["message"].get<std::string>().find("only the team that called the timeout"),
            std::string::npos)
      << resume.dump();
  EXPECT_EQ(away.command({{"type", "force_play"}, {"play", "Balanced"}})["code"], "unknown_play")
      << "Balanced is home's play; the away coach's force_play names away's plays";
  const json state = away.next_of("state");
  EXPECT_EQ(state["phase"], "timeout");
  EXPECT_EQ(home->command({{"type", "resume"}, {"id", 3}})["type"], "ack");
}

TEST_F(ServerTest, ATimeoutIsAcceptedOnceAndRefusedTheSecondTime) {
  start();
  auto home = coach_in_timeout(0);
  const json allowed = home->next_of("allowed");
  EXPECT_EQ(allowed["phase"], "timeout");
  home->state_where([](const json& s) { return s["phase"] == "timeout"; });
  EXPECT_EQ(home->command({{"type", "resume"}})["type"], "ack");
  const json again = home->command({{"type", "timeout"}, {"id", 9}});
  EXPECT_EQ(again["type"], "error");
  EXPECT_EQ(again["code"], "not_allowed");
  EXPECT_EQ(again["id"], 9);
  EXPECT_NE(again["message"].get<std::string>().find("already used"), std::string::npos)
      << again.dump();
  const json state = home->state_where([](const json& s) { return s["phase"] != "timeout"; });
  EXPECT_EQ(state["teams"][0]["timeout_used"], true);
}

std::size_t play_index(const json& team, const std::string& play) {
  const json& plays = team["plays"];
  const auto it = std::find(plays.begin(), plays.end(), play);
  EXPECT_NE(it, plays.end()) << play;
  return static_cast<std::size_t>(it - plays.begin());
}

TEST_F(ServerTest, StrategyCommandsAreRefusedDuringPlayAndAcceptedInATimeout) {
  start();
  Client home(port());
  home.auth(kHomeToken);
  const std::string kWhy = "only at halftime or during a timeout";
  for (const json& command :
       {json{{"type", "force_play"}, {"play", "Pressure"}},
        json{{"type", "set_weights"}, {"weights", {{"Pressure", 7}}}},
        json{{"type", "upload_playbook"}, {"source", playbook_text("cmpack_legged.play")}}}) {
    const json refused = home.command(command);
    // An upload is compiled first and refused by the match: its answer is an upload_result.
    const char* key = command["type"] == "upload_playbook" ? "refusal" : "code";
    EXPECT_EQ(refused.value(key, ""), "not_allowed") << refused.dump();
    EXPECT_NE(refused["message"].get<std::string>().find(kWhy), std::string::npos)
        << refused.dump();
  }
  EXPECT_EQ(home.command({{"type", "timeout"}})["type"], "ack");
  const json allowed = home.next_of("allowed");
  EXPECT_EQ(allowed["allowed"],
            json::array({"auth", "resume", "force_play", "set_weights", "upload_playbook"}));
  // Weights for some plays: the others keep theirs.
  const json before = json::parse(http_get(port(), "/api/match").body)["teams"][0];
  const json weights = home.command({{"type", "set_weights"}, {"weights", {{"Pressure", 7}}}});
  EXPECT_EQ(weights["type"], "ack") << weights.dump();
  json expected = before["weights"];
  expected[play_index(before, "Pressure")] = 7.0;
  EXPECT_EQ(json::parse(http_get(port(), "/api/match").body)["teams"][0]["weights"], expected);
  // A call naming one play the team lacks changes none, not even the plays it has.
  EXPECT_EQ(home.command(
                {{"type", "set_weights"}, {"weights", {{"Balanced", 9}, {"Nonsense", 1}}}})["code"],
            "unknown_play");
  EXPECT_EQ(json::parse(http_get(port(), "/api/match").body)["teams"][0]["weights"], expected);
  // Forced last: a later strategy change would end the forced play's hold.
  EXPECT_EQ(home.command({{"type", "force_play"}, {"play", "Pressure"}, {"id", 11}})["type"],
            "ack");
  EXPECT_EQ(home.command({{"type", "force_play"}, {"play", "Nonsense"}})["code"], "unknown_play");
  // The forced play shows in the state frames once play resumes.
  EXPECT_EQ(home.command({{"type", "resume"}})["type"], "ack");
  const json state = home.state_where([](const json& s) { return s["phase"] == "playing"; });
  for (const json& robot : state["robots"]) {
    if (robot["team"] == 0 && robot["active"] == true) {
      EXPECT_EQ(robot["play"], "Pressure") << robot.dump();
    }
  }
}

// Who may call what during home's timeout (docs/protocol.md, "Commands"), each refusal with its
// kind; every call, refused or not, is in the match log, and the viewers are sent only the calls
// carried out.
TEST_F(ServerTest, RefusedCoachCallsAreLoggedWithTheirRefusalAndReachNoViewer) {
  start();
  Client viewer(port());
  viewer.next_of("hello");
  auto home = coach_in_timeout(0);
  Client away(port());
  // The other team may change its strategy in home's timeout, but neither end it nor call its own.
  EXPECT_EQ(away.auth(kAwayToken)["allowed"],
            json::array({"auth", "force_play", "set_weights", "upload_playbook"}));
  struct Refusal {
    Client* coach;
    json command;
    const char* refusal;
    const char* reason;
  };
  const Refusal refusals[] = {
      {&away, {{"type", "timeout"}}, "not_allowed", "the other team's timeout is running"},
      {&away, {{"type", "resume"}}, "not_allowed", "only the team that called the timeout"},
      {home.get(), {{"type", "timeout"}}, "not_allowed", "your timeout is already running"},
      {home.get(), {{"type", "force_play"}, {"play", "Nonsense"}}, "unknown_play", "Nonsense"},
      {home.get(),
       {{"type", "set_weights"}, {"weights", {{"Nonsense", 2}}}},
       "unknown_play",
       "Nonsense"},
      // A valid playbook of three robots a side, for a match of four.
      {home.get(),
       {{"type", "upload_playbook"}, {"source", playbook_text("ball_advancement_dmi.play")}},
       "bad_playbook",
       "TEAM 3"},
  };
  for (const Refusal& r : refusals) {
    const json answer = r.coach->command(r.command);
    const bool upload = r.command["type"] == "upload_playbook";
    EXPECT_EQ(answer.value(upload ? "refusal" : "code", ""), r.refusal) << answer.dump();
    EXPECT_NE(answer.value("message", "").find(r.reason), std::string::npos) << answer.dump();
  }
  EXPECT_EQ(json::parse(http_get(port(), "/api/playbooks/home").body)["source"],
            playbook_text("cmpack_legged.play"));
  EXPECT_EQ(home->command({{"type", "resume"}})["type"], "ack");

  // The viewer's coach events up to the resume: the two calls carried out, nothing else.
  std::vector<json> seen;
  viewer.next_where([&](const json& m) {
    if (m["type"] != "events") return false;
    for (const json& call : coach_events(m["events"])) seen.push_back(call);
    return !seen.empty() && seen.back()["action"] == "resume";
  });
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0]["action"], "timeout");
  EXPECT_EQ(seen[1]["action"], "resume");
  for (const json& call : seen) EXPECT_EQ(call["accepted"], true) << call.dump();

  // The log has every call in order, the refused ones with their refusal and reason.
  const std::string log_path = server_->log_path();
  server_->stop();
  const std::vector<json> logged = coach_events(log_records(log_path));
  ASSERT_EQ(logged.size(), std::size(refusals) + 2);
  EXPECT_EQ(logged.front()["accepted"], true);
  EXPECT_EQ(logged.back()["accepted"], true);
  EXPECT_EQ(logged.back()["action"], "resume");
  const char* actions[] = {"timeout",    "resume",      "timeout",
                           "force_play", "set_weights", "replace_playbook"};
  for (std::size_t i = 0; i < std::size(refusals); ++i) {
    const json& call = logged[i + 1];
    EXPECT_EQ(call["action"], actions[i]) << call.dump();
    EXPECT_EQ(call["team"], refusals[i].coach == &away ? 1 : 0) << call.dump();
    EXPECT_EQ(call["accepted"], false) << call.dump();
    EXPECT_EQ(call["refusal"], refusals[i].refusal) << call.dump();
    EXPECT_NE(call.value("reason", "").find(refusals[i].reason), std::string::npos) << call.dump();
  }
}

// After full time a coach may only sign in: every other command is refused, and the match log,
// complete at full time, stays a log that reads back.
TEST_F(ServerTest, AfterFullTimeEveryCoachCommandIsRefusedAndTheLogStaysComplete) {
  start(finish_quickly);
  Client home(port());
  home.auth(kHomeToken);
  home.state_where(full_time);
  EXPECT_EQ(home.auth(kHomeToken)["allowed"], json::array({"auth"})) << "auth is always allowed";
  for (const json& command :
       {json{{"type", "timeout"}}, json{{"type", "resume"}},
        json{{"type", "force_play"}, {"play", "Pressure"}},
        json{{"type", "set_weights"}, {"weights", {{"Pressure", 7}}}},
        json{{"type", "upload_playbook"}, {"source", playbook_text("cmpack_legged.play")}}}) {
    const json refused = home.command(command);
    const char* key = command["type"] == "upload_playbook" ? "refusal" : "code";
    EXPECT_EQ(refused.value(key, ""), "not_allowed") << refused.dump();
  }
  EXPECT_EQ(json::parse(http_get(port(), "/api/playbooks/home").body)["source"],
            playbook_text("cmpack_legged.play"));
  const std::string log_path = server_->log_path();
  server_->stop();
  std::string error;
  const auto log = sim::match::read_match_log(read_text(log_path), error);
  ASSERT_TRUE(log) << error;
  ASSERT_TRUE(log->end.has_value());
  EXPECT_TRUE(log->end->finished);
}

// A tick's events come in one `events` message, not one message each (every message is a write
// to every viewer): the first seconds, when every robot takes its first role and the team its
// leader, have ticks with many.
TEST_F(ServerTest, OneTicksEventsArriveInOneMessage) {
  start([](ServeOptions& o) { o.speed = 4; });
  Client viewer(port());
  std::vector<json> messages;
  // A few seconds of messages, and more until a tick with several events went by: the first
  // such burst, at the kickoff, is over within a fifth of a second of match time, which a viewer
  // connecting on a loaded machine may miss.
  std::size_t burst = 0;
  viewer.next_where(
      [&](const json& m) {
        if (m["type"] == "events" || m["type"] == "event") {
          messages.push_back(m);
          if (m["events"].is_array()) burst = std::max(burst, m["events"].size());
        }
        if (m["type"] != "state") return false;
        const double time = m["t"].get<double>();
        return (time >= 3.0 && burst >= 4) || time >= 30.0;
      },
      std::chrono::seconds(30));
  ASSERT_FALSE(messages.empty());
  // Within a message, one tick: its agents' events at its start, the referee's at its end
  // (docs/log.md), so no more than a step apart; in order, and after the previous message's.
  double last_time = -1;
  std::size_t largest = 0;
  for (const json& m : messages) {
    ASSERT_EQ(m["type"], "events") << m.dump();
    ASSERT_FALSE(m["events"].empty()) << m.dump();
    const double first = m["events"][0]["t"].get<double>();
    EXPECT_GE(first, last_time) << m.dump();
    for (const json& e : m["events"]) {
      const double time = e["t"].get<double>();
      EXPECT_GE(time, last_time) << m.dump();
      EXPECT_LE(time, first + 0.01 + 1e-9) << "more than one tick's events: " << m.dump();
      EXPECT_TRUE(e["event"].is_string()) << e.dump();
      last_time = time;
    }
    largest = std::max(largest, m["events"].size());
  }
  EXPECT_GE(largest, 4u) << "no tick had several events, so this proves nothing";
}

TEST_F(ServerTest, ABadUploadReturnsDiagnosticsAtTheLineAndTheRunningPlaybookStays) {
  start();
  auto home = coach_in_timeout(0);
  const auto [source, line_number] = home_playbook_with_an_error();
  const json result = home->command({{"type", "upload_playbook"}, {"source", source}, {"id", 8}});
  ASSERT_EQ(result["type"], "upload_result") << result.dump();
  EXPECT_EQ(result["id"], 8);
  EXPECT_EQ(result["ok"], false);
  const json& diagnostics = result["diagnostics"];
  EXPECT_GE(diagnostics["errors"].get<int>(), 1);
  EXPECT_TRUE(has_error_at_line(diagnostics, line_number))
      << "no error at line " << line_number << ": " << diagnostics.dump();
  const json running = json::parse(http_get(port(), "/api/playbooks/home").body);
  EXPECT_EQ(running["source"], playbook_text("cmpack_legged.play"));
  EXPECT_EQ(home->command({{"type", "resume"}})["type"], "ack");
  const json state = home->state_where([](const json& s) { return s["phase"] == "playing"; });
  EXPECT_EQ(state["teams"][0]["playbook"], "cmpack_legged.play");
}

TEST_F(ServerTest, AValidUploadTakesEffectOnResume) {
  start();
  auto home = coach_in_timeout(0);
  const std::string source = home_playbook_with_plays_renamed();
  const json result = home->command({{"type", "upload_playbook"}, {"source", source}});
  ASSERT_EQ(result["type"], "upload_result") << result.dump();
  EXPECT_EQ(result["ok"], true) << result.dump();
  EXPECT_EQ(json::parse(http_get(port(), "/api/playbooks/home").body)["source"], source);
  EXPECT_EQ(json::parse(http_get(port(), "/api/match").body)["teams"][0]["plays"][0],
            "BalancedTwo");
  EXPECT_EQ(home->command({{"type", "resume"}})["type"], "ack");
  const json state = home->state_where([](const json& s) {
    if (s["phase"] != "playing") return false;
    for (const json& r : s["robots"]) {
      if (r["team"] == 0 && r["active"] == true && r["play"].is_string()) return true;
    }
    return false;
  });
  for (const json& robot : state["robots"]) {
    if (robot["team"] != 0 || !robot["play"].is_string()) continue;
    const std::string play = robot["play"];
    EXPECT_TRUE(play.ends_with("Two")) << play;
  }
}

// The viewer draws to scale from the figures hello carries, not from a copy of its own: the
// simulator's figures of the match's profile and camera, and of every profile a log may name.
TEST_F(ServerTest, HelloCarriesTheFiguresOfTheMatchAndOfEveryProfile) {
  start();
  Client viewer(port());
  const json hello = viewer.next_of("hello");
  for (const std::string_view name : sim::physics::profile_names()) {
    SCOPED_TRACE(name);
    const sim::physics::Profile& p = *sim::physics::find_profile(name);
    const sim::perception::CameraModel camera = sim::match::profile_camera(name);
    const json& figures = hello["profiles"][std::string(name)];
    EXPECT_EQ(figures["field"]["length"], p.field.length);
    EXPECT_EQ(figures["field"]["width"], p.field.width);
    EXPECT_EQ(figures["field"]["margin"], p.field.margin);
    EXPECT_EQ(figures["field"]["goal_area_width"], p.field.goal_area_width);
    EXPECT_EQ(figures["field"]["centre_circle_radius"], p.field.centre_circle_radius);
    EXPECT_EQ(figures["robot_radius"], p.robot.radius);
    EXPECT_EQ(figures["ball_radius"], p.ball.radius);
    EXPECT_EQ(figures["camera"]["field_of_view"], camera.field_of_view);
    EXPECT_EQ(figures["camera"]["range"], camera.range);
    EXPECT_EQ(figures["camera"]["frame_rate"], camera.frame_rate);
  }
  const json& match = hello["match"];
  for (const char* key : {"field", "robot_radius", "ball_radius", "camera"}) {
    EXPECT_EQ(match[key], hello["profiles"]["legged"][key]) << key;
  }
}

TEST_F(ServerTest, HelloGivesEveryRoleItsRegionAsThePlaybookWroteIt) {
  start();
  Client viewer(port());
  const json match = viewer.next_of("hello")["match"];
  for (const json& team : match["teams"]) {
    ASSERT_TRUE(team["regions"].is_array()) << team.dump();
    EXPECT_EQ(team["regions"].size(), team["roles"].size());
  }
  // The prelude's goalkeeper and the home playbook's own wingers, field-relative and in the
  // team's own frame, as written: the away team's are not turned (docs/protocol.md).
  EXPECT_EQ(region_of(match, 0, "Goalkeeper"), region(-1, -0.5, -0.7, 0.5));
  EXPECT_EQ(region_of(match, 0, "LeftWing"), region(-0.1, -0.2, 1, 1));
  EXPECT_EQ(region_of(match, 0, "RightWing"), region(-0.1, -1, 1, 0.2));
  EXPECT_EQ(region_of(match, 1, "Goalkeeper"), region(-1, -0.5, -0.7, 0.5));
  EXPECT_EQ(region_of(match, 1, "PassiveDefend"), region(-1, -0.7, -0.45, 0.7));
  EXPECT_EQ(json::parse(http_get(port(), "/api/match").body)["teams"], match["teams"]);
}

// A match that reaches halftime within a second or two of wall time and stays there for five
// (20 s of match time at 4x): time for a coach's commands, then the second half by itself.
void reach_halftime_quickly(ServeOptions& o) {
  o.speed = 4;
  o.match.half_seconds = 2;
  o.match.halftime_seconds = 20;
}

bool in_halftime(const json& m) { return m["type"] == "allowed" && m["phase"] == "half_time"; }

bool second_half_playing(const json& s) { return s["phase"] == "playing" && s["half"] == 2; }

TEST_F(ServerTest, AtHalftimeACoachForcesAPlayAndSetsWeightsForTheSecondHalfOnly) {
  start(reach_halftime_quickly);
  Client viewer(port());
  const json before = viewer.next_of("hello")["match"];
  Client home(port());
  home.auth(kHomeToken);
  const json halftime = home.next_where(in_halftime, std::chrono::seconds(30));
  // Strategy changes, but no timeout and no resume: halftime ends by itself.
  EXPECT_EQ(halftime["allowed"],
            json::array({"auth", "force_play", "set_weights", "upload_playbook"}));
  const json resume = home.command({{"type", "resume"}, {"id", 1}});
  EXPECT_EQ(resume["code"], "not_allowed") << resume.dump();
  EXPECT_NE(resume["message"].get<std::string>().find("no timeout is running"), std::string::npos)
      << resume.dump();
  EXPECT_EQ(home.command({{"type", "timeout"}})["code"], "not_allowed");

  EXPECT_EQ(home.command({{"type", "set_weights"}, {"weights", {{"Pressure", 7}}}})["type"], "ack");
  // Every viewer is told the new weights.
  const json weighted = viewer.next_of("match")["match"];
  EXPECT_EQ(weighted["teams"][0]["weights"][play_index(weighted["teams"][0], "Pressure")], 7.0);
  EXPECT_EQ(weighted["teams"][1]["weights"], before["teams"][1]["weights"]);
  EXPECT_EQ(home.command({{"type", "force_play"}, {"play", "Pressure"}, {"id", 2}})["type"], "ack");

  // The other coach commands its own team only: home's plays are not its to force or weigh, and
  // its own change leaves home's as they are.
  Client away(port());
  away.auth(kAwayToken);
  EXPECT_EQ(away.command({{"type", "force_play"}, {"play", "Pressure"}})["code"], "unknown_play");
  EXPECT_EQ(away.command({{"type", "set_weights"}, {"weights", {{"Pressure", 1}}}})["code"],
            "unknown_play");
  EXPECT_EQ(away.command({{"type", "set_weights"}, {"weights", {{"Intercept", 5}}}})["type"],
            "ack");
  const json info = json::parse(http_get(port(), "/api/match").body);
  EXPECT_EQ(info["teams"][0]["weights"], weighted["teams"][0]["weights"]);
  EXPECT_EQ(info["teams"][1]["weights"][play_index(info["teams"][1], "Intercept")], 5.0);

  // The second half starts by itself, with home's forced play.
  const json state = home.state_where(second_half_playing);
  int playing = 0;
  for (const json& robot : state["robots"]) {
    if (robot["team"] != 0 || robot["active"] != true) continue;
    EXPECT_EQ(robot["play"], "Pressure") << robot.dump();
    ++playing;
  }
  EXPECT_GT(playing, 0);

  // Play is on again: the same commands are refused, with the reason.
  const std::string kWhy = "only at halftime or during a timeout";
  for (const json& command :
       {json{{"type", "force_play"}, {"play", "Balanced"}},
        json{{"type", "set_weights"}, {"weights", {{"Balanced", 2}}}},
        json{{"type", "upload_playbook"}, {"source", playbook_text("cmpack_legged.play")}}}) {
    const json refused = home.command(command);
    // An upload is compiled first and refused by the match: its answer is an upload_result.
    const char* key = command["type"] == "upload_playbook" ? "refusal" : "code";
    EXPECT_EQ(refused.value(key, ""), "not_allowed") << refused.dump();
    EXPECT_NE(refused["message"].get<std::string>().find(kWhy), std::string::npos)
        << refused.dump();
  }
  EXPECT_EQ(home.command({{"type", "resume"}})["code"], "not_allowed");
  EXPECT_EQ(json::parse(http_get(port(), "/api/match").body)["teams"][0]["weights"],
            weighted["teams"][0]["weights"]);
}

TEST_F(ServerTest, AtHalftimeABadUploadKeepsThePlaybookAndAValidOnePlaysTheSecondHalf) {
  start(reach_halftime_quickly);
  Client viewer(port());
  Client home(port());
  home.auth(kHomeToken);
  home.next_where(in_halftime, std::chrono::seconds(30));

  const auto [bad, line] = home_playbook_with_an_error();
  const json refused = home.command({{"type", "upload_playbook"}, {"source", bad}, {"id", 3}});
  ASSERT_EQ(refused["type"], "upload_result") << refused.dump();
  EXPECT_EQ(refused["ok"], false);
  EXPECT_TRUE(has_error_at_line(refused["diagnostics"], line)) << refused.dump();
  EXPECT_EQ(json::parse(http_get(port(), "/api/playbooks/home").body)["source"],
            playbook_text("cmpack_legged.play"));

  // Renamed plays, and the left wing's region moved back and wider.
  std::string source = home_playbook_with_plays_renamed();
  const std::string wing = "ROLE LeftWing\n  BEHAVIOR attack\n  REGION -0.1 -0.2 1 1";
  const std::size_t at = source.find(wing);
  ASSERT_NE(at, std::string::npos);
  source.replace(at, wing.size(), "ROLE LeftWing\n  BEHAVIOR attack\n  REGION -0.3 -0.4 1 1");
  const json accepted = home.command({{"type", "upload_playbook"}, {"source", source}, {"id", 4}});
  ASSERT_EQ(accepted["type"], "upload_result") << accepted.dump();
  EXPECT_EQ(accepted["ok"], true) << accepted.dump();

  // A spectator is told of the new playbook, regions included, and of nothing before it: the
  // refused upload changed nothing.
  const json match = viewer.next_of("match")["match"];
  EXPECT_EQ(match["teams"][0]["plays"][0], "BalancedTwo");
  EXPECT_EQ(region_of(match, 0, "LeftWing"), region(-0.3, -0.4, 1, 1));
  EXPECT_EQ(region_of(match, 0, "RightWing"), region(-0.1, -1, 1, 0.2));
  EXPECT_EQ(match["teams"][1]["playbook"], "clockwork_orange_2001.play");
  EXPECT_EQ(json::parse(http_get(port(), "/api/playbooks/home").body)["source"], source);

  const json state = home.state_where([](const json& s) {
    if (!second_half_playing(s)) return false;
    for (const json& r : s["robots"]) {
      if (r["team"] == 0 && r["active"] == true && r["play"].is_string()) return true;
    }
    return false;
  });
  for (const json& robot : state["robots"]) {
    if (robot["team"] != 0 || !robot["play"].is_string()) continue;
    EXPECT_TRUE(robot["play"].get<std::string>().ends_with("Two")) << robot.dump();
  }
}

// The match clock against the server's wall clock, over 40 frames (2 s at 20 Hz). A machine too
// loaded to simulate at full speed slows the match (the lower bounds leave it half speed), and
// the runner catches up a backlog of at most 0.5 s (match_runner.h: at most 1.25 times the speed
// over 2 s); a speed applied wrongly, 1 for 4 or 4 for 1, is far outside them.
TEST_F(ServerTest, AtSpeedFourTheMatchClockRunsAboutFourTimesRealTime) {
  start([](ServeOptions& o) { o.speed = 4; });
  Client viewer(port());
  const double speed = frame_clocks(viewer, 40).speed;
  EXPECT_GE(speed, 2.0);
  EXPECT_LE(speed, 5.2);
}

TEST_F(ServerTest, AtSpeedOneTheMatchClockKeepsToRealTime) {
  start();
  Client viewer(port());
  const double speed = frame_clocks(viewer, 40).speed;
  EXPECT_GE(speed, 0.5);
  EXPECT_LE(speed, 1.3);
}

TEST_F(ServerTest, BadInputGetsAnErrorWhileTheMatchAndOtherClientsCarryOn) {
  start();
  Client other(port());
  Client bad(port());
  bad.next_of("state");
  const auto expect_error = [&](const std::string& text, const std::string& code) {
    bad.send_text(text);
    const json reply = bad.answer();
    EXPECT_EQ(reply["type"], "error") << text;
    EXPECT_EQ(reply["code"], code) << text << " -> " << reply.dump();
    return reply;
  };
  expect_error("{not json", "bad_json");
  expect_error("[1,2,3]", "bad_json");
  expect_error(R"({"id":1})", "unknown_type");
  expect_error(R"({"type":"launch"})", "unknown_type");
  const json missing = expect_error(R"({"type":"auth","id":2})", "bad_field");
  EXPECT_EQ(missing["id"], 2);
  EXPECT_NE(missing["message"].get<std::string>().find("`token`"), std::string::npos);
  const json mistyped = expect_error(R"({"type":"set_weights","weights":"heavy"})", "bad_field");
  EXPECT_NE(mistyped["message"].get<std::string>().find("`weights`"), std::string::npos);
  bad.send_binary(std::string("\x01\x02\x03", 3));
  EXPECT_EQ(bad.answer()["code"], "binary_frame");
  // Still connected and served; the other client and the match never noticed.
  const std::int64_t seq = bad.next_of("state")["seq"];
  EXPECT_GT(bad.next_of("state")["seq"].get<std::int64_t>(), seq);
  EXPECT_GT(other.state_where([&](const json& s) { return s["seq"] > seq + 5; })["seq"], seq + 5);
}

// The limit is 65 536 bytes of message: a frame of exactly that many is read (here a command
// padded with spaces, answered as any other), one byte more closes the connection, and neither
// disturbs the others.
TEST_F(ServerTest, AFrameOfExactlyTheLimitIsReadAndOneByteMoreClosesWith1009AndTheReason) {
  start();
  Client other(port());
  const std::int64_t other_seq = other.next_of("state")["seq"];
  const auto padded = [](std::string text, std::size_t size) {
    text.resize(size, ' ');
    return text;
  };
  Client fine(port());
  fine.send_frame(padded(R"({"type":"timeout","id":1})", 65536));
  const json answer = fine.answer();
  EXPECT_EQ(answer["code"], "not_authorised") << answer.dump();
  EXPECT_EQ(answer["id"], 1);

  Client big(port());
  big.next_of("state");
  big.send_frame(padded(R"({"type":"timeout","id":2})", 65537));
  const beast::error_code ec = big.read_until_closed();
  EXPECT_EQ(ec, websocket::error::closed) << ec.message();
  EXPECT_EQ(big.reason().code, websocket::close_code::too_big);
  EXPECT_EQ(std::string(big.reason().reason.c_str()), "message too big (limit 65536 bytes)");
  // The others carry on: the first client is still served, newer frames keep coming.
  EXPECT_EQ(fine.command({{"type", "timeout"}, {"id", 3}})["code"], "not_authorised");
  const std::int64_t ticks = server_->ticks();
  EXPECT_GT(other.state_where([&](const json& s) { return s["seq"] > other_seq + 5; })["seq"],
            other_seq + 5);
  EXPECT_GT(server_->ticks(), ticks);
}

long resident_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

// A viewer that stops reading for 150 frames (2.5 s at 60 Hz) while another reads on: the other
// gets its frames and the match runs on, and the slow one, once it reads again, gets what its
// socket buffers held (a few dozen frames) and then the newest state, not the 150 it missed.
TEST_F(ServerTest, ASlowViewerGetsOnlyTheNewestStateAndSlowsNeitherTheOthersNorTheMatch) {
  start([](ServeOptions& o) { o.rate = 60; });
  Client fast(port());
  Client slow(port(), 4096);  // a tiny receive buffer, and nothing read for a while
  const std::int64_t stalled_at = slow.next_of("state")["seq"];
  const std::int64_t backlog = 150;
  const long rss_before = resident_kib();
  const std::uint64_t replaced_before = server_->replaced_states();
  json first = fast.next_of("state");
  json last = first;
  std::int64_t received = 1;
  while (last["seq"].get<std::int64_t>() < stalled_at + backlog) {
    last = fast.next_of("state");
    ++received;
  }
  // The fast viewer got most of the frames (a loaded machine may make it miss a few), and the
  // match clock kept up with the server's.
  const std::int64_t published = last["seq"].get<std::int64_t>() - first["seq"].get<std::int64_t>();
  EXPECT_GE(received, published / 2) << "the fast viewer lost frames to the slow one";
  const double wall = last["sent_at"].get<double>() - first["sent_at"].get<double>();
  EXPECT_GE(last["t"].get<double>() - first["t"].get<double>(), 0.5 * wall)
      << "the match slowed down";
  EXPECT_GT(server_->replaced_states(), replaced_before);

  const std::int64_t newest = server_->frames();
  std::int64_t old_frames = 0;
  std::int64_t largest_gap = 0;
  std::int64_t seq = stalled_at;
  for (;;) {
    const std::int64_t next = slow.next_of("state")["seq"];
    largest_gap = std::max(largest_gap, next - seq);
    seq = next;
    if (seq >= newest) break;
    ++old_frames;
  }
  EXPECT_GT(largest_gap, 1) << "no frame was left out";
  EXPECT_LT(old_frames, backlog / 2) << "the slow viewer was sent a backlog of old frames";
  EXPECT_LT(resident_kib() - rss_before, 32 * 1024);
}

TEST_F(ServerTest, HttpServesTheViewerAndTheApiAndNothingOutsideTheRoot) {
  start();
  const HttpAnswer index = http_get(port(), "/");
  EXPECT_EQ(index.status, 200u);
  EXPECT_EQ(index.content_type, "text/html; charset=utf-8");
  EXPECT_NE(index.body.find("<title>Huddle</title>"), std::string::npos);
  const HttpAnswer script = http_get(port(), "/js/app.js");
  EXPECT_EQ(script.status, 200u);
  EXPECT_EQ(script.content_type, "text/javascript; charset=utf-8");
  for (const char* outside : {"/../secret.txt", "/%2e%2e/secret.txt", "/js/../../secret.txt",
                              "/js/%2E%2E/%2e%2e/secret.txt", "/missing.html"}) {
    const HttpAnswer refused = http_get(port(), outside);
    EXPECT_EQ(refused.status, 404u) << outside;
    EXPECT_EQ(refused.body.find("outside the web root"), std::string::npos) << outside;
    EXPECT_TRUE(json::parse(refused.body).contains("error")) << outside;
  }
  const HttpAnswer match = http_get(port(), "/api/match");
  EXPECT_EQ(match.status, 200u);
  EXPECT_EQ(match.content_type, "application/json");
  const json info = json::parse(match.body);
  EXPECT_EQ(info["profile"], "legged");
  EXPECT_EQ(info["seed"], 1);
  EXPECT_EQ(info["half_seconds"], 600.0);
  EXPECT_EQ(info["teams"][1]["name"], "away");
  EXPECT_EQ(info["field"]["goal_width"], 0.8);
  EXPECT_EQ(http_request(port(), http::verb::post, "/api/match").status, 405u);
  EXPECT_EQ(http_get(port(), "/api/nothing").status, 404u);
  const json logs = json::parse(http_get(port(), "/api/logs").body);
  ASSERT_EQ(logs["logs"].size(), 1u);
  const std::string name = logs["logs"][0]["name"];
  const HttpAnswer log = http_get(port(), "/api/logs/" + name);
  EXPECT_EQ(log.status, 200u);
  EXPECT_EQ(log.content_type, "application/x-ndjson");
  EXPECT_EQ(http_get(port(), "/api/logs/..%2fsecret.txt").status, 404u);
  const json playbook = json::parse(http_get(port(), "/api/playbooks/away").body);
  EXPECT_EQ(playbook["team"], 1);
  EXPECT_EQ(playbook["path"], "clockwork_orange_2001.play");
}

TEST_F(ServerTest, StoppingLeavesACompleteLogAndClosesViewersGoingAway) {
  start();
  Client viewer(port());
  viewer.auth(kHomeToken);
  EXPECT_EQ(viewer.command({{"type", "timeout"}})["type"], "ack");
  viewer.next_of("state");
  const std::string path = server_->log_path();
  std::thread stopper([&] { server_->stop(); });  // as SIGTERM does
  const beast::error_code ec = viewer.read_until_closed();
  stopper.join();
  EXPECT_EQ(ec, websocket::error::closed) << ec.message();
  EXPECT_EQ(viewer.reason().code, websocket::close_code::going_away);
  std::string error;
  const auto log = sim::match::read_match_log(read_text(path), error);
  ASSERT_TRUE(log) << error;
  ASSERT_TRUE(log->end.has_value()) << "no end record";
  EXPECT_FALSE(log->end->finished);
  bool coach_logged = false;
  for (const auto& e : log->events) {
    const auto* call = e.as<sim::match::event::Coach>();
    if (call != nullptr && call->action == sim::match::CoachAction::Timeout && call->accepted) {
      coach_logged = true;
    }
  }
  EXPECT_TRUE(coach_logged);
}

// The protocol's state and events are the log's own records (docs/protocol.md): a log made of
// the server's header line and the messages as they came reads back with the log's reader.
TEST_F(ServerTest, TheStateAndEventsMessagesAreTheLogsRecords) {
  start();
  Client viewer(port());
  const json state = viewer.next_of("state");
  const json events = viewer.next_of("events");
  EXPECT_TRUE(state["seq"].is_number_integer());
  EXPECT_TRUE(state["sent_at"].is_number());
  const std::string header =
      read_text(server_->log_path()).substr(0, read_text(server_->log_path()).find('\n') + 1);
  std::string text = header + state.dump() + "\n";
  for (const json& e : events["events"]) text += e.dump() + "\n";
  std::string error;
  const auto log = sim::match::read_match_log(text, error);
  ASSERT_TRUE(log) << error << "\n" << text;
  ASSERT_EQ(log->states.size(), 1u);
  EXPECT_EQ(log->states[0].robots.size(), 8u);
  EXPECT_EQ(log->states[0].teams[0].playbook, "cmpack_legged.play");
  EXPECT_EQ(log->events.size(), events["events"].size());
}

// The adaptive playbook of docs/language.md ("Weighted selection and adaptation"): three plays
// of WEIGHT 1, 2 and 1.5, learnt with exp3 from every outcome kind.
std::string adaptive_playbook_path() {
  return std::string(HUDDLE_SOURCE_DIR) + "/tests/compiler/testdata/valid/adaptive.play";
}
const json kAdaptiveWeights = json::array({1.0, 2.0, 1.5});

const json& home_adaptation(const json& state) { return state["teams"][0]["adaptation"]; }

// docs/protocol.md, "Commands": the learnt weights reach every viewer in the state frames and the
// outcomes that moved them in the events; the coach freezes, resets and thaws them in a timeout,
// each call answered by the match and logged.
TEST_F(ServerTest, ACoachFreezesResetsAndThawsTheLearntWeightsInATimeout) {
  start([](ServeOptions& o) {
    o.home = adaptive_playbook_path();
    o.speed = 10;  // outcomes within a few seconds of wall time
  });
  Client home(port());
  EXPECT_EQ(home.auth(kHomeToken)["allowed"], json::array({"auth", "timeout"}));
  // Play is on: freezing is a strategy change, refused by the match.
  const json early = home.command({{"type", "freeze_weights"}, {"frozen", true}});
  EXPECT_EQ(early["code"], "not_allowed") << early.dump();
  // An outcome event carries every play's weight after it.
  const json outcome = home.next_where(
      [](const json& m) {
        if (m["type"] != "events") return false;
        for (const json& e : m["events"]) {
          if (e["event"] == "outcome" && e["team"] == 0) return true;
        }
        return false;
      },
      std::chrono::seconds(30));
  for (const json& e : outcome["events"]) {
    if (e["event"] == "outcome") {
      EXPECT_EQ(e["weights"].size(), 3u) << e.dump();
    }
  }
  // The state frames carry the weights once learning has moved them from the playbook's; the
  // away team's playbook does not adapt.
  const json learnt = home.state_where([](const json& s) {
    return home_adaptation(s)["version"].get<int>() > 0 &&
           home_adaptation(s)["weights"] != kAdaptiveWeights;
  });
  EXPECT_EQ(home_adaptation(learnt)["frozen"], false);
  EXPECT_TRUE(learnt["teams"][1]["adaptation"].is_null()) << learnt["teams"][1].dump();

  EXPECT_EQ(home.command({{"type", "timeout"}, {"id", 1}})["type"], "ack");
  EXPECT_EQ(home.next_of("allowed")["allowed"],
            json::array({"auth", "resume", "force_play", "set_weights", "freeze_weights",
                         "reset_weights", "upload_playbook"}));
  EXPECT_EQ(home.command({{"type", "freeze_weights"}, {"frozen", true}, {"id", 2}})["command"],
            "freeze_weights");
  const json frozen =
      home.state_where([](const json& s) { return home_adaptation(s)["frozen"].get<bool>(); });
  EXPECT_NE(home_adaptation(frozen)["weights"], kAdaptiveWeights) << "frozen as learnt";
  EXPECT_EQ(home.command({{"type", "reset_weights"}, {"id", 3}})["command"], "reset_weights");
  const json reset = home.state_where(
      [](const json& s) { return home_adaptation(s)["weights"] == kAdaptiveWeights; });
  EXPECT_EQ(home_adaptation(reset)["frozen"], true) << "a reset keeps the weights frozen";
  EXPECT_EQ(home.command({{"type", "freeze_weights"}, {"frozen", false}})["type"], "ack");
  home.state_where([](const json& s) { return !home_adaptation(s)["frozen"].get<bool>(); });

  const std::string log_path = server_->log_path();
  server_->stop();
  std::vector<json> calls;
  for (const json& call : coach_events(log_records(log_path))) {
    if (call["action"] == "freeze_weights" || call["action"] == "reset_weights") {
      calls.push_back(call);
    }
  }
  ASSERT_EQ(calls.size(), 4u);
  EXPECT_EQ(calls[0]["accepted"], false);
  EXPECT_EQ(calls[0]["refusal"], "not_allowed");
  EXPECT_EQ(calls[1]["action"], "freeze_weights");
  EXPECT_EQ(calls[1]["frozen"], true);
  EXPECT_EQ(calls[2]["action"], "reset_weights");
  EXPECT_EQ(calls[3]["frozen"], false);
  for (std::size_t i = 1; i < calls.size(); ++i) EXPECT_EQ(calls[i]["accepted"], true);
}

TEST_F(ServerTest, FreezeAndResetAreRefusedForATeamThatDoesNotAdapt) {
  start();
  auto home = coach_in_timeout(0);
  // Not offered: the team's playbook has no ADAPT line.
  EXPECT_EQ(home->next_of("allowed")["allowed"],
            json::array({"auth", "resume", "force_play", "set_weights", "upload_playbook"}));
  for (const json& command :
       {json{{"type", "freeze_weights"}, {"frozen", true}}, json{{"type", "reset_weights"}}}) {
    const json refused = home->command(command);
    EXPECT_EQ(refused["code"], "not_allowed") << refused.dump();
    EXPECT_NE(refused["message"].get<std::string>().find("does not adapt (no ADAPT line)"),
              std::string::npos)
        << refused.dump();
  }
  EXPECT_TRUE(home->next_of("state")["teams"][0]["adaptation"].is_null());
  const json mistyped = home->command({{"type", "freeze_weights"}, {"frozen", "yes"}});
  EXPECT_EQ(mistyped["code"], "bad_field") << mistyped.dump();
}

}  // namespace
}  // namespace huddle::server
