#include "sim/coord/play_based.h"

#include <algorithm>
#include <cstddef>
#include <limits>

#include "sim/coord/allocation.h"

namespace huddle::sim::coord {
namespace {

// Tick times are sums of 0.01 s steps, so a period of 0.25 s can come out a hair short; this
// slack keeps such rounding from delaying a broadcast by a whole tick.
constexpr double kTimeSlack = 1e-9;

constexpr double kUnknownUtility = -std::numeric_limits<double>::infinity();

}  // namespace

PlayBasedCoordinator::PlayBasedCoordinator(std::shared_ptr<const ir::Playbook> playbook, int self,
                                           const CoordinatorOptions& options)
    : Coordinator(std::move(playbook), self, ir::Scheme::PlayBased, options) {}

void PlayBasedCoordinator::run(const CoordinationInput& input, ir::PredicateEvaluator& evaluator) {
  const bool self_active = active_.contains(self_);
  const int fixed_leader = playbook_->fixed_leader;
  bool connected = true;
  bool leads = false;
  int elected = fixed_leader;
  if (fixed_leader > 0) {
    // LEADER n: robot n leads whenever it is on the field, whoever it hears; a follower has only
    // its broadcasts, and their age alone decides fallback (a cut-off follower's last broadcast
    // runs out COMM_TIMEOUT after the leader was last heard, as the paper's rule has it).
    leads = self_active && self_ == fixed_leader;
  } else {
    RobotSet others = active_;
    others.erase(self_);
    connected = others.empty() || !heard_.empty();
    const int lowest_heard = heard_.lowest();
    leads = self_active && connected && (lowest_heard < 0 || self_ < lowest_heard);
    elected = leads ? self_ : lowest_heard;
  }

  for (const PlayBroadcast& broadcast : input.broadcasts) {
    if (broadcast.leader != self_ && valid(broadcast)) {
      epoch_seen_ = std::max(epoch_seen_, broadcast.epoch);
    }
  }
  if (input.playing && last_step_ != kNever) playing_time_ += now_ - last_step_;
  last_step_ = now_;
  bool timed_out = false;
  if (leads && leading_ && own_.play >= 0) {
    const double duration = playbook_->plays[static_cast<std::size_t>(own_.play)].duration;
    timed_out = duration > 0 && playing_time_ - play_began_at_ >= duration - kTimeSlack;
  }
  const std::span<const std::int32_t> outcomes =
      outcomes_.step(*playbook_, input.team, evaluator, input.playing, timed_out);
  // A leader ignores other broadcasts: they come from robots that have not heard it yet.
  if (leads) {
    lead(input, evaluator, outcomes);
  } else {
    take_broadcasts(input.broadcasts, elected);
    // The leader this robot followed is gone and another is in sight: give the successor, which
    // starts from the same assignment, COMM_TIMEOUT to be heard before falling back, rather than
    // dropping to the default play for the moment its first broadcast is in the air.
    if (elected != elected_ && elected_ >= 1 && !fallback_ && known_ &&
        known_->leader == elected_) {
      known_heard_at_ = now_;
    }
    follow(connected, input, evaluator);
  }
  elected_ = elected;
  was_active_ = self_active;
}

void PlayBasedCoordinator::lead(const CoordinationInput& input, ir::PredicateEvaluator& evaluator,
                                std::span<const std::int32_t> outcomes) {
  bool changed = false;
  if (!leading_) {
    // Takeover, from what this robot was running a moment ago. A new leader's assignment is a
    // new version, and its followers need a first broadcast from it, even with the same roles.
    own_ = fallback_ || !known_ ? fallback_assignment() : *known_;
    own_.leader = self_;
    leading_ = true;
    changed = true;
    play_began_at_ = playing_time_;
    drawn_with_.clear();
  }

  const std::int32_t current = own_.play;
  const bool ended = learn(outcomes, current);
  const Selection selection = select_play(evaluator, current, ended);
  if (selection.play != current || ended) {
    play_began_at_ = playing_time_;
    drawn_with_ = selection.probabilities;
  }

  // Why the assignment changes this step; Takeover when only the leader does.
  Reason reason = Reason::Takeover;
  if (selection.play != current) {
    allocate_roles(own_, selection.play, input.team, evaluator);
    reason = selection.reason;
    changed = true;
  } else if (assigned_robots(own_) != assignable_) {
    allocate_roles(own_, current, input.team, evaluator);
    reason = Reason::TeamChanged;
    changed = true;
  }

  if (changed) {
    own_.epoch = std::max(own_.epoch, epoch_seen_) + 1;
    epoch_seen_ = own_.epoch;
  }
  if (playbook_->adaptation.enabled) {
    // At a takeover too, even with no update yet: a broadcast's weights must be the leader's
    // (a follower refuses one whose weights lie outside the BOUNDS).
    const bool newer = own_.weights_version != weights_.version();
    if (changed || newer) {
      const std::span<const double> weights = weights_.values();
      std::copy(weights.begin(), weights.end(), own_.weights.begin());
      own_.weights_version = weights_.version();
    }
    if (newer) changed = true;  // followers, and whoever leads next, learn them at once
  }
  if (changed || now_ - last_sent_ >= options_.broadcast_period - kTimeSlack) {
    own_.sent_at = now_;
    broadcast_ = own_;
    last_sent_ = now_;
  }
  known_ = own_;
  known_heard_at_ = now_;

  set_leader(self_, Reason::Takeover);
  set_fallback(false, Reason::Takeover, own_.play);
  set_play(own_.play, reason);
  set_role(own_role_in(own_, input.team, evaluator), was_active_ ? reason : Reason::TeamChanged);
}

bool PlayBasedCoordinator::learn(std::span<const std::int32_t> outcomes, std::int32_t play) {
  if (outcomes.empty() || play < 0) return false;
  const bool forced = current_forced();
  for (std::int32_t index : outcomes) {
    add_event(EventKind::OutcomeSeen, Reason::Outcome, play, index);
    // The coach chose a forced play: the team's selection earns nothing from it.
    if (!forced) {
      const ir::Outcome& outcome = playbook_->adaptation.outcomes[static_cast<std::size_t>(index)];
      weights_.update(playbook_->adaptation, play, outcome.reward, drawn_with_);
    }
  }
  return true;
}

void PlayBasedCoordinator::follow(bool connected, const CoordinationInput& input,
                                  ir::PredicateEvaluator& evaluator) {
  // A robot that stops leading keeps running its own last assignment (it is in known_, heard this
  // very step) until the new leader's broadcast arrives or COMM_TIMEOUT runs out; a cut-off one
  // falls back at once, as its teammates, who have not heard it either, already have.
  leading_ = false;
  const bool self_active = active_.contains(self_);
  const bool team_reason = self_active != was_active_;
  const bool fallback = !connected || !known_fresh();
  if (fallback) {
    const std::int32_t play = playbook_->default_play;
    std::int32_t role = -1;
    if (self_active) {
      role = fixed_.contains(self_)
                 ? fixed_role(self_)
                 : rule_role(playbook_->plays[static_cast<std::size_t>(play)], assignable_, self_);
    }
    set_fallback(true, Reason::Fallback, play);
    set_leader(-1, Reason::Fallback);
    set_play(play, Reason::Fallback);
    set_role(role, team_reason ? Reason::TeamChanged : Reason::Fallback);
    return;
  }
  const Reason reason = fallback_ ? Reason::Recovered : Reason::Broadcast;
  // A team that differs from the assignment's is the game controller's news, not the leader's:
  // the role comes from this robot's own reallocation (own_role_in).
  const bool team_changed = team_reason || assigned_robots(*known_) != assignable_;
  set_fallback(false, Reason::Recovered, known_->play);
  set_leader(known_->leader, reason);
  set_play(known_->play, reason);
  set_role(own_role_in(*known_, input.team, evaluator),
           team_changed ? Reason::TeamChanged : reason);
}

void PlayBasedCoordinator::take_broadcasts(std::span<const PlayBroadcast> broadcasts, int elected) {
  for (const PlayBroadcast& broadcast : broadcasts) {
    if (broadcast.leader == self_ || !valid(broadcast)) continue;
    // A robot off the field leads nobody (see the header comment); under a fixed leader only
    // robot n leads.
    if (!active_.contains(broadcast.leader)) continue;
    if (playbook_->fixed_leader > 0 && broadcast.leader != playbook_->fixed_leader) continue;
    bool adopt = !known_fresh();
    if (!adopt) {
      const PlayBroadcast& known = *known_;
      const bool from_elected = broadcast.leader == elected;
      const bool known_from_elected = known.leader == elected;
      if (from_elected != known_from_elected) {
        adopt = from_elected;
      } else if (broadcast.sent_at != known.sent_at) {
        adopt = broadcast.sent_at > known.sent_at;
      } else {
        adopt = broadcast.epoch > known.epoch;
      }
    }
    if (adopt) {
      known_ = broadcast;
      known_heard_at_ = now_;
      if (playbook_->adaptation.enabled) {
        weights_.adopt(std::span<const double>(broadcast.weights.data(), playbook_->plays.size()),
                       broadcast.weights_version);
      }
    }
  }
}

bool PlayBasedCoordinator::known_fresh() const {
  // Hearing the leader sustains its assignment but never revives one: a robot in fallback
  // leaves it only at a broadcast.
  return known_ && (now_ - known_heard_at_ <= playbook_->comm_timeout ||
                    (!fallback_ && heard_.contains(known_->leader)));
}

bool PlayBasedCoordinator::valid(const PlayBroadcast& broadcast) const {
  if (broadcast.leader < 1 || broadcast.leader > playbook_->team_size) return false;
  if (broadcast.play < 0 || static_cast<std::size_t>(broadcast.play) >= playbook_->plays.size()) {
    return false;
  }
  const auto roles = static_cast<std::int32_t>(playbook_->roles.size());
  if (playbook_->adaptation.enabled) {
    for (std::size_t p = 0; p < playbook_->plays.size(); ++p) {
      if (!ir::within_bounds(playbook_->adaptation, broadcast.weights[p])) return false;
    }
  }
  return std::all_of(broadcast.role_of_robot.begin(), broadcast.role_of_robot.end(),
                     [&](std::int16_t role) { return role >= -1 && role < roles; });
}

void PlayBasedCoordinator::allocate_roles(PlayBroadcast& assignment, std::int32_t play,
                                          const ir::TeamFeatures& team,
                                          ir::PredicateEvaluator& evaluator) {
  std::size_t n = 0;
  for (int number : assignable_) {
    robots_[n] = number;
    previous_[n] = assignment.role_of_robot[static_cast<std::size_t>(number - 1)];
    ++n;
  }
  const ir::Play& chosen = playbook_->plays[static_cast<std::size_t>(play)];
  if (n > 0) {
    const std::vector<std::int32_t>& roles = chosen.roles_for_count[n - 1];
    for (std::size_t s = 0; s < n; ++s) {
      const ir::Role& role = playbook_->roles[static_cast<std::size_t>(roles[s])];
      for (std::size_t i = 0; i < n; ++i) {
        const ir::RobotFeatures* features = features_of(robots_[i]);
        double utility = kUnknownUtility;
        if (features != nullptr) {
          ir::RobotFeatures robot = *features;
          robot.number = robots_[i];
          robot.holds_role = previous_[i] == roles[s];
          utility = evaluator.utility(role, team, robot);
        }
        matrix_[s * n + i] = utility;
      }
    }
    allocate(roles, std::span<const std::int32_t>(previous_.data(), n),
             std::span<const double>(matrix_.data(), n * n),
             std::span<std::int32_t>(assigned_.data(), n));
  }

  assignment.play = play;
  assignment.role_of_robot.fill(-1);
  for (int number : fixed_) {
    assignment.role_of_robot[static_cast<std::size_t>(number - 1)] =
        static_cast<std::int16_t>(fixed_role(number));
  }
  for (std::size_t i = 0; i < n; ++i) {
    assignment.role_of_robot[static_cast<std::size_t>(robots_[i] - 1)] =
        static_cast<std::int16_t>(assigned_[i]);
  }
}

PlayBroadcast PlayBasedCoordinator::fallback_assignment() const {
  PlayBroadcast assignment;
  assignment.play = playbook_->default_play;
  assignment.epoch = epoch_seen_;
  assignment.role_of_robot.fill(-1);
  const ir::Play& play = playbook_->plays[static_cast<std::size_t>(assignment.play)];
  for (int number : fixed_) {
    assignment.role_of_robot[static_cast<std::size_t>(number - 1)] =
        static_cast<std::int16_t>(fixed_role(number));
  }
  for (int number : assignable_) {
    assignment.role_of_robot[static_cast<std::size_t>(number - 1)] =
        static_cast<std::int16_t>(rule_role(play, assignable_, number));
  }
  return assignment;
}

std::int32_t PlayBasedCoordinator::own_role_in(const PlayBroadcast& assignment,
                                               const ir::TeamFeatures& team,
                                               ir::PredicateEvaluator& evaluator) {
  if (!active_.contains(self_)) return -1;
  if (fixed_.contains(self_)) return fixed_role(self_);
  if (assigned_robots(assignment) == assignable_) {
    return assignment.role_of_robot[static_cast<std::size_t>(self_ - 1)];
  }
  // The game controller has taken a robot off or put one back since the assignment was made:
  // the role the leader's reallocation for the changed team will give this robot, computed the
  // same way (ROLES k, role-preserving from the assignment) on its own evaluator and reports.
  PlayBroadcast predicted = assignment;
  allocate_roles(predicted, predicted.play, team, evaluator);
  return predicted.role_of_robot[static_cast<std::size_t>(self_ - 1)];
}

RobotSet PlayBasedCoordinator::assigned_robots(const PlayBroadcast& assignment) const {
  RobotSet robots;
  for (int number = 1; number <= playbook_->team_size; ++number) {
    if (!fixed_.contains(number) &&
        assignment.role_of_robot[static_cast<std::size_t>(number - 1)] >= 0) {
      robots.insert(number);
    }
  }
  return robots;
}

}  // namespace huddle::sim::coord
