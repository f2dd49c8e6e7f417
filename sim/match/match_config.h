// What a match is: the league profile, both playbooks, the seed, the halves, each team's radio,
// the cameras, the referee's rules, the scripted faults and coach, and whether it is a trial. Plain
// data with defaults and units, like Box2D's b2DefaultWorldDef(): default_match_config() fills
// everything but the playbooks.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ir/ir.h"
#include "sim/match/fault_script.h"
#include "sim/match/trial.h"
#include "sim/net/network.h"
#include "sim/perception/camera.h"
#include "sim/referee/referee.h"

namespace huddle::sim::match {

struct TeamSetup {
  // The team's compiled playbook (required). Shared, not copied: a server can hand the same
  // compiled playbook to many matches. Its TEAM is the number of robots the team fields.
  std::shared_ptr<const ir::Playbook> playbook;
  // Runs this scheme instead of the playbook's COORDINATION (to compare schemes on one
  // playbook); unset: the playbook's own.
  std::optional<ir::Scheme> scheme;
  // ADAPT: the weights the team learnt in an earlier match, one per play in playbook order, to
  // start from instead of its WEIGHT lines (`huddle run --home-weights`, an experiment's
  // league); each within the playbook's BOUNDS. Unset: the WEIGHT lines.
  std::optional<std::vector<double>> start_weights;
};

struct MatchConfig {
  // physics::find_profile name: "legged" (McMillen–Veloso) or "midsize" (Spaan et al.). The
  // match uses the profile with two changes: `half_seconds` below, and team_size set to the
  // playbooks' TEAM (both must agree), so a TEAM 3 playbook plays three a side on the same field.
  std::string profile = "legged";
  // [0] home (defends negative x), [1] away. A trial without opponents needs no away playbook
  // and ignores one given.
  std::array<TeamSetup, 2> teams;
  // The match seed. Every random stream derives from it: the referee's (RefereeConfig::seed is
  // replaced by a value derived from it), each team's radio (NetworkConfig::seed likewise) and
  // each robot's camera (Random::stream(seed, "perception", robot index)).
  std::uint64_t seed = 1;
  // s of play per half; unset: the profile's (600 s, "two game halves of ten minutes each").
  std::optional<double> half_seconds;
  // Each team's own radio (latency, jitter, loss, rate cap), index = team: the teams' radios are
  // separate networks, so one team can be studied under a degraded radio while the other's is
  // clean. The fault script's network outages are added to the team's `outages`.
  std::array<net::NetworkConfig, 2> network = {net::default_network_config(),
                                               net::default_network_config()};
  // Every robot's camera and self-localisation; unset: the profile's (legged_camera() or
  // midsize_camera()).
  std::optional<perception::CameraModel> camera;
  referee::RefereeConfig referee = referee::default_referee_config();
  FaultScript faults;  // the experiment's scripted faults (fault_script.h)
  // Set: the match is a trial (trial.h, the rules in sim/referee/referee.h): it starts in play
  // from the set-up's poses and ends at the first of its endings, not at full time.
  std::optional<TrialSetup> trial;
  // The experiment's coach (trial.h), in a trial or a match: applied at its times whatever the
  // phase (equal times in the order given). The live coach's calls keep their rules.
  std::vector<ScheduledCoachAction> coach_schedule;
  // Hz of match time: how often the log records the full state (docs/log.md). At most one per
  // tick; 10 Hz resolves role changes to a tenth of a second, and events carry exact times.
  double state_rate = 10.0;
  // Run the agents' decisions on a thread of their own, overlapping each frame's physics (the
  // robots decide frame k while physics steps to frame k+1; their decisions take effect then
  // either way, match.h). The match is the same bit for bit; only the wall time differs, and the
  // thread spins briefly between frames. `huddle run` uses it on a machine with two cores; a
  // server, pacing matches in real time, does not. Not part of the log's configuration.
  bool agents_thread = false;
};

// Robots the team fields: the playbooks' TEAM, but 0 for the away team of a trial without
// opponents.
int fielded_robots(const MatchConfig& config, int team, int team_size);

// Every field at its default for `profile` (the camera left to the profile).
MatchConfig default_match_config(std::string_view profile = "legged");

// What a user chooses about a match beside its playbooks: the options `huddle run` and `huddle
// serve` both take (cli/flags.h reads and checks them from the command line), with the defaults
// of both. Unset optionals leave the profile's, the referee's and sim/net's defaults.
struct MatchOptions {
  std::string profile = "legged";          // a name find_profile knows
  std::uint64_t seed = 1;                  // MatchConfig::seed
  std::optional<double> half_seconds;      // s of play per half, > 0
  std::optional<double> halftime_seconds;  // s of the break between the halves, >= 0
  std::optional<double> latency;           // s, both radios' one-way delay, >= 0
  std::optional<double> jitter;            // s, both radios' uniform jitter, >= 0
  std::optional<double> loss;              // fraction of both radios' messages lost, 0..1
  // Scripted penalties, crashes, leader crashes and radio outages (fault_script.h), in the
  // order given; times in s of match time.
  FaultScript faults;
  std::optional<double> penalty_rate;  // random penalties per robot per minute of play, >= 0
  std::optional<double> crash_rate;    // random crashes per robot per minute of play, >= 0
};

// default_match_config(options.profile) with `options` over it; the playbooks are the caller's.
MatchConfig match_config(const MatchOptions& options);

// The camera a profile's robots carry: midsize_camera() for "midsize", legged_camera() otherwise.
perception::CameraModel profile_camera(std::string_view profile);

// What is wrong with a configuration, one readable line per problem; empty when the match can
// be played. Match's constructor throws std::invalid_argument listing these.
std::vector<std::string> match_config_problems(const MatchConfig& config);

// A number as the match's problems and refusals write it: "0.05", "100" (printf's %g).
std::string number_text(double value);

// An ADAPT's bounds as the messages that refuse a weight outside them (ir::within_bounds) name
// them, "BOUNDS 0.2 3": the learnt weights a match starts from, a weights file's, the coach's.
std::string bounds_text(const ir::Adaptation& adaptation);

// The problems as the one message `huddle run` and `huddle serve` refuse a configuration with,
// "the match cannot be played:" and an indented line each; nullopt when it can be played.
std::optional<std::string> unplayable(const MatchConfig& config);

// The configuration as one compact JSON object, keys in a fixed order, for the log's header
// (docs/log.md): everything but the playbooks themselves, which the header names and hashes.
// Defined in record_json.cpp.
std::string match_config_json(const MatchConfig& config);

}  // namespace huddle::sim::match
