#include "sim/agent/agent.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace huddle::sim::agent {
namespace {

using Eigen::Vector2d;

constexpr double kNever = -std::numeric_limits<double>::infinity();
// Tick times are sums of 0.01 s steps, so a 0.1 s message period can come out a hair short;
// this slack keeps such rounding from delaying a message by a whole tick.
constexpr double kTimeSlack = 1e-9;
// m: within this of the robot the ball is placed by this tick's own sighting rather than the
// fused belief. The sighting sits on this tick's pose estimate, so the ball's offset from the
// robot is as the camera measured it, which is what dribbling and the last metre of a chase
// need; the fused estimate mixes sightings placed on earlier, differently wrong, pose estimates.
constexpr double kNearBall = 1.0;
// s: a teammate or opponent last seen longer ago than this is left out of the behaviour's view
// (the world model keeps tracks for its robot_forget_after, for the possession rule).
constexpr double kSeenRecently = 0.5;
// Play broadcasts one tick's inbox may carry, for reserving storage: every teammate's messages
// of a few ticks arriving together after a burst of latency. More only costs an allocation.
constexpr std::size_t kBroadcastsPerTick = 64;

// Team frame <-> world coordinates (agent.h): a half turn for the away team, which is its own
// inverse.
struct Frame {
  bool turned = false;
  Vector2d point(const Vector2d& p) const { return turned ? Vector2d(-p) : p; }
  double heading(double h) const {
    return turned ? perception::wrap_angle(h + std::numbers::pi) : h;
  }
  perception::Pose pose(const perception::Pose& p) const {
    return {point(p.position), heading(p.heading)};
  }
};

std::shared_ptr<const ir::Playbook> checked(std::shared_ptr<const ir::Playbook> playbook) {
  if (!playbook) throw std::invalid_argument("agent: no playbook");
  return playbook;
}

const AgentConfig& checked(const AgentConfig& config) {
  if (config.team != 0 && config.team != 1) {
    throw std::invalid_argument("agent: team " + std::to_string(config.team) +
                                " is neither 0 (home) nor 1 (away)");
  }
  if (!std::isfinite(config.message_rate) || !(config.message_rate > 0)) {
    throw std::invalid_argument("agent: message_rate must be a positive number of messages/s");
  }
  return config;
}

world::WorldModelConfig world_config(const AgentConfig& config, const ir::Playbook& playbook) {
  world::WorldModelConfig w = config.world;
  w.team = config.team;
  w.number = config.number;
  w.team_size = playbook.team_size;
  w.field_size = Vector2d(config.field.length, config.field.width);
  // Ball control is judged at the sizes of this robot and the ball (every robot of a profile is
  // as large as the others), so that a middle-size robot at the ball has it as an AIBO does.
  w.robot_radius = config.robot.radius;
  w.ball_radius = config.ball.radius;
  w.teammate_timeout = playbook.comm_timeout;
  return w;
}

// The index of the entry named like `names_from[index]` in `names_to`, or -1.
template <class From, class To>
std::int32_t same_name(const std::vector<From>& from, std::int32_t index,
                       const std::vector<To>& to) {
  if (index < 0 || static_cast<std::size_t>(index) >= from.size()) return -1;
  const std::string& name = from[static_cast<std::size_t>(index)].name;
  for (std::size_t i = 0; i < to.size(); ++i) {
    if (to[i].name == name) return static_cast<std::int32_t>(i);
  }
  return -1;
}

}  // namespace

struct Agent::Impl {
  // What this robot last heard from one teammate (index = number - 1).
  struct Heard {
    double last_heard = kNever;  // s, own clock: the tick a message from it was read
    double sent_at = kNever;     // s, its newest message's report time
    std::int32_t role = -1;      // in our playbook; -1 when none or from another epoch
    ActionType action = ActionType::Stand;
    double time_to_ball = 0;
    std::vector<double> utilities;  // empty when none or from another epoch
  };

  Impl(const AgentConfig& c, std::shared_ptr<const ir::Playbook> p)
      : config(checked(c)),
        playbook(checked(std::move(p))),
        coordinator(coord::Coordinator::make(playbook, config.number, config.coordination)),
        evaluator(*playbook),
        world(world_config(config, *playbook)),
        frame{config.team == 1} {
    const auto mates = static_cast<std::size_t>(playbook->team_size);
    heard.resize(mates);
    for (Heard& h : heard) h.utilities.reserve(playbook->roles.size());
    views.resize(mates);
    for (std::size_t i = 0; i < mates; ++i) views[i].number = static_cast<int>(i) + 1;
    broadcasts.reserve(kBroadcastsPerTick);
    mates_info.reserve(mates + world::kMaxTracks);
    opponents.reserve(world::kMaxTracks);
    local.robots.reserve(2 * world::kMaxTracks);
    status.playbook_epoch = epoch;
    report_weights();
  }

