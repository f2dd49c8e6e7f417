#include "sim/referee/referee.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "sim/common/random.h"

namespace huddle::sim::referee {

namespace {

using Eigen::Vector2d;
using physics::attack_direction;
using physics::kAway;
using physics::kHome;
using physics::other_team;
using physics::PhysicsEventKind;

// ---------------------------------------------------------------------------------------------
// Kickoff formations, for the home team attacking +x, as fractions of the half-length (x) and
// half-width (y). Number 1 keeps goal (inside the goal area of both profiles); `kicker` marks the
// robot placed just behind the ball, whatever the radii. The defending team's robots stand well
// outside the centre circle.
struct Slot {
  double fx = 0;
  double fy = 0;
  bool kicker = false;
};
constexpr Slot kKeeper{-0.92, 0.0, false};
constexpr Slot kKicker{0.0, 0.0, true};

// Index: team size - 1, then number - 1.
constexpr Slot kKicking[kMaxTeamSize][kMaxTeamSize] = {
    {kKicker},
    {kKeeper, kKicker},
    {kKeeper, kKicker, {-0.45, 0.45}},
    {kKeeper, kKicker, {-0.5, 0.5}, {-0.5, -0.5}},
    {kKeeper, kKicker, {-0.55, 0.5}, {-0.55, -0.5}, {-0.25, -0.6}},
    {kKeeper, kKicker, {-0.6, 0.5}, {-0.6, -0.5}, {-0.25, 0.6}, {-0.25, -0.6}},
};
constexpr Slot kDefending[kMaxTeamSize][kMaxTeamSize] = {
    {{-0.35, 0.0}},
    {kKeeper, {-0.35, 0.0}},
    {kKeeper, {-0.35, 0.0}, {-0.6, 0.4}},
    {kKeeper, {-0.35, 0.0}, {-0.6, 0.45}, {-0.6, -0.45}},
    {kKeeper, {-0.35, 0.0}, {-0.6, 0.45}, {-0.6, -0.45}, {-0.35, 0.6}},
    {kKeeper, {-0.35, 0.0}, {-0.6, 0.45}, {-0.6, -0.45}, {-0.35, 0.6}, {-0.35, -0.6}},
};

// m, the kicker's surface gap behind the ball at kickoff.
constexpr double kKickerGap = 0.02;
// m, extra room beyond keep_away_radius for the defending formation, so that no robot is pushed
// back at the first step of play.
constexpr double kFormationClearance = 0.05;

double sign_of(double v) { return v < 0 ? -1.0 : 1.0; }

struct RobotRecord {
  RobotRecord(RobotId robot, std::uint64_t seed, std::uint64_t index)
      : id(robot),
        penalty_rng(Random::stream(seed, "referee.penalty", index)),
        crash_rng(Random::stream(seed, "referee.crash", index)) {}

  RobotId id;
  bool penalised = false;
  std::int64_t until_step = 0;  // match step at which a penalty ends
  bool crashed = false;
  std::int64_t area_steps = 0;  // consecutive steps of play in its own goal area
  Random penalty_rng;
  Random crash_rng;

