// Helpers for the match tests: compile a playbook of plays/, a short match configuration, play a
// match to its log and read it back.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "sim/match/match.h"
#include "sim/match/match_log.h"

namespace huddle::sim::match::testing_support {

// A playbook of plays/ by file name, compiled as `huddle run` compiles it, with `extra`
// declarations appended (such as "LEADER 1"); fails the test and returns nullptr when it does not
// compile.
inline std::shared_ptr<const ir::Playbook> compile_play(const std::string& name,
                                                        const std::string& extra = "") {
  const std::filesystem::path path = std::filesystem::path(HUDDLE_SOURCE_DIR) / "plays" / name;
  std::string error;
  const std::optional<std::string> text = diag::read_file(path.string(), error);
  EXPECT_TRUE(text.has_value()) << "cannot read " << path << ": " << error;
  if (!text) return nullptr;
  // Not compile_file: `extra` is compiled as part of the file.
  diag::SourceManager sources;
  compiler::CompileOutput output =
      compiler::compile_text(sources, name, *text + "\n" + extra + "\n");
  EXPECT_TRUE(output.playbook.has_value()) << name << " does not compile";
  if (!output.playbook) return nullptr;
  return std::make_shared<const ir::Playbook>(std::move(*output.playbook));
}

// A short match: halves of `half_seconds` and a one-second halftime, so that a Debug test suite
// plays many matches in well under a minute. Everything else at its default.
inline MatchConfig short_config(const std::string& home, const std::string& away,
                                double half_seconds = 5, const std::string& profile = "legged") {
  MatchConfig config = default_match_config(profile);
  config.teams[0].playbook = compile_play(home);
  config.teams[1].playbook = compile_play(away);
  config.half_seconds = half_seconds;
  config.referee.halftime_seconds = 1;
  config.seed = 7;
  return config;
}

// Plays the whole match and returns its log.
inline std::string play_to_log(MatchConfig config) {
  StringLogSink sink;
  Match match(std::move(config), &sink);
  match.run();
  return sink.take();
}

// Plays the match up to match time `until` (s), closes the log there and returns it: a test
// that looks at the first seconds need not play the rest.
inline std::string play_to_log(MatchConfig config, double until) {
  StringLogSink sink;
  Match match(std::move(config), &sink);
  while (match.time() < until - 1e-9 && !match.finished()) match.tick();
  match.finish();
  return sink.take();
}

inline MatchLog read_log(const std::string& text) {
  std::string error;
  std::optional<MatchLog> log = read_match_log(text, error);
  EXPECT_TRUE(log.has_value()) << error;
  return log ? std::move(*log) : MatchLog{};
}

// Every play of the team's playbook weighted `weight`, as Match::set_weights takes weights.
inline std::vector<PlayWeight> every_play_weighted(const Match& match, int team, double weight) {
  std::vector<PlayWeight> weights;
  for (const ir::Play& play : match.playbook(team).plays) weights.push_back({play.name, weight});
  return weights;
}

// The pinned match of every kind of fault and of coach call: CMPack's plays against Clockwork
// Orange 2002's utility, halves of 8 s; an away radio outage from 2 to 3.5 s, a home partition of
// robots 1 and 2 from 9 to 10 s, the home leader's crash at 3 s, away #3 penalised at 1.5 s for
// 2 s. Play it with CoachCallsAtFiveSeconds.
inline MatchConfig every_fault_config() {
  MatchConfig config = short_config("cmpack_legged.play", "clockwork_orange_2002.play", 8);
  config.faults.network_outages.push_back({1, 2.0, 3.5, {}});
  config.faults.network_outages.push_back({0, 9.0, 10.0, {1, 2}});
  config.faults.leader_crashes.push_back({0, 3.0});
  config.faults.robot_faults.push_back({physics::RobotId{1, 3}, 1.5, 2.0, false});
  return config;
}

// Every kind of coach call, once, when match time first reaches 5 s: the away coach calls a
// timeout and forces Intercept (and a play its playbook lacks, refused), the home coach sets
// every weight to 2 and uploads its playbook again, and half a second later the away coach
// resumes. Called after every tick.
struct CoachCallsAtFiveSeconds {
  bool done = false;
  void operator()(Match& match) {
    if (done || match.time() < 5.0) return;
    done = true;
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
};

// The header of a hand-made log (the metrics' tests write their logs record by record): both
// teams of `team_size` robots under `scheme`, with `plays` (the first the default) and `roles`;
// a tick of 0.01 s and one state record a second.
inline LogHeader hand_made_header(const std::string& profile, int team_size, double half_seconds,
                                  const std::string& scheme, std::vector<std::string> plays,
                                  std::vector<std::string> roles) {
  LogHeader h;
  h.profile = profile;
  h.team_size = team_size;
  h.half_seconds = half_seconds;
  h.step_seconds = 0.01;
  h.state_rate = 1;
  for (int t = 0; t < 2; ++t) {
    LogTeam& team = h.teams[static_cast<std::size_t>(t)];
    team.team = t;
    team.name = t == 0 ? "home.play" : "away.play";
    team.scheme = scheme;
    team.team_size = team_size;
    team.default_play = plays.front();
    team.plays = plays;
    team.roles = roles;
  }
  return h;
}

// An event of one kind with its time: its fields and `time` side by side.
template <class Event>
struct Timed : Event {
  double time = 0;
};

// The events of one kind (event::RoleChange, …), in log order.
template <class Event>
std::vector<Timed<Event>> events_of(const MatchLog& log) {
  std::vector<Timed<Event>> out;
  for (const EventRecord& record : log.events) {
    if (const Event* e = record.as<Event>()) out.push_back(Timed<Event>{*e, record.time});
  }
  return out;
}

// The last state record at or before `time` (s); the first one if none is.
inline const StateRecord& state_at(const MatchLog& log, double time) {
  const StateRecord* best = &log.states.front();
  for (const StateRecord& s : log.states) {
    if (s.time <= time + 1e-9) best = &s;
  }
  return *best;
}

}  // namespace huddle::sim::match::testing_support