  // ADAPT: the coordinator's weights into the status, at every tick and every change of them,
  // so that the status shows them from before the first tick on.
  void report_weights() {
    if (!playbook->adaptation.enabled) {
      status.weights.fill(0);
      status.weights_version = 0;
      status.weights_frozen = false;
      return;
    }
    const coord::PlayWeights& weights = coordinator->weights();
    std::copy(weights.values().begin(), weights.values().end(), status.weights.begin());
    status.weights_version = weights.version();
    status.weights_frozen = weights.frozen();
  }

  bool heard_recently(int number, double now) const {
    return now - heard[static_cast<std::size_t>(number - 1)].last_heard <= playbook->comm_timeout;
  }

  void to_team_frame(const perception::Observation& observation);
  void read_inbox(double now, std::span<const Envelope> inbox);
  ir::TeamFeatures team_features(const GameControllerInfo& game) const;
  void build_views();
  void build_behavior_view(double now);
  void apply_forced_play(double now, bool playing);
  std::optional<TeamMessage> message(double now, const coord::CoordinationOutput& out,
                                     ActionType action, double time_to_ball);

  AgentConfig config;
  std::shared_ptr<const ir::Playbook> playbook;
  std::unique_ptr<coord::Coordinator> coordinator;
  ir::PredicateEvaluator evaluator;
  world::WorldModel world;
  Frame frame;
  std::uint32_t epoch = 0;  // playbook replacements so far

  perception::Observation local;  // this tick's observation in the team frame
  std::vector<Heard> heard;
  std::vector<coord::TeammateView> views;  // every number but our own is read by the coordinator
  std::vector<coord::PlayBroadcast> broadcasts;
  std::vector<behavior::TeammateInfo> mates_info;
  std::vector<Vector2d> opponents;

  // The newest play broadcast this robot made while leading, repeated in each of its messages.
  std::optional<coord::PlayBroadcast> own_broadcast;
  std::uint32_t sent_epoch = 0;  // the assignment epoch of the last broadcast sent
  bool sent_any_broadcast = false;
  double next_send = kNever;  // s

  ActionType previous_action = ActionType::Stand;
  bool ball_ever_known = false;
  double ball_known_at = kNever;  // s, the last tick the ball was known
  double first_tick = kNever;     // s

  std::int32_t forced_play = -1;  // an override waiting for play to resume
  double forced_hold = 0;         // s

  AgentStatus status;
};

void Agent::Impl::to_team_frame(const perception::Observation& observation) {
  local = observation;  // reuses local's storage
  if (!frame.turned) return;
  local.self = frame.pose(local.self);
  if (local.ball) local.ball->position = frame.point(local.ball->position);
  for (perception::RobotSighting& robot : local.robots) {
    robot.sighting.position = frame.point(robot.sighting.position);
  }
  // Covariances, ranges and bearings are unchanged by a half turn.
}

void Agent::Impl::read_inbox(double now, std::span<const Envelope> inbox) {
  broadcasts.clear();
  for (const Envelope& envelope : inbox) {
    const int sender = envelope.sender.number;
    if (envelope.sender.team != config.team || sender == config.number || sender < 1 ||
        sender > playbook->team_size) {
      continue;
    }
    const TeamMessage& message = envelope.payload;
    if (message.report.sender != sender) continue;  // a garbled message: trust neither part
    world.integrate(message.report, now);
    Heard& h = heard[static_cast<std::size_t>(sender - 1)];
    h.last_heard = now;
    const bool same_playbook = message.playbook_epoch == epoch;
    if (same_playbook && message.play) broadcasts.push_back(*message.play);
    // Messages may overtake each other: only the newest one says what the sender does now.
    if (message.report.sent_at < h.sent_at) continue;
    h.sent_at = message.report.sent_at;
    h.action = message.action;
    h.time_to_ball = message.time_to_ball;
    const bool role_valid =
        message.role >= 0 && static_cast<std::size_t>(message.role) < playbook->roles.size();
    h.role = same_playbook && role_valid ? message.role : -1;
    if (same_playbook && message.utilities.size() == playbook->roles.size()) {
      h.utilities.assign(message.utilities.begin(), message.utilities.end());
    } else {
      h.utilities.clear();
    }
  }
}