  bool active() const { return !penalised && !crashed; }
};

void check_config(const RefereeConfig& c, const Profile& p) {
  const auto non_negative = [](double v, const char* what) {
    if (!(v >= 0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("referee config: ") + what +
                                  " must be a finite number >= 0");
    }
  };
  non_negative(c.kickoff_seconds, "kickoff_seconds");
  non_negative(c.goal_pause_seconds, "goal_pause_seconds");
  non_negative(c.halftime_seconds, "halftime_seconds");
  non_negative(c.timeout_max_seconds, "timeout_max_seconds");
  non_negative(c.keep_away_seconds, "keep_away_seconds");
  non_negative(c.stall_seconds, "stall_seconds");
  non_negative(c.stall_radius, "stall_radius");
  non_negative(c.penalty_seconds, "penalty_seconds");
  non_negative(c.illegal_defender_seconds, "illegal_defender_seconds");
  non_negative(c.random_penalty_rate, "random_penalty_rate");
  non_negative(c.random_crash_rate, "random_crash_rate");
  if (c.first_kickoff_team != kHome && c.first_kickoff_team != kAway) {
    throw std::invalid_argument("referee config: first_kickoff_team must be 0 or 1");
  }
  if (p.team_size < 1 || p.team_size > kMaxTeamSize) {
    throw std::invalid_argument("referee: team size must be 1.." + std::to_string(kMaxTeamSize));
  }
  if (!(p.half_seconds > 0)) throw std::invalid_argument("referee: half_seconds must be > 0");
}

void check_trial(const TrialSetup& t, const Profile& p) {
  if (!(t.time_limit > 0) || !std::isfinite(t.time_limit)) {
    throw std::invalid_argument("trial: the time limit must be a finite number of seconds > 0");
  }
  for (const StartPose& s : t.start) {
    if (s.number < 1 || s.number > p.team_size) {
      throw std::invalid_argument("trial: no home robot " + std::to_string(s.number));
    }
    if (!on_field(p, s.pose.position) || !std::isfinite(s.pose.heading)) {
      throw std::invalid_argument("trial: robot " + std::to_string(s.number) +
                                  "'s start is not on the field");
    }
  }
  if (t.ball && !on_field(p, *t.ball)) {
    throw std::invalid_argument("trial: the ball's start is not on the field");
  }
  if (!std::isfinite(t.ball_velocity.x()) || !std::isfinite(t.ball_velocity.y())) {
    throw std::invalid_argument("trial: the ball's start velocity must be finite");
  }
}

}  // namespace

RefereeConfig default_referee_config() { return RefereeConfig{}; }

bool on_field(const Profile& profile, const Eigen::Vector2d& at) {
  return std::isfinite(at.x()) && std::isfinite(at.y()) &&
         std::abs(at.x()) <= 0.5 * profile.field.length &&
         std::abs(at.y()) <= 0.5 * profile.field.width;
}

int active_robots(const GameState& state, int team) {
  return static_cast<int>(
      std::count_if(state.robots.begin(), state.robots.end(),
                    [team](const RobotStatus& r) { return r.id.team == team && r.active; }));
}

Pose kickoff_pose(const Profile& profile, RobotId id, int kickoff_team) {
  const int n = profile.team_size;
  if (n < 1 || n > kMaxTeamSize) {
    throw std::invalid_argument("kickoff formations exist for teams of 1.." +
                                std::to_string(kMaxTeamSize));
  }
  if (id.number < 1 || id.number > n || (id.team != kHome && id.team != kAway)) {
    throw std::invalid_argument("no robot (" + std::to_string(id.team) + ", " +
                                std::to_string(id.number) + ") in this profile");
  }
  const bool kicking = id.team == kickoff_team;
  const Slot& slot = (kicking ? kKicking : kDefending)[n - 1][id.number - 1];
  const double radius = physics::robot_spec(profile, id.number).radius;
  Vector2d p;  // home team's frame: attacking +x
  if (slot.kicker) {
    p = Vector2d(-(radius + profile.ball.radius + kKickerGap), 0.0);
  } else {
    p = Vector2d(slot.fx * 0.5 * profile.field.length, slot.fy * 0.5 * profile.field.width);
  }
  if (!kicking) {
    const double clear = profile.field.keep_away_radius + kFormationClearance;
    const double d = p.norm();
    if (d < clear) p = d > 0 ? Vector2d(p * (clear / d)) : Vector2d(-clear, 0.0);
  }
  if (id.team == kAway) return Pose{-p, std::numbers::pi};
  return Pose{p, 0.0};
}

// ---------------------------------------------------------------------------------------------

struct Referee::Impl {
  Impl(PhysicsWorld& w, const RefereeConfig& c, std::optional<TrialSetup> t)
      : world(w), profile(w.profile()), config(c), trial(std::move(t)), dt(profile.step_seconds) {
    check_config(config, profile);
    if (trial) check_trial(*trial, profile);
    if (!world.robots().empty()) {
      throw std::invalid_argument("referee: the world must have no robots; the referee adds them");
    }
    half_steps = steps_for(profile.half_seconds);
    fielded = {profile.team_size, trial && !trial->opponents ? 0 : profile.team_size};
    records.reserve(static_cast<std::size_t>(2 * profile.team_size));
    for (int team : {kHome, kAway}) {
      for (int number = 1; number <= fielded[static_cast<std::size_t>(team)]; ++number) {
        const RobotId id{team, number};
        world.add_robot(id, kickoff_pose(profile, id, config.first_kickoff_team));
        records.emplace_back(id, config.seed, records.size());
      }
    }
    pending.reserve(32);
    polled.reserve(32);
    state.robots.resize(records.size());
    if (trial) {
      start_trial();
    } else {
      start_kickoff(config.first_kickoff_team);
    }
    refresh_state();
  }

