// The referee: it sees the true state (it is the referee), runs the game's clock and states, and
// drives the PhysicsWorld with its hands (placing the ball and robots, taking robots off).
//
// Two clocks. Match time runs every step from the first kickoff to full time, pauses included;
// it is what the network, the agents and the fault script run on. The game clock (half and game
// time left) runs only while the ball is in play and stops in every pause: kickoff set-up, after
// a goal, halftime and timeouts. Physics is not stepped during a pause: robots and ball stand
// where the referee left them, as on a field where play has been whistled dead.
//
// The rules, kept simple and the same for both profiles (each described where it is applied in
// referee.cpp):
// - Kickoff: both teams in their formation (kickoff_pose), ball on the centre spot; the
//   opponents of the kicking team are kept outside keep_away_radius until the kicking team
//   touches the ball or keep_away_seconds of play pass. A goal is followed by a pause, then the
//   conceding team's kickoff. The first half's kickoff is RefereeConfig::first_kickoff_team's,
//   the second half's the other team's; teams keep their ends.
// - Ball out: over a touchline, a throw-in for the team that did not touch it last, at the
//   crossing point moved restart_inset inside the line. Over a goal line outside the goal: a goal
//   kick from the goal-area corner on that side if the attackers touched it last (or nobody did),
//   a corner from the corner spot (restart_inset inside both lines) if the defenders did. The team
//   that put it out is kept away while the other takes it.
// - Stalled ball: if the ball stays within stall_radius of one spot for stall_seconds of play
//   (hardly moving, or pinned by robots), it is dropped at that spot moved out of the goal areas
//   and restart_inset inside the lines, and every robot is kept away for keep_away_seconds.
// - Penalties take a robot off for penalty_seconds of match time; it comes back on its own half
//   beside the halfway line, at the touchline farther from the ball. Illegal defender: a robot
//   other than the goalkeeper inside its own goal area for more than illegal_defender_seconds.
//   With Profile::fixed_goalkeeper the goalkeeper is that robot number; otherwise (the legged
//   league, where the goalkeeper is a role) it is whichever robot of the team has been in the area
//   longest. Optionally also a seeded random rate per robot-minute of play.
// - Crashes take a robot off for good: a seeded random rate, or crash_robot().
// - The match's fault script (sim/match/fault_script.h) takes robots off through step()'s
//   removals; the referee knows nothing else of it.
// - One timeout per team per game, requested by the team's coach; the game is paused until the
//   team resumes or timeout_max_seconds pass, then continues where it stopped.
// - Halftime ends every penalty; penalised robots are back for the second-half kickoff.
// - A trial (TrialSetup, McMillen & Veloso's ball-advancement experiment) replaces the game's
//   start and end: play starts at once, without a kickoff's wait or keep-away, with the robots
//   and the ball where the set-up puts them; it ends at the first of its endings (the ball in the
//   away team's goal, over its goal line outside the goal, touching one of its posts, the time
//   limit in match time), with a TrialEnd event and the phase FullTime. Halves play no part.
//   Everything else follows the rules above (a goal that is not an ending is followed by a
//   kickoff, a ball over a touchline by a throw-in). The away team may field no robot at all; a
//   restart owed to a team that fields none goes to the other team, so nobody waits for it.
//
// Not thread-safe: the match runner calls step(), the requests and the polls from one thread.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/physics/physics_world.h"

namespace huddle::sim::referee {

using physics::BoundaryLine;
using physics::PhysicsEvent;
using physics::PhysicsWorld;
using physics::Pose;
using physics::Profile;
using physics::RobotId;

struct RefereeConfig {
  // The referee's own random streams (penalty and crash rates) derive from it.
  std::uint64_t seed = 0;
  // The team taking the first half's kickoff (kHome or kAway); the other takes the second's.
  int first_kickoff_team = physics::kHome;
  // s, robots stand in formation before the kickoff.
  double kickoff_seconds = 2.0;
  // s, between a goal and the kickoff formation.
  double goal_pause_seconds = 3.0;
  // s. Short: a headless match need not idle for minutes, and a coach has time to change the
  // playbook.
  double halftime_seconds = 60.0;
  // s, a timeout ends by itself after this.
  double timeout_max_seconds = 120.0;
  // s of play a restart keeps the other robots away from the ball.
  double keep_away_seconds = 3.0;
  // s of play the ball may stay on one spot before it is dropped.
  double stall_seconds = 10.0;
  // m, "one spot": a ball pinned by robots and jiggling stays within it.
  double stall_radius = 0.2;
  // s of match time a penalised robot is off.
  double penalty_seconds = 30.0;
  // s a robot other than the goalkeeper may stay in its own goal area.
  double illegal_defender_seconds = 3.0;
  // Penalties per robot per minute of play (0: none).
  double random_penalty_rate = 0.0;
  // Crashes per robot per minute of play (0: none).
  double random_crash_rate = 0.0;
};

RefereeConfig default_referee_config();

// The first step at whose end the match clock (steps x step_seconds) has reached match time
// `t`, step 1 at the earliest: the step in which a scripted time falls due.
inline std::int64_t first_step_reaching(double t, double step_seconds) {
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(t / step_seconds - 1e-9)));
}

