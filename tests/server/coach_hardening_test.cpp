// What one client can no longer do to the match and to everyone else (docs/protocol.md, "Limits"):
// freeze the match with uploads, flood it with commands, pile up replies it never reads, have a
// refused command's text echoed to every viewer, guess tokens at full speed, or slip a close
// code or an oversized frame past the protocol's rules. A real server and real clients
// (server_fixture.h); counts and generous windows, not tight timings.
#include <thread>

#include "server/login_guard.h"
#include "sim/match/match_log.h"
#include "tests/server/server_fixture.h"

namespace huddle::server {
namespace {

using namespace huddle::server::test_support;

// The home playbook padded with unused predicates to about 60 KB: valid, and slow enough to
// compile that a burst of them used to stop the match.
std::string large_valid_playbook() {
  std::string source = playbook_text("cmpack_legged.play");
  const std::string anchor = "# --- Roles of our own";
  std::string padding;
  for (int i = 0; source.size() + padding.size() < 60000; ++i) {
    padding += "PREDICATE padding" + std::to_string(i) + " = ball.x > " + std::to_string(i % 5) +
               ".5 and ourActive < theirActive HOLD 1\n";
  }
  source.insert(source.find(anchor), padding);
  return source;
}

// The home playbook with 100 errors, each quoting a 500-byte name: its upload_result is about
// 70 KB.
std::string playbook_with_long_errors() {
  std::string source = playbook_text("cmpack_legged.play");
  const std::string anchor = "# --- Roles of our own";
  std::string bad;
  for (int i = 0; i < 100; ++i) {
    bad += "PREDICATE bad" + std::to_string(i) + " = nosuch" + std::to_string(i) +
           std::string(500, 'x') + " > 1\n";
  }
  source.insert(source.find(anchor), bad);
  return source;
}

// Reads until the server closes the connection, for at most `limit` (state frames never stop
// coming, so Client::read_until_closed would wait for ever on a server that does not close).
// The close reason is then the client's reason().
bool closed_within(Client& client, std::chrono::seconds limit = std::chrono::seconds(10)) {
  const auto end = Clock::now() + limit;
  try {
    while (Clock::now() < end) client.next();
  } catch (const std::runtime_error&) {
    return true;
  }
  return false;
}

json upload(const std::string& source, int id) {
  return {{"type", "upload_playbook"}, {"source", source}, {"id", id}};
}

using ServerHardeningTest = ServerTest;

TEST_F(ServerHardeningTest, AnUploadBurstLeavesTheMatchRunningAndTheOtherCoachAnswered) {
  start();
  auto home = coach_in_timeout(0);
  Client away(port());
  away.auth(kAwayToken);
  Client viewer(port());
  viewer.next_of("state");
  const std::string source = large_valid_playbook();
  ASSERT_LT(source.size() + 100, 65536u);
  // 150 uploads at once: each used to be compiled on the match thread, one after the other.
  for (int i = 0; i < 150; ++i) home->send(upload(source, 100 + i));
  json answer = away.command({{"type", "timeout"}, {"id", 7}});
  EXPECT_EQ(answer["id"], 7) << answer.dump();
  EXPECT_EQ(answer["code"], "not_allowed") << "a timeout is already running: " << answer.dump();
  // The viewer keeps getting state frames (each within the client's 10 s) and the match clock
  // keeps running: over 60 frames (3 s of the server's clock), at least a quarter as fast as the
  // wall clock, where compiling on the match thread stopped it for the whole burst.
  const json first = viewer.next_of("state");
  json last = first;
  for (int states = 0; states < 60; ++states) last = viewer.next_of("state");
  const double wall = last["sent_at"].get<double>() - first["sent_at"].get<double>();
  EXPECT_GE(last["t"].get<double>() - first["t"].get<double>(), 0.25 * wall)
      << "the match clock stood still";
  // The first upload was compiled and installed; the others were refused at once, `busy` while
  // it compiled or `rate_limited` beyond the rate (which of the two depends on how fast the
  // server reads them).
  int installed = 0;
  int refused = 0;
  home->next_where([&](const json& m) {
    if (m["type"] == "upload_result" && m.value("ok", false)) ++installed;
    const std::string code = m.value("code", "");
    if (code == "busy" || code == "rate_limited") ++refused;
    return installed >= 1 && refused >= 1;
  });
  EXPECT_GE(installed, 1);
  EXPECT_GE(refused, 1);
}

TEST_F(ServerHardeningTest, ASecondUploadWhileOneIsPendingIsBusy) {
  start();
  auto home = coach_in_timeout(0);
  const std::string source = large_valid_playbook();
  home->send(upload(source, 1));
  home->send(upload(source, 2));
  json first_answer;
  json second_answer;
  for (int i = 0; i < 2; ++i) {
    const json m = home->answer();
    (m["id"] == 1 ? first_answer : second_answer) = m;
  }
  EXPECT_EQ(first_answer["type"], "upload_result") << first_answer.dump();
  EXPECT_EQ(first_answer["ok"], true) << first_answer.dump();
  EXPECT_EQ(second_answer["type"], "error") << second_answer.dump();
  EXPECT_EQ(second_answer["code"], "busy") << second_answer.dump();
  EXPECT_NE(second_answer["message"].get<std::string>().find("being compiled"), std::string::npos)
      << second_answer.dump();
  // Once answered, the next upload is taken.
  const json again = home->command(upload(source, 3));
  EXPECT_EQ(again["type"], "upload_result") << again.dump();
  EXPECT_EQ(again["ok"], true) << again.dump();
}

TEST_F(ServerHardeningTest, AFloodOfCommandsIsRateLimitedAndTheConnectionStaysUsable) {
  start();
  Client flood(port());
  flood.next_of("hello");
  for (int i = 0; i < 1000; ++i) flood.send({{"type", "timeout"}, {"id", i}});
  // Time for the bucket to fill again.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  flood.send({{"type", "timeout"}, {"id", 5000}});
  int answered = 0;
  int limited = 0;
  std::string notice;
  const json last = flood.next_where([&](const json& m) {
    if (m["type"] != "error") return false;
    if (m["code"] == "rate_limited") {
      ++limited;
      notice = m["message"];
    } else {
      ++answered;
    }
    return m["id"] == 5000;
  });
  EXPECT_EQ(last["id"], 5000);
  EXPECT_EQ(last["code"], "not_authorised") << last.dump();
  EXPECT_GE(limited, 1);
  EXPECT_LE(limited, 5) << "at most one rate_limited error a second";
  EXPECT_NE(notice.find("at most 20 a second"), std::string::npos) << notice;
  EXPECT_LE(answered, 200) << "40 at once and 20 a second were to be answered, not 1000";
  EXPECT_GE(answered, 40);
}

TEST_F(ServerHardeningTest, ACoachThatNeverReadsIsClosedWhenItsRepliesPileUp) {
  start();
  // A tiny receive buffer, and nothing read after the timeout's answer.
  Client slow(port(), 4096);
  slow.auth(kHomeToken);
  ASSERT_EQ(slow.command({{"type", "timeout"}})["type"], "ack");
  ASSERT_EQ(server_->sessions(), 1u);
  const std::string source = playbook_with_long_errors();
  ASSERT_LT(source.size() + 100, 65536u);
  // Uploads with 70 KB answers each, paced under the rate limit, until the server closes the
  // connection: about 60 answers make 4 MiB (an upload sent while the previous one compiles is
  // answered `busy`, a small message: a loaded machine only takes more uploads to get there).
  // 600 uploads (7 s of them at the least) end a test whose server never closes.
  for (int i = 0; i < 600 && server_->sessions() > 0; ++i) {
    try {
      slow.send(upload(source, i));
    } catch (const boost::system::system_error&) {
      break;  // the server closed the connection: what this test waits for
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(55));
  }
  EXPECT_TRUE(eventually([&] { return server_->sessions() == 0; }))
      << "the server still queues replies for a coach who never reads them";
}

// Clients whose socket takes no more (a tiny receive buffer, nothing read) while the server has
// only state frames to send: once each has a state frame stuck in its write, every state frame
// published replaces its waiting one, so the replacements counted grow by one a frame for each.
void stall(Server& server, std::uint64_t clients) {
  const std::int64_t f0 = server.frames();
  const std::uint64_t r0 = server.replaced_states();
  // 120 frames (2 s at 60 Hz) of about 3 KB each: several times what the sockets' buffers hold.
  ASSERT_TRUE(eventually([&] {
    return server.frames() >= f0 + 120 && server.replaced_states() >= r0 + clients * 60;
  })) << "the stalled clients' sockets never filled";
}

// The slow-client policy at its edge (docs/protocol.md, "A slow client"): 256 messages may wait
// besides the state frame, the 257th closes with 1008 and the reason, and a client that takes
// nothing of its socket is dropped. After full time the match sends nothing but state frames,
// so the messages that wait are exactly those this test makes: one `coach_joined` to every home
// coach for each connection that signs in as home. One I/O lane, so that a client's answer comes
// after everything the server did before it.
TEST_F(ServerHardeningTest, TheTwoHundredAndFiftySeventhWaitingMessageClosesASlowClient) {
  start([](ServeOptions& o) {
    finish_quickly(o);
    o.rate = 60;
    o.io_threads = 1;
    o.max_per_address = 0;
  });
  Client closed(port(), 4096);   // 257 messages, then reads: gets the reason
  Client kept(port(), 4096);     // 256 messages, then reads: gets them all
  Client dropped(port(), 4096);  // 257 messages, never reads
  closed.auth(kHomeToken);
  dropped.auth(kHomeToken);
  const std::int64_t signed_in = server_->frames();
  for (Client* c : {&closed, &kept, &dropped}) {
    c->state_where([&](const json& s) { return full_time(s) && s["seq"] > signed_in; });
  }
  stall(*server_, 3);

  // One home coach more: 1 waiting at `closed` and `dropped`. Then `kept` signs in: its hello
  // waits there, and a second coach_joined at the other two (the first coach reads it: done).
  {
    Client first(port());
    first.auth(kHomeToken);
    kept.send({{"type", "auth"}, {"token", kHomeToken}});
    EXPECT_EQ(first.next_of("coach_joined")["coaches"], 4);
  }
  // 255 more: 256 waiting at `kept`, 257 at the others.
  for (int i = 0; i < 255; ++i) {
    Client coach(port());
    coach.auth(kHomeToken);
    if (i == 254) {
      EXPECT_EQ(coach.command({{"type", "resume"}})["code"], "not_allowed");
    }
  }

  EXPECT_EQ(closed.read_until_closed(), websocket::error::closed);
  EXPECT_EQ(closed.reason().code, websocket::close_code::policy_error);
  EXPECT_EQ(std::string(closed.reason().reason.c_str()),
            "too slow: more than 256 messages waiting");

  const std::int64_t later = server_->frames();
  int hellos = 0;
  int joined = 0;
  kept.next_where([&](const json& m) {
    if (m["type"] == "hello") ++hellos;
    if (m["type"] == "coach_joined") ++joined;
    return joined == 255;
  });
  EXPECT_EQ(hellos, 1);
  EXPECT_EQ(joined, 255) << "256 waiting messages, every one delivered";
  EXPECT_GT(kept.state_where([&](const json& s) { return s["seq"] > later; })["seq"], later);

  EXPECT_TRUE(eventually([&] { return server_->sessions() == 1; }))
      << server_->sessions() << " sessions: the one that reads nothing was not dropped";
}

TEST_F(ServerHardeningTest, ARefusedForcePlayWithAHugeNameReachesNoViewerAndIsClippedInTheLog) {
  start();
  Client viewer(port());
  viewer.next_of("state");
  Client home(port());
  home.auth(kHomeToken);
  const std::string name = std::string(60000, 'Z');
  const json refused = home.command({{"type", "force_play"}, {"play", name}, {"id", 3}});
  EXPECT_EQ(refused["code"], "not_allowed") << "play is on";
  EXPECT_LT(home.last_text().size(), 1000u);
  // A call carried out after it: nothing the viewer gets up to that call's event carries the
  // name, and the first coach event it gets is that call's.
  EXPECT_EQ(home.command({{"type", "timeout"}})["type"], "ack");
  const json events = viewer.next_where([&](const json& m) {
    EXPECT_EQ(viewer.last_text().find(std::string(100, 'Z')), std::string::npos) << m["type"];
    return m["type"] == "events" && !coach_events(m["events"]).empty();
  });
  const json call = coach_events(events["events"]).front();
  EXPECT_EQ(call["action"], "timeout") << call.dump();
  EXPECT_EQ(call["accepted"], true) << call.dump();
  // The match log has the refused call, its name clipped.
  const std::string log_path = server_->log_path();
  server_->stop();
  const std::vector<json> calls = coach_events(log_records(log_path));
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0]["action"], "force_play");
  EXPECT_EQ(calls[0]["accepted"], false);
  const std::string play = calls[0]["play"];
  EXPECT_LT(play.size(), 100u) << play.substr(0, 200);
  EXPECT_NE(play.find("60000 bytes"), std::string::npos) << play.substr(0, 200);
}