  // Steps in `seconds`, rounded to the nearest step.
  std::int64_t steps_for(double seconds) const { return std::llround(seconds / dt); }
  double now() const { return static_cast<double>(match_step) * dt; }

  RobotRecord& record(RobotId id) {
    return records[static_cast<std::size_t>(id.team * profile.team_size + id.number - 1)];
  }

  void emit(RefereeEvent e) {
    e.match_time = now();
    pending.push_back(e);
  }

  // --- restarts ------------------------------------------------------------------------------

  void keep_away(int restricted, int favoured) {
    keep_away_restricted = restricted;
    keep_away_favoured = favoured;
    keep_away_left = steps_for(config.keep_away_seconds);
  }

  void reset_stall(const Vector2d& at) {
    stall_anchor = at;
    stall_count = 0;
  }

  void start_kickoff(int team) {
    phase = GamePhase::Kickoff;
    pause_left = steps_for(config.kickoff_seconds);
    kickoff_team = team;
    for (RobotRecord& r : records) {
      r.area_steps = 0;
      if (r.active()) world.place_robot(r.id, kickoff_pose(profile, r.id, team));
    }
    world.place_ball(Vector2d::Zero());
    last_touch_team = -1;
    reset_stall(Vector2d::Zero());
    keep_away(other_team(team), team);
    RefereeEvent e;
    e.kind = RefereeEventKind::Restart;
    e.restart = RestartKind::Kickoff;
    e.team = team;
    emit(e);
  }

  // A trial's start (referee.h): in play at once, the robots and the ball where the set-up says.
  void start_trial() {
    phase = GamePhase::Playing;
    pause_left = 0;
    kickoff_team = kHome;
    trial_limit_step = first_step_reaching(trial->time_limit, dt);
    for (RobotRecord& r : records) {
      Pose pose = kickoff_pose(profile, r.id, kHome);
      for (const StartPose& s : trial->start) {
        if (r.id.team == kHome && s.number == r.id.number) pose = s.pose;
      }
      world.place_robot(r.id, pose);
    }
    const Vector2d ball = trial->ball ? *trial->ball : Vector2d::Zero();
    world.place_ball(ball, trial->ball_velocity);
    last_touch_team = -1;
    reset_stall(ball);
    keep_away_left = 0;
  }

  void end_trial(TrialEndingKind kind) {
    phase = GamePhase::FullTime;
    pause_left = 0;
    keep_away_left = 0;
    ending = TrialEnding{kind, now()};
    RefereeEvent e;
    e.kind = RefereeEventKind::TrialEnd;
    e.ending = kind;
    emit(e);
  }

  // Whether a physics event of this step ends the trial: one of the away team's goal, goal line
  // or posts, with its ending on.
  std::optional<TrialEndingKind> trial_ending_of(const PhysicsEvent& e) const {
    if (!trial || e.goal_team != kAway) return std::nullopt;
    switch (e.kind) {
      case PhysicsEventKind::BallInGoal:
        if (trial->end_on_goal) return TrialEndingKind::Goal;
        break;
      case PhysicsEventKind::BallOut:
        if (e.line == BoundaryLine::GoalLine && trial->end_on_back_line) {
          return TrialEndingKind::BackLine;
        }
        break;
      case PhysicsEventKind::BallHitPost:
        if (trial->end_on_post) return TrialEndingKind::Post;
        break;
      default:
        break;
    }
    return std::nullopt;
  }