// How a trial ended (TrialSetup): the home team's success, or the time limit.
enum class TrialEndingKind : std::uint8_t {
  Goal,       // the ball in the away team's goal
  BackLine,   // the ball over the away team's goal line outside the goal
  Post,       // the ball began touching a post of the away team's goal
  TimeLimit,  // TrialSetup::time_limit of match time passed first
};

struct TrialEnding {
  TrialEndingKind kind = TrialEndingKind::TimeLimit;
  double time = 0;  // s, match time at the end of the step in which it happened
};

// A home robot's pose at the start of a trial.
struct StartPose {
  int number = 1;
  Pose pose;  // world coordinates
};

// Whether `at` is on the field, its lines included (a trial's start poses and ball).
bool on_field(const Profile& profile, const Eigen::Vector2d& at);

// A match played as a trial (referee.h's header comment has the rules). Start poses and the
// ball must be on the field, numbers 1..team size, and the time limit > 0; the referee throws
// std::invalid_argument otherwise (sim/match's match_config_problems says so in words first).
struct TrialSetup {
  bool opponents = false;               // false: the away team fields no robot
  std::vector<StartPose> start;         // home robots not listed: their pose for a home kickoff
  std::optional<Eigen::Vector2d> ball;  // m, the ball's start; unset: the centre spot
  Eigen::Vector2d ball_velocity = Eigen::Vector2d::Zero();  // m/s at the start (a rolled ball)
  bool end_on_goal = true;                                  // the ball in the away team's goal
  bool end_on_back_line = true;  // the ball over its goal line outside the goal
  bool end_on_post = true;       // the ball touching one of its posts
  double time_limit = 120;       // s of match time; the trial ends there at the latest
};

// A robot the match's fault script takes off in a step (sim/match/fault_script.h): penalised for
// `seconds`, or for good. The referee applies it by its rules, with RemovalReason::Scripted.
struct ScriptedRemoval {
  RobotId robot;
  double seconds = 0;     // s off the field; ignored when for_good
  bool for_good = false;  // a crash: it never comes back
};

enum class GamePhase : std::uint8_t {
  Kickoff,     // formation set, waiting kickoff_seconds
  Playing,     // ball in play, clock running
  GoalScored,  // pause after a goal
  HalfTime,
  Timeout,
  FullTime,  // the match is over
};

enum class RestartKind : std::uint8_t { Kickoff, ThrowIn, GoalKick, CornerKick, DroppedBall };

enum class RemovalReason : std::uint8_t {
  IllegalDefender,  // stood in its own goal area
  RandomPenalty,    // the seeded rate: a foul this simulator does not model
  Scripted,         // the fault script
  RandomCrash,      // the seeded rate
  Requested,        // crash_robot() (e.g. a leader crash the runner resolved)
};

struct RobotStatus {
  RobotId id;
  bool active = true;  // on the field: neither penalised nor crashed
  bool penalised = false;
  double penalised_until = 0;  // s, match time at which it returns; when penalised
  bool crashed = false;        // off for good
};

// What the match log and the game controller's messages to the robots carry: what real robots
// legitimately know from the game controller (score, half, clock, who is out).
struct GameState {
  GamePhase phase = GamePhase::Kickoff;
  int half = 1;                // 1 or 2
  double match_time = 0;       // s since the first kickoff, pauses included
  double half_time_left = 0;   // s of play left in this half
  double game_time_left = 0;   // s of play left in the game
  double pause_time_left = 0;  // s left of the current pause (0 while playing or at full time)
  std::array<int, 2> score = {0, 0};  // goals by team
  int kickoff_team = physics::kHome;  // the team taking the current or next kickoff
  int timeout_team = -1;              // the team whose timeout is running, or -1
  std::array<bool, 2> timeout_used = {false, false};
  std::vector<RobotStatus> robots;  // both teams, in (team, number) order
};