TEST_F(ServerHardeningTest, WrongTokensBackOffAndTheTenthFailureCloses) {
  start();
  Client guesser(port());
  guesser.next_of("hello");
  // Sent together: the second arrives within the first failure's 0.1 s backoff.
  guesser.send({{"type", "auth"}, {"token", "guess-1"}, {"id", 1}});
  guesser.send({{"type", "auth"}, {"token", "guess-2"}, {"id", 2}});
  const json first = guesser.answer();
  EXPECT_EQ(first["code"], "bad_token") << first.dump();
  const json second = guesser.answer();
  EXPECT_EQ(second["code"], "rate_limited") << second.dump();
  EXPECT_NE(second["message"].get<std::string>().find("wait"), std::string::npos) << second.dump();
  for (int i = 3; i <= 10; ++i) {
    guesser.send({{"type", "auth"}, {"token", "guess-" + std::to_string(i)}, {"id", i}});
  }
  EXPECT_TRUE(closed_within(guesser));
  EXPECT_EQ(guesser.reason().code, websocket::close_code::policy_error);
  EXPECT_EQ(std::string(guesser.reason().reason.c_str()), "too many failed logins");
}

TEST_F(ServerHardeningTest, ARightTokenWorksOnceTheBackoffIsOver) {
  start();
  Client coach(port());
  coach.next_of("hello");
  coach.send({{"type", "auth"}, {"token", "a-wrong-token"}, {"id", 1}});
  coach.send({{"type", "auth"}, {"token", kHomeToken}, {"id", 2}});
  const json wrong = coach.answer();
  EXPECT_EQ(wrong["code"], "bad_token");
  EXPECT_FALSE(wrong.contains("retry_after")) << "a wrong token is not worth sending again";
  const json early = coach.answer();
  EXPECT_EQ(early["code"], "rate_limited") << "not even the right token during the backoff";
  // The refusal says when to send it again (what the viewer does by itself), and then it works.
  ASSERT_TRUE(early.contains("retry_after") && early["retry_after"].is_number()) << early.dump();
  const double retry_after = early["retry_after"];
  EXPECT_GT(retry_after, 0);
  EXPECT_LE(retry_after, LoginGuard::kFirstBackoffSeconds);
  std::this_thread::sleep_for(std::chrono::duration<double>(retry_after));
  coach.auth(kHomeToken);
  EXPECT_EQ(coach.command({{"type", "timeout"}, {"id", 3}})["type"], "ack");
}