ir::TeamFeatures Agent::Impl::team_features(const GameControllerInfo& game) const {
  ir::TeamFeatures team;
  team.half = game.half;
  team.time_left = game.game_time_left;
  team.half_time_left = game.half_time_left;
  team.our_score = game.our_score;
  team.their_score = game.their_score;
  team.our_active = static_cast<int>(game.our_active.size());
  team.their_active = game.their_active;
  team.possession = static_cast<ir::PossessionValue>(world.possession());
  const Vector2d ball = world.ball().position;
  team.ball = {ball.x(), ball.y()};
  team.field_length = config.field.length;
  team.field_width = config.field.width;
  return team;
}

void Agent::Impl::build_views() {
  const std::span<const world::TeammateBelief> beliefs = world.teammates();
  for (std::size_t i = 0; i < views.size(); ++i) {
    coord::TeammateView& view = views[i];
    const Heard& h = heard[i];
    const world::TeammateBelief& belief = beliefs[i];
    view.last_heard = h.last_heard;
    view.features.position = {belief.pose.position.x(), belief.pose.position.y()};
    view.features.has_ball = belief.has_ball;
    view.features.time_to_ball = h.time_to_ball;
    view.utilities = h.utilities;
  }
}

void Agent::Impl::build_behavior_view(double now) {
  mates_info.clear();
  const std::span<const world::TeammateBelief> beliefs = world.teammates();
  for (const world::TeammateBelief& belief : beliefs) {
    if (belief.number == config.number || !belief.reported || !heard_recently(belief.number, now)) {
      continue;
    }
    const Heard& h = heard[static_cast<std::size_t>(belief.number - 1)];
    behavior::TeammateInfo info;
    info.number = belief.number;
    info.position = belief.pose.position;
    info.heading = belief.pose.heading;
    info.reported = true;
    info.has_ball = belief.has_ball;
    info.action = h.action;
    if (h.role >= 0) {
      const ir::Role& role = playbook->roles[static_cast<std::size_t>(h.role)];
      info.behavior = role.behavior;
      info.region = role.region;
    }
    mates_info.push_back(info);
  }
  const std::size_t reported = mates_info.size();
  const double association_sq =
      config.world.association_distance * config.world.association_distance;
  for (const world::RobotTrack& track : world.seen_teammates()) {
    if (now - track.last_seen > kSeenRecently) continue;
    if (track.number != 0 && (track.number == config.number || heard_recently(track.number, now))) {
      continue;
    }
    // A sighting of a teammate that reports is that teammate: its report says more.
    bool known = false;
    for (std::size_t i = 0; i < reported; ++i) {
      if ((mates_info[i].position - track.position).squaredNorm() <= association_sq) known = true;
    }
    if (known) continue;
    behavior::TeammateInfo info;
    info.number = track.number;
    info.position = track.position;
    mates_info.push_back(info);
  }
  opponents.clear();
  for (const world::RobotTrack& track : world.opponents()) {
    if (now - track.last_seen <= kSeenRecently) opponents.push_back(track.position);
  }
}

void Agent::Impl::apply_forced_play(double now, bool playing) {
  if (forced_play < 0) return;
  // Through a stoppage the override is renewed every tick, so that the hold counts from the
  // moment play resumes.
  coordinator->force_play(forced_play, playing ? now + forced_hold : now);
  if (playing) forced_play = -1;
}

std::optional<TeamMessage> Agent::Impl::message(double now, const coord::CoordinationOutput& out,
                                                ActionType action, double time_to_ball) {
  if (out.leader == config.number) {
    if (out.broadcast) own_broadcast = out.broadcast;
  } else {
    own_broadcast.reset();
  }
  const double period = 1.0 / config.message_rate;
  const bool due = now >= next_send - kTimeSlack;
  // A changed assignment goes out at once rather than at the next slot: the radio's burst
  // allowance takes the extra message.
  const bool changed = own_broadcast && (!sent_any_broadcast || own_broadcast->epoch != sent_epoch);
  if (!due && !changed) return std::nullopt;
  if (due) next_send = now - next_send > period ? now + period : next_send + period;

  TeamMessage m;
  m.report = world.report();
  m.role = out.role;
  m.action = action;
  m.time_to_ball = time_to_ball;
  m.playbook_epoch = epoch;
  m.play = own_broadcast;
  if (own_broadcast) {
    sent_epoch = own_broadcast->epoch;
    sent_any_broadcast = true;
  }
  m.utilities.assign(out.utilities);
  return m;
}

Agent::Agent(const AgentConfig& config, std::shared_ptr<const ir::Playbook> playbook)
    : impl_(std::make_unique<Impl>(config, std::move(playbook))) {}