  // The ball back in play at `spot`, taken by `taker` (-1: nobody; every robot is kept away). A
  // restart owed to a team that fields no robot (a trial's absent opponents) goes to the other.
  void restart_ball(RestartKind kind, int taker, const Vector2d& spot) {
    if (taker >= 0 && fielded[static_cast<std::size_t>(taker)] == 0) taker = other_team(taker);
    world.place_ball(spot);
    keep_away(taker < 0 ? -1 : other_team(taker), taker);
    push_restricted_robots();  // none may stand on the ball as it is put down
    last_touch_team = -1;
    reset_stall(spot);
    RefereeEvent e;
    e.kind = RefereeEventKind::Restart;
    e.restart = kind;
    e.team = taker;
    e.position = spot;
    emit(e);
  }

  void goal(const PhysicsEvent& crossing) {
    const int scorer = other_team(crossing.goal_team);
    ++score[static_cast<std::size_t>(scorer)];
    RefereeEvent e;
    e.kind = RefereeEventKind::Goal;
    e.team = scorer;
    e.position = crossing.point;
    emit(e);
    phase = GamePhase::GoalScored;
    pause_left = steps_for(config.goal_pause_seconds);
    kickoff_team = crossing.goal_team;  // the team that conceded kicks off
    keep_away_left = 0;
  }

  // Ball out of play: where it goes back in and who takes it (rules in referee.h).
  void out_of_play(const PhysicsEvent& crossing) {
    const physics::FieldSpec& f = profile.field;
    RefereeEvent out;
    out.kind = RefereeEventKind::OutOfPlay;
    out.team = last_touch_team;
    out.position = crossing.point;
    emit(out);

    const double inset_x = 0.5 * f.length - f.restart_inset;
    const double inset_y = 0.5 * f.width - f.restart_inset;
    const double sy = sign_of(crossing.point.y());
    if (crossing.line == BoundaryLine::Touchline) {
      const int taker = last_touch_team < 0 ? -1 : other_team(last_touch_team);
      restart_ball(RestartKind::ThrowIn, taker,
                   Vector2d(std::clamp(crossing.point.x(), -inset_x, inset_x), sy * inset_y));
      return;
    }
    const int defender = crossing.goal_team;
    const double gx = -attack_direction(defender);  // the side of the defender's goal
    if (last_touch_team == defender) {
      restart_ball(RestartKind::CornerKick, other_team(defender),
                   Vector2d(gx * inset_x, sy * inset_y));
    } else {
      restart_ball(
          RestartKind::GoalKick, defender,
          Vector2d(gx * (0.5 * f.length - f.goal_area_depth), sy * 0.5 * f.goal_area_width));
    }
  }

  // --- during play ---------------------------------------------------------------------------

  // Restricted robots inside keep_away_radius of the ball are moved back onto that circle (kept
  // inside the outer walls), as a referee would lift them away.
  void push_restricted_robots() {
    const physics::FieldSpec& f = profile.field;
    const Vector2d ball = world.ball_state().position;
    const double radius = f.keep_away_radius;
    for (const RobotRecord& r : records) {
      if (!r.active() || (keep_away_restricted >= 0 && r.id.team != keep_away_restricted)) continue;
      const physics::RobotState s = world.robot_state(r.id);
      const Vector2d d = s.pose.position - ball;
      const double n = d.norm();
      if (n >= radius) continue;
      const Vector2d dir = n > 1e-9 ? Vector2d(d / n) : Vector2d(-attack_direction(r.id.team), 0.0);
      Vector2d p = ball + dir * radius;
      const double body = physics::robot_spec(profile, r.id.number).radius;
      const double wx = 0.5 * f.length + f.margin - body;
      const double wy = 0.5 * f.width + f.margin - body;
      p = Vector2d(std::clamp(p.x(), -wx, wx), std::clamp(p.y(), -wy, wy));
      world.place_robot(r.id, Pose{p, s.pose.heading});
    }
  }

