#include "sim/match/match_events.h"

#include <cstddef>
#include <string>
#include <utility>

#include "ir/names.h"

namespace huddle::sim::match {

namespace {

using physics::RobotId;

Point point(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

std::optional<int> team_or_none(int team) {
  if (team < 0) return std::nullopt;
  return team;
}

// A robot's change of play (or role) between two indices of `items`, named.
template <class Event, class Items>
void add_change(EventList& events, double time, RobotId robot, const coord::CoordinationEvent& c,
                const Items& items) {
  Event& e = events.add<Event>(time);
  e.team = robot.team;
  e.number = robot.number;
  e.from.assign(name_at(items, c.from));
  e.to.assign(name_at(items, c.to));
  e.reason = c.reason;
}

// An outcome as the playbook writes it: the OUTCOME line's word (ir/names.h's table, in the
// enumeration's order), or its predicate's name.
std::string outcome_word(const ir::Playbook& playbook, const ir::Outcome& outcome) {
  if (outcome.kind == ir::OutcomeKind::Predicate) {
    return std::string(name_at(playbook.predicates, outcome.predicate));
  }
  return std::string(ir::all_outcomes()[static_cast<std::size_t>(outcome.kind)].word);
}

}  // namespace

void EventList::push_back(EventRecord event) {
  if (count_ == events_.size()) events_.emplace_back();
  events_[count_++] = std::move(event);
}

void add_coordination_event(EventList& events, RobotId robot, const coord::CoordinationEvent& c,
                            const ir::Playbook& playbook, std::span<const double> weights,
                            double time) {
  switch (c.kind) {
    case coord::EventKind::PlayChanged:
      return add_change<event::PlayChange>(events, time, robot, c, playbook.plays);
    case coord::EventKind::RoleChanged:
      return add_change<event::RoleChange>(events, time, robot, c, playbook.roles);
    case coord::EventKind::FallbackEntered:
      return add_change<event::FallbackEntered>(events, time, robot, c, playbook.plays);
    case coord::EventKind::FallbackLeft:
      return add_change<event::FallbackLeft>(events, time, robot, c, playbook.plays);
    case coord::EventKind::ForbidHeld:
      return add_change<event::ForbidHeld>(events, time, robot, c, playbook.plays);
    case coord::EventKind::OutcomeSeen: {
      auto& e = events.add<event::Outcome>(time);
      e.team = robot.team;
      e.number = robot.number;
      e.play.assign(name_at(playbook.plays, c.from));
      const ir::Outcome& outcome = playbook.adaptation.outcomes.at(static_cast<std::size_t>(c.to));
      e.outcome = outcome_word(playbook, outcome);
      e.reward = outcome.reward;
      e.weights.clear();
      if (playbook.adaptation.enabled) e.weights.assign(weights.begin(), weights.end());
      return;
    }
    case coord::EventKind::LeaderChanged: {
      auto& e = events.add<event::LeaderChange>(time);
      e.team = robot.team;
      e.number = robot.number;
      e.from = robot_or_none(c.from);
      e.to = robot_or_none(c.to);
      e.reason = c.reason;
      return;
    }
  }
}

void add_referee_event(EventList& events, const referee::RefereeEvent& r,
                       const std::array<int, 2>& score) {
  using K = referee::RefereeEventKind;
  const double t = r.match_time;
  switch (r.kind) {
    case K::Goal: {
      auto& e = events.add<event::Goal>(t);
      e.team = r.team;
      e.score = score;
      e.position = point(r.position);
      break;
    }
    case K::OutOfPlay: {
      auto& e = events.add<event::OutOfPlay>(t);
      e.last_touch = team_or_none(r.team);
      e.position = point(r.position);
      break;
    }
    case K::Restart: {
      auto& e = events.add<event::Restart>(t);
      e.restart = r.restart;
      e.team = team_or_none(r.team);
      e.position = point(r.position);
      break;
    }
    case K::BallDropped:
      events.add<event::BallDropped>(t).position = point(r.position);
      break;
    case K::PenaltyStart: {
      auto& e = events.add<event::Penalty>(t);
      e.team = r.robot.team;
      e.number = r.robot.number;
      e.reason = r.reason;
      e.until = r.until;
      break;
    }
    case K::PenaltyEnd: {
      auto& e = events.add<event::Return>(t);
      e.team = r.robot.team;
      e.number = r.robot.number;
      e.position = point(r.position);
      break;
    }
    case K::Crash: {
      auto& e = events.add<event::Crash>(t);
      e.team = r.robot.team;
      e.number = r.robot.number;
      e.reason = r.reason;
      break;
    }
    case K::HalfTime:
      events.add<event::HalfTime>(t);
      break;
    case K::SecondHalf:
      events.add<event::SecondHalf>(t);
      break;
    case K::TimeoutStart:
      events.add<event::Timeout>(t).team = r.team;
      break;
    case K::TimeoutEnd:
      events.add<event::Resume>(t).team = r.team;
      break;
    case K::FullTime:
      events.add<event::FullTime>(t);
      break;
    case K::TrialEnd:
      events.add<event::TrialEnd>(t).ending = r.ending;
      break;
  }
}

}  // namespace huddle::sim::match