// Robots of `team` on the field.
int active_robots(const GameState& state, int team);

enum class RefereeEventKind : std::uint8_t {
  Goal,          // team: the scorer; position: the ball where it crossed the line
  OutOfPlay,     // team: the team that touched it last (-1: nobody); position: crossing
  Restart,       // restart: how; team: who takes it (-1: neutral); position: the ball
  BallDropped,   // a stalled ball; position: where it stood
  PenaltyStart,  // robot, reason, until (match time)
  PenaltyEnd,    // robot; position: where it came back on
  Crash,         // robot, reason
  HalfTime,
  SecondHalf,    // the second half's kickoff formation is set
  TimeoutStart,  // team
  TimeoutEnd,    // team
  FullTime,
  TrialEnd,  // ending: how the trial ended (the phase is FullTime from then on)
};

struct RefereeEvent {
  RefereeEventKind kind = RefereeEventKind::Goal;
  double match_time = 0;  // s
  int team = -1;
  RobotId robot;
  RestartKind restart = RestartKind::Kickoff;
  RemovalReason reason = RemovalReason::Scripted;
  double until = 0;                                     // s, match time (PenaltyStart)
  TrialEndingKind ending = TrialEndingKind::TimeLimit;  // TrialEnd
  Eigen::Vector2d position = Eigen::Vector2d::Zero();   // m
};

// The answer to a coach's request: refused requests say why, for the coach's screen.
struct RequestResult {
  bool accepted = false;
  std::string reason;  // empty when accepted
};

// The largest team a match can field: the kickoff formations (kickoff_pose) have a table for
// each size up to six. Smaller than the language's largest TEAM, ir::kMaxTeamSize.
inline constexpr int kMaxTeamSize = 6;

// Where robot `id` stands for a kickoff by `kickoff_team`: a small table per team size
// (1..kMaxTeamSize) in field-relative coordinates, scaled to the profile's field. Number 1 keeps
// goal; the kicking team's number 2 (number 1 in a team of one) stands just behind the ball; the
// other team stays outside keep_away_radius. The away team's table is the home team's turned half
// a circle.
Pose kickoff_pose(const Profile& profile, RobotId id, int kickoff_team);

class Referee {
 public:
  // Adds both teams' robots to `world` (which must have none; std::invalid_argument otherwise, or
  // for a team size outside 1..kMaxTeamSize, or a bad configuration or trial) and sets up the
  // first kickoff, or with a `trial` its start (the away team's robots only if it has
  // opponents). The world must outlive the referee.
  Referee(PhysicsWorld& world, const RefereeConfig& config = {},
          std::optional<TrialSetup> trial = std::nullopt);
  Referee(const Referee&) = delete;
  Referee& operator=(const Referee&) = delete;
  ~Referee();

  // One step of Profile::step_seconds of match time: first the fault script's `removals` for
  // this step (RemovalReason::Scripted; std::invalid_argument for a robot not in the match),
  // then the rules, and a physics step when the ball is in play. Does nothing at full time.
  void step(std::span<const ScriptedRemoval> removals = {});
  std::int64_t steps() const;  // steps taken

  const GameState& state() const;
  bool finished() const;
  double match_time() const;  // s

  // Every referee event since the last poll, in order; valid until the next call.
  const std::vector<RefereeEvent>& poll_events();
  // The physics events of the last step (empty when physics did not step). The referee polls the
  // world itself, so a runner reads physics events here rather than from the world.
  std::span<const PhysicsEvent> physics_events() const;

  // The team's one timeout of the game. Refused at halftime and full time, while a timeout runs,
  // or if the team has had its timeout.
  RequestResult request_timeout(int team);
  // Ends the team's own timeout early; the game continues where it stopped.
  RequestResult resume(int team);

  // Takes a robot off for good (e.g. the fault script's leader crash, resolved). No effect on a
  // robot that has already crashed.
  void crash_robot(RobotId id, RemovalReason reason = RemovalReason::Requested);

  const RefereeConfig& config() const;
  // Robots each team fields: the team size, or 0 for the away team of a trial without
  // opponents. Robots are numbered 1..fielded(team) and GameState::robots lists only these.
  int fielded(int team) const;
  // How the trial ended; nullopt while it runs, or in a match that is not a trial.
  std::optional<TrialEnding> trial_ending() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace huddle::sim::referee