  void enforce_keep_away() {
    if (keep_away_left <= 0) return;
    --keep_away_left;
    push_restricted_robots();
  }

  void check_stall() {
    const Vector2d ball = world.ball_state().position;
    if ((ball - stall_anchor).norm() > config.stall_radius) {
      reset_stall(ball);
      return;
    }
    if (++stall_count < steps_for(config.stall_seconds)) return;
    const physics::FieldSpec& f = profile.field;
    const double max_x = 0.5 * f.length - f.goal_area_depth;
    const double max_y = 0.5 * f.width - f.restart_inset;
    RefereeEvent e;
    e.kind = RefereeEventKind::BallDropped;
    e.position = ball;
    emit(e);
    restart_ball(
        RestartKind::DroppedBall, -1,
        Vector2d(std::clamp(ball.x(), -max_x, max_x), std::clamp(ball.y(), -max_y, max_y)));
  }

  bool in_own_goal_area(int team, const Vector2d& p) const {
    const physics::FieldSpec& f = profile.field;
    const double towards_own_goal = -attack_direction(team) * p.x();
    return towards_own_goal >= 0.5 * f.length - f.goal_area_depth &&
           towards_own_goal <= 0.5 * f.length + f.goal_depth &&
           std::abs(p.y()) <= 0.5 * f.goal_area_width;
  }

  // The illegal-defender rule (see referee.h for who counts as the goalkeeper).
  void check_goal_areas() {
    const std::int64_t limit = steps_for(config.illegal_defender_seconds);
    for (int team : {kHome, kAway}) {
      const std::size_t first = static_cast<std::size_t>(team * profile.team_size);
      const std::size_t last =
          first + static_cast<std::size_t>(fielded[static_cast<std::size_t>(team)]);
      std::size_t keeper = last;  // none
      for (std::size_t i = first; i < last; ++i) {
        RobotRecord& r = records[i];
        const bool inside = r.active() && in_own_goal_area(team, world.robot_position(r.id));
        r.area_steps = inside ? r.area_steps + 1 : 0;
        if (profile.fixed_goalkeeper) {
          if (r.id.number == profile.goalkeeper_number) keeper = i;
        } else if (inside && (keeper == last || r.area_steps > records[keeper].area_steps)) {
          keeper = i;
        }
      }
      for (std::size_t i = first; i < last; ++i) {
        if (i != keeper && records[i].area_steps > limit) {
          penalise(records[i], RemovalReason::IllegalDefender, config.penalty_seconds);
        }
      }
    }
  }

  void random_removals() {
    const double minutes = dt / 60.0;
    const double p_penalty = config.random_penalty_rate * minutes;
    const double p_crash = config.random_crash_rate * minutes;
    if (p_penalty <= 0 && p_crash <= 0) return;
    for (RobotRecord& r : records) {
      if (!r.active()) continue;
      // Both streams draw every step the robot plays, whatever the other decides, so one rate
      // never shifts the other's draws.
      const bool penalty = p_penalty > 0 && r.penalty_rng.chance(p_penalty);
      const bool crash = p_crash > 0 && r.crash_rng.chance(p_crash);
      if (crash) {
        crash_record(r, RemovalReason::RandomCrash);
      } else if (penalty) {
        penalise(r, RemovalReason::RandomPenalty, config.penalty_seconds);
      }
    }
  }