Agent::Agent(Agent&&) noexcept = default;
Agent& Agent::operator=(Agent&&) noexcept = default;
Agent::~Agent() = default;

AgentOutput Agent::tick(double now, const perception::Observation& observation,
                        std::span<const Envelope> inbox, const GameControllerInfo& game) {
  Impl& a = *impl_;
  if (observation.team != a.config.team || observation.number != a.config.number) {
    throw std::invalid_argument("agent: observation of robot " + std::to_string(observation.team) +
                                "/" + std::to_string(observation.number) + " given to robot " +
                                std::to_string(a.config.team) + "/" +
                                std::to_string(a.config.number));
  }
  if (a.first_tick == kNever) a.first_tick = now;

  // Belief: the observation and what the radio brought.
  a.world.advance(now);
  a.to_team_frame(observation);
  a.world.integrate(a.local);
  a.read_inbox(now, inbox);

  const world::BallBelief ball = a.world.ball();
  if (ball.known) {
    a.ball_ever_known = true;
    a.ball_known_at = now;
  }
  const perception::Pose& self = a.world.self_pose();
  const physics::RobotSpec& spec = a.config.robot;
  const double time_to_ball = a.world.time_to_ball(self, spec.max_speed, spec.max_turn_rate);

  // Coordination.
  const ir::TeamFeatures team = a.team_features(game);
  a.evaluator.update(team, now);
  a.build_views();
  const bool playing = game.phase == GamePhase::Playing;
  a.apply_forced_play(now, playing);
  coord::CoordinationInput input;
  input.now = now;
  input.playing = playing;
  input.active = game.our_active;
  input.team = team;
  input.self.position = {self.position.x(), self.position.y()};
  input.self.has_ball = a.world.self_has_ball();
  input.self.time_to_ball = time_to_ball;
  input.teammates = a.views;
  input.broadcasts = a.broadcasts;
  // Utilities go out only in a message, and a utility-based robot sends one exactly when one is
  // due (it has no play broadcast to rush out): the rule message() applies.
  input.report_utilities = now >= a.next_send - kTimeSlack;
  const coord::CoordinationOutput out = a.coordinator->step(input, a.evaluator);

  // Behaviour, in the team frame.
  AgentOutput result;
  behavior::BehaviorDecision decision;
  decision.target = self.position;
  if (playing && out.role >= 0) {
    const ir::Role& role = a.playbook->roles[static_cast<std::size_t>(out.role)];
    a.build_behavior_view(now);
    behavior::BehaviorInput in;
    in.number = a.config.number;
    in.behavior = role.behavior;
    in.region = role.region;
    in.field = a.config.field;
    in.ball_spec = a.config.ball;
    in.robot = spec;
    in.self = self;
    in.ball.known = ball.known;
    in.ball.position = ball.position;
    in.ball.velocity = ball.velocity;
    if (ball.known && a.local.ball && a.local.ball->range < kNearBall) {
      in.ball.position = a.local.ball->position;
    }
    in.ball.ever_known = a.ball_ever_known;
    in.ball.lost_for =
        ball.known ? 0.0 : now - (a.ball_ever_known ? a.ball_known_at : a.first_tick);
    in.has_ball = ball.known &&
                  (in.ball.position - self.position).norm() <= a.world.config().control_distance();
    in.teammates = a.mates_info;
    in.opponents = a.opponents;
    in.previous_action = a.previous_action;
    decision = behavior::decide(in, a.config.behavior);
  }
  a.previous_action = decision.action;

  // Back to world coordinates.
  MotionCommand& command = result.command;
  command = decision.command;
  command.velocity = a.frame.point(command.velocity);
  if (command.heading) command.heading = a.frame.heading(*command.heading);
  command.kick_direction = a.frame.point(command.kick_direction);
  result.action = decision.action;
  result.message = a.message(now, out, decision.action, time_to_ball);
  if (!out.events.empty()) result.events.assign(out.events.begin(), out.events.end());
  if (a.playbook->adaptation.enabled &&
      std::any_of(out.events.begin(), out.events.end(), [](const coord::CoordinationEvent& e) {
        return e.kind == coord::EventKind::OutcomeSeen;
      })) {
    const std::span<const double> weights = a.coordinator->weights().values();
    result.weights.assign(weights.begin(), weights.end());
  }

  AgentStatus& s = a.status;
  s.time = now;
  s.play = out.play;
  s.role = out.role;
  s.fallback = out.fallback;
  s.leader = out.leader;
  s.action = decision.action;
  s.yielded = decision.yielded;
  s.pose = a.frame.pose(self);
  s.ball_known = ball.known;
  s.ball = a.frame.point(ball.position);
  s.has_ball = input.self.has_ball;
  s.target = a.frame.point(decision.target);
  s.playbook_epoch = a.epoch;
  a.report_weights();
  return result;
}