TEST_F(ServerHardeningTest, ASecondCoachOfATeamCoachesTooAndTheFirstIsTold) {
  start();
  Client first(port());
  first.auth(kHomeToken);
  Client second(port());
  second.auth(kHomeToken);
  json joined = first.next_of("coach_joined");
  EXPECT_EQ(joined["team"], 0);
  EXPECT_EQ(joined["coaches"], 2);
  EXPECT_EQ(second.command({{"type", "timeout"}, {"id", 1}})["type"], "ack");
  EXPECT_EQ(first.command({{"type", "resume"}, {"id", 2}})["type"], "ack")
      << "both connections coach the team";
}

TEST_F(ServerHardeningTest, ACloseCodeFrom5000FailsTheConnectionWith1002) {
  start();
  Client client(port());
  client.next_of("hello");
  beast::error_code ec;
  client.stream().close(websocket::close_reason(static_cast<std::uint16_t>(5000)), ec);
  EXPECT_EQ(client.reason().code, websocket::close_code::protocol_error)
      << "the server echoed " << client.reason().code;
  // A valid code is still echoed.
  Client other(port());
  other.next_of("hello");
  other.stream().close(websocket::close_reason(static_cast<std::uint16_t>(4000)), ec);
  EXPECT_EQ(static_cast<int>(other.reason().code), 4000);
}

TEST_F(ServerHardeningTest, AFrameDeclaringTwoMebibytesGets1009WithTheReason) {
  start();
  Client big(port());
  big.next_of("hello");
  // One frame, not the client's default fragments of a few KB each.
  big.stream().auto_fragment(false);
  big.send_text(std::string(2 << 20, ' '));
  EXPECT_TRUE(closed_within(big));
  EXPECT_EQ(big.reason().code, websocket::close_code::too_big);
  EXPECT_EQ(std::string(big.reason().reason.c_str()), "message too big (limit 65536 bytes)");
}

}  // namespace
}  // namespace huddle::server