  void play() {
    world.step();
    const std::vector<PhysicsEvent>& events = world.poll_events();
    last_physics = events;
    ++half_played;
    bool restarted = false;
    for (const PhysicsEvent& e : events) {
      if (phase != GamePhase::Playing) break;  // a goal or the trial's end ended this step's play
      if (const std::optional<TrialEndingKind> kind = trial_ending_of(e)) {
        end_trial(*kind);
        break;
      }
      switch (e.kind) {
        case PhysicsEventKind::BallTouched:
        case PhysicsEventKind::BallKicked:
          last_touch_team = e.robot.team;
          if (keep_away_left > 0 && keep_away_favoured == e.robot.team) keep_away_left = 0;
          break;
        case PhysicsEventKind::BallInGoal:
          goal(e);
          break;
        case PhysicsEventKind::BallOut:
          if (!restarted) out_of_play(e);
          restarted = true;
          break;
        case PhysicsEventKind::BallHitPost:
          break;
      }
    }
    if (phase == GamePhase::Playing) {
      enforce_keep_away();
      check_stall();
      check_goal_areas();
      random_removals();
    }
    if (!trial && half_played >= half_steps) end_half();
  }

  void end_half() {
    keep_away_left = 0;
    if (half == 1) {
      phase = GamePhase::HalfTime;
      pause_left = steps_for(config.halftime_seconds);
      RefereeEvent e;
      e.kind = RefereeEventKind::HalfTime;
      emit(e);
      for (RobotRecord& r : records) {
        if (r.penalised && !r.crashed) return_robot(r);
      }
    } else {
      phase = GamePhase::FullTime;
      pause_left = 0;
      RefereeEvent e;
      e.kind = RefereeEventKind::FullTime;
      emit(e);
    }
  }

  void start_second_half() {
    half = 2;
    half_played = 0;
    RefereeEvent e;
    e.kind = RefereeEventKind::SecondHalf;
    emit(e);
    start_kickoff(other_team(config.first_kickoff_team));
  }

  // --- robots off and on ---------------------------------------------------------------------

  // A penalty for a robot already off extends its time.
  void penalise(RobotRecord& r, RemovalReason reason, double seconds) {
    if (r.crashed) return;
    const std::int64_t until = match_step + std::max<std::int64_t>(1, steps_for(seconds));
    if (r.penalised) {
      r.until_step = std::max(r.until_step, until);
      return;
    }
    r.penalised = true;
    r.until_step = until;
    r.area_steps = 0;
    world.set_robot_active(r.id, false);
    RefereeEvent e;
    e.kind = RefereeEventKind::PenaltyStart;
    e.team = r.id.team;
    e.robot = r.id;
    e.reason = reason;
    e.until = static_cast<double>(until) * dt;
    emit(e);
  }

  void crash_record(RobotRecord& r, RemovalReason reason) {
    if (r.crashed) return;
    r.crashed = true;
    r.penalised = false;
    r.area_steps = 0;
    world.set_robot_active(r.id, false);
    RefereeEvent e;
    e.kind = RefereeEventKind::Crash;
    e.team = r.id.team;
    e.robot = r.id;
    e.reason = reason;
    emit(e);
  }

  // Where a robot comes back: its own half beside the halfway line, at the touchline farther
  // from the ball, facing into the field; further back along the touchline while a robot stands
  // there.
  Pose return_pose(const RobotRecord& back) const {
    const physics::FieldSpec& f = profile.field;
    const double radius = physics::robot_spec(profile, back.id.number).radius;
    const double side = world.ball_state().position.y() > 0 ? -1.0 : 1.0;
    const double towards_own_goal = -attack_direction(back.id.team);
    const double y = side * (0.5 * f.width - radius);
    Vector2d spot;
    for (int k = 0; k <= profile.team_size * 2; ++k) {
      spot = Vector2d(towards_own_goal * (radius + 0.01 + k * 2.5 * radius), y);
      const bool free = std::none_of(records.begin(), records.end(), [&](const RobotRecord& r) {
        if (!r.active() || r.id == back.id) return false;
        const double other = physics::robot_spec(profile, r.id.number).radius;
        return (world.robot_state(r.id).pose.position - spot).norm() < radius + other + 0.01;
      });
      if (free) break;
    }
    return Pose{spot, -side * std::numbers::pi / 2};
  }