const AgentStatus& Agent::status() const { return impl_->status; }
const AgentConfig& Agent::config() const { return impl_->config; }
const ir::Playbook& Agent::playbook() const { return *impl_->playbook; }
const world::WorldModel& Agent::world_model() const { return impl_->world; }

void Agent::force_play(std::int32_t play, double hold_seconds) {
  Impl& a = *impl_;
  if (play < 0 || static_cast<std::size_t>(play) >= a.playbook->plays.size()) {
    throw std::out_of_range("agent: force_play: play index " + std::to_string(play) +
                            " out of range (" + std::to_string(a.playbook->plays.size()) +
                            " plays)");
  }
  a.forced_play = play;
  a.forced_hold = std::isnan(hold_seconds) ? 0.0 : std::max(0.0, hold_seconds);
}

void Agent::release_play() {
  impl_->forced_play = -1;
  impl_->coordinator->release_play();
}

std::shared_ptr<const ir::Playbook> with_weights(const ir::Playbook& playbook,
                                                 std::span<const double> weights) {
  if (weights.size() != playbook.plays.size()) {
    throw std::invalid_argument("set_weights: " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(playbook.plays.size()) + " plays");
  }
  for (double w : weights) {
    if (!std::isfinite(w)) throw std::invalid_argument("set_weights: a weight is not finite");
  }
  auto changed = std::make_shared<ir::Playbook>(playbook);
  for (std::size_t i = 0; i < weights.size(); ++i) changed->plays[i].weight = weights[i];
  return changed;
}

void Agent::set_weights(std::shared_ptr<const ir::Playbook> reweighted) {
  Impl& a = *impl_;
  checked(reweighted);
  if (reweighted->plays.size() != a.playbook->plays.size()) {
    throw std::invalid_argument("agent: set_weights: " + std::to_string(reweighted->plays.size()) +
                                " plays, not " + std::to_string(a.playbook->plays.size()));
  }
  // Only the weights change, so the coordinator keeps its state (the leader, the assignment, a
  // coach override waiting or running) and messages in the air stay readable: no new epoch.
  a.coordinator->set_weights(reweighted);
  a.playbook = std::move(reweighted);
  a.report_weights();
}

void Agent::freeze_weights(bool frozen) {
  impl_->coordinator->freeze_weights(frozen);
  impl_->report_weights();
}

void Agent::reset_weights() {
  impl_->coordinator->reset_weights();
  impl_->report_weights();
}

void Agent::start_from_weights(std::span<const double> weights) {
  const ir::Playbook& playbook = *impl_->playbook;
  if (weights.size() != playbook.plays.size()) {
    throw std::invalid_argument("agent: start_from_weights: " + std::to_string(weights.size()) +
                                " weights for " + std::to_string(playbook.plays.size()) + " plays");
  }
  impl_->coordinator->start_from_weights(weights);
  impl_->report_weights();
}

void Agent::replace_playbook(std::shared_ptr<const ir::Playbook> playbook) {
  Impl& a = *impl_;
  checked(playbook);
  if (playbook->team_size != a.playbook->team_size) {
    throw std::invalid_argument("agent: the new playbook is for a team of " +
                                std::to_string(playbook->team_size) + ", the match has " +
                                std::to_string(a.playbook->team_size));
  }
  // Built before anything changes, so that a playbook the coordinator refuses leaves the agent
  // as it was.
  std::unique_ptr<coord::Coordinator> coordinator =
      coord::Coordinator::make(playbook, a.config.number, a.config.coordination);
  ir::PredicateEvaluator evaluator(*playbook);

  a.status.play = same_name(a.playbook->plays, a.status.play, playbook->plays);
  a.status.role = same_name(a.playbook->roles, a.status.role, playbook->roles);
  for (Impl::Heard& h : a.heard) {
    h.role = same_name(a.playbook->roles, h.role, playbook->roles);
    h.utilities.clear();
    h.utilities.reserve(playbook->roles.size());
  }
  a.coordinator = std::move(coordinator);
  a.evaluator = std::move(evaluator);
  a.playbook = std::move(playbook);
  a.own_broadcast.reset();
  a.sent_any_broadcast = false;
  a.forced_play = -1;
  ++a.epoch;
  a.status.playbook_epoch = a.epoch;
  a.report_weights();
}

}  // namespace huddle::sim::agent