  void return_robot(RobotRecord& r) {
    r.penalised = false;
    r.area_steps = 0;
    const Pose pose = return_pose(r);
    world.set_robot_active(r.id, true);
    world.place_robot(r.id, pose);
    RefereeEvent e;
    e.kind = RefereeEventKind::PenaltyEnd;
    e.team = r.id.team;
    e.robot = r.id;
    e.position = pose.position;
    emit(e);
  }

  void return_penalised() {
    for (RobotRecord& r : records) {
      if (r.penalised && !r.crashed && match_step >= r.until_step) return_robot(r);
    }
  }

  // --- the fault script's removals ----------------------------------------------------------

  bool valid(RobotId id) const {
    return (id.team == kHome || id.team == kAway) && id.number >= 1 &&
           id.number <= fielded[static_cast<std::size_t>(id.team)];
  }

  void apply_removals(std::span<const ScriptedRemoval> removals) {
    for (const ScriptedRemoval& r : removals) {
      if (!valid(r.robot)) throw std::invalid_argument("scripted removal: no such robot");
      if (r.for_good) {
        crash_record(record(r.robot), RemovalReason::Scripted);
      } else {
        penalise(record(r.robot), RemovalReason::Scripted, r.seconds);
      }
    }
  }

  // --- the step ------------------------------------------------------------------------------

  void step(std::span<const ScriptedRemoval> removals) {
    last_physics = {};
    if (phase == GamePhase::FullTime) return;
    ++match_step;
    apply_removals(removals);
    switch (phase) {
      case GamePhase::Kickoff:
        if (--pause_left <= 0) phase = GamePhase::Playing;
        break;
      case GamePhase::GoalScored:
        if (--pause_left <= 0) start_kickoff(kickoff_team);
        break;
      case GamePhase::HalfTime:
        if (--pause_left <= 0) start_second_half();
        break;
      case GamePhase::Timeout:
        if (--pause_left <= 0) end_timeout();
        break;
      case GamePhase::Playing:
        play();
        break;
      case GamePhase::FullTime:
        break;
    }
    return_penalised();
    if (trial && phase != GamePhase::FullTime && match_step >= trial_limit_step) {
      end_trial(TrialEndingKind::TimeLimit);
    }
    refresh_state();
  }

  void end_timeout() {
    RefereeEvent e;
    e.kind = RefereeEventKind::TimeoutEnd;
    e.team = timeout_team;
    emit(e);
    timeout_team = -1;
    phase = resume_phase;
    pause_left = resume_pause;
  }

  RequestResult request_timeout(int team) {
    if (team != kHome && team != kAway) return {false, "unknown team"};
    switch (phase) {
      case GamePhase::FullTime:
        return {false, "the game is over"};
      case GamePhase::HalfTime:
        return {false, "it is halftime: the game is already paused"};
      case GamePhase::Timeout:
        return {false, timeout_team == team ? "your timeout is already running"
                                            : "the other team's timeout is running"};
      default:
        break;
    }
    if (timeout_used[static_cast<std::size_t>(team)]) {
      return {false, "the team has already used its one timeout of the game"};
    }
    timeout_used[static_cast<std::size_t>(team)] = true;
    resume_phase = phase;
    resume_pause = pause_left;
    phase = GamePhase::Timeout;
    pause_left = steps_for(config.timeout_max_seconds);
    timeout_team = team;
    RefereeEvent e;
    e.kind = RefereeEventKind::TimeoutStart;
    e.team = team;
    emit(e);
    refresh_state();
    return {true, ""};
  }

  RequestResult resume(int team) {
    if (phase != GamePhase::Timeout) return {false, "no timeout is running"};
    if (team != timeout_team) return {false, "only the team that called the timeout can end it"};
    end_timeout();
    refresh_state();
    return {true, ""};
  }

  void refresh_state() {
    state.phase = phase;
    state.half = half;
    state.match_time = now();
    if (trial) {  // one period: the trial's time left
      state.half_time_left =
          static_cast<double>(std::max<std::int64_t>(0, trial_limit_step - match_step)) * dt;
      state.game_time_left = state.half_time_left;
    } else {
      state.half_time_left = static_cast<double>(half_steps - half_played) * dt;
      state.game_time_left =
          static_cast<double>((half == 1 ? 2 * half_steps : half_steps) - half_played) * dt;
    }
    const bool paused = phase != GamePhase::Playing && phase != GamePhase::FullTime;
    state.pause_time_left =
        paused ? static_cast<double>(std::max<std::int64_t>(0, pause_left)) * dt : 0;
    state.score = score;
    state.kickoff_team = kickoff_team;
    state.timeout_team = timeout_team;
    state.timeout_used = timeout_used;
    for (std::size_t i = 0; i < records.size(); ++i) {
      const RobotRecord& r = records[i];
      RobotStatus& s = state.robots[i];
      s.id = r.id;
      s.active = r.active();
      s.penalised = r.penalised;
      s.penalised_until = r.penalised ? static_cast<double>(r.until_step) * dt : 0;
      s.crashed = r.crashed;
    }
  }

  PhysicsWorld& world;
  const Profile& profile;  // the world's own copy
  RefereeConfig config;
  std::optional<TrialSetup> trial;
  double dt;
  std::array<int, 2> fielded = {0, 0};  // robots per team (fielded())
  std::int64_t trial_limit_step = 0;    // the step at which the trial's time limit is reached
  std::optional<TrialEnding> ending;    // how the trial ended

  std::int64_t match_step = 0;
  std::int64_t half_steps = 0;
  std::int64_t half_played = 0;
  int half = 1;
  GamePhase phase = GamePhase::Kickoff;
  std::int64_t pause_left = 0;
  GamePhase resume_phase = GamePhase::Playing;  // what a timeout interrupted
  std::int64_t resume_pause = 0;
  std::array<int, 2> score = {0, 0};
  int kickoff_team = kHome;
  int timeout_team = -1;
  std::array<bool, 2> timeout_used = {false, false};
  int last_touch_team = -1;

  std::int64_t keep_away_left = 0;
  int keep_away_restricted = -1;  // the team kept away, or -1 for every robot
  int keep_away_favoured = -1;    // its touch ends the keep-away early (-1: only time does)

  Vector2d stall_anchor = Vector2d::Zero();
  std::int64_t stall_count = 0;

  std::vector<RobotRecord> records;  // (team, number) order

  std::vector<RefereeEvent> pending;
  std::vector<RefereeEvent> polled;
  std::span<const PhysicsEvent> last_physics;  // the world's polled events of this step
  GameState state;
};

Referee::Referee(PhysicsWorld& world, const RefereeConfig& config, std::optional<TrialSetup> trial)
    : impl_(std::make_unique<Impl>(world, config, std::move(trial))) {}

Referee::~Referee() = default;

void Referee::step(std::span<const ScriptedRemoval> removals) { impl_->step(removals); }
std::int64_t Referee::steps() const { return impl_->match_step; }

const GameState& Referee::state() const { return impl_->state; }

bool Referee::finished() const { return impl_->phase == GamePhase::FullTime; }

double Referee::match_time() const { return impl_->now(); }

const std::vector<RefereeEvent>& Referee::poll_events() {
  impl_->polled.swap(impl_->pending);
  impl_->pending.clear();
  return impl_->polled;
}

std::span<const PhysicsEvent> Referee::physics_events() const { return impl_->last_physics; }

RequestResult Referee::request_timeout(int team) { return impl_->request_timeout(team); }

RequestResult Referee::resume(int team) { return impl_->resume(team); }

void Referee::crash_robot(RobotId id, RemovalReason reason) {
  if (!impl_->valid(id)) {
    throw std::invalid_argument("crash_robot: no such robot");
  }
  impl_->crash_record(impl_->record(id), reason);
  impl_->refresh_state();
}

const RefereeConfig& Referee::config() const { return impl_->config; }

int Referee::fielded(int team) const {
  return team == kHome || team == kAway ? impl_->fielded[static_cast<std::size_t>(team)] : 0;
}

std::optional<TrialEnding> Referee::trial_ending() const { return impl_->ending; }

}  // namespace huddle::sim::referee
