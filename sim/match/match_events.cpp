#include "sim/match/match_events.h"

#include <cstdint>
#include <string>
#include <utility>

namespace huddle::sim::match {

namespace {

using physics::RobotId;

LogValue name_or_null(std::string_view name) {
  if (name.empty()) return std::monostate{};
  return std::string(name);
}

LogValue team_or_null(int team) {
  if (team < 0) return std::monostate{};
  return std::int64_t{team};
}

LogValue point(const Eigen::Vector2d& p) { return std::vector<double>{p.x(), p.y()}; }

void add_team(LogEvent& e, int team) { add_field(e, "team", static_cast<std::int64_t>(team)); }

void add_robot(LogEvent& e, RobotId id) {
  add_team(e, id.team);
  add_field(e, "number", static_cast<std::int64_t>(id.number));
}

std::string_view event_kind(coord::EventKind kind) {
  switch (kind) {
    case coord::EventKind::PlayChanged:
      return "play_change";
    case coord::EventKind::RoleChanged:
      return "role_change";
    case coord::EventKind::LeaderChanged:
      return "leader_change";
    case coord::EventKind::FallbackEntered:
      return "fallback_entered";
    case coord::EventKind::FallbackLeft:
      return "fallback_left";
    case coord::EventKind::ForbidHeld:
      return "forbid_held";
  }
  return "?";
}

}  // namespace

LogEvent& EventList::add(double time, std::string_view kind) {
  if (count_ == events_.size()) events_.emplace_back();
  LogEvent& e = events_[count_++];
  e.time = time;
  e.kind.assign(kind);
  e.fields.clear();
  return e;
}

void add_field(LogEvent& event, std::string_view key, LogValue value) {
  event.fields.push_back(LogField{std::string(key), std::move(value)});
}

LogValue robot_or_null(int number) {
  if (number < 1) return std::monostate{};
  return static_cast<std::int64_t>(number);
}

void add_coordination_event(EventList& events, RobotId robot, const coord::CoordinationEvent& c,
                            const ir::Playbook& playbook, double time) {
  LogEvent& e = events.add(time, event_kind(c.kind));
  add_robot(e, robot);
  switch (c.kind) {
    case coord::EventKind::RoleChanged:
      add_field(e, "from", name_or_null(name_at(playbook.roles, c.from)));
      add_field(e, "to", name_or_null(name_at(playbook.roles, c.to)));
      break;
    case coord::EventKind::LeaderChanged:
      add_field(e, "from", robot_or_null(c.from));
      add_field(e, "to", robot_or_null(c.to));
      break;
    case coord::EventKind::PlayChanged:
    case coord::EventKind::FallbackEntered:
    case coord::EventKind::FallbackLeft:
    case coord::EventKind::ForbidHeld:
      add_field(e, "from", name_or_null(name_at(playbook.plays, c.from)));
      add_field(e, "to", name_or_null(name_at(playbook.plays, c.to)));
      break;
  }
  add_field(e, "reason", std::string(coord::name(c.reason)));
}

void add_referee_event(EventList& events, const referee::RefereeEvent& r,
                       const std::array<int, 2>& score) {
  using K = referee::RefereeEventKind;
  const double t = r.match_time;
  switch (r.kind) {
    case K::Goal: {
      LogEvent& e = events.add(t, "goal");
      add_team(e, r.team);
      add_field(e, "score",
                std::vector<double>{static_cast<double>(score[0]), static_cast<double>(score[1])});
      add_field(e, "position", point(r.position));
      break;
    }
    case K::OutOfPlay: {
      LogEvent& e = events.add(t, "out_of_play");
      add_field(e, "last_touch", team_or_null(r.team));
      add_field(e, "position", point(r.position));
      break;
    }
    case K::Restart: {
      LogEvent& e = events.add(t, "restart");
      add_field(e, "restart", std::string(referee::to_string(r.restart)));
      add_field(e, "team", team_or_null(r.team));
      add_field(e, "position", point(r.position));
      break;
    }
    case K::BallDropped: {
      LogEvent& e = events.add(t, "ball_dropped");
      add_field(e, "position", point(r.position));
      break;
    }
    case K::PenaltyStart: {
      LogEvent& e = events.add(t, "penalty");
      add_robot(e, r.robot);
      add_field(e, "reason", std::string(referee::to_string(r.reason)));
      add_field(e, "until", r.until);
      break;
    }
    case K::PenaltyEnd: {
      LogEvent& e = events.add(t, "return");
      add_robot(e, r.robot);
      add_field(e, "position", point(r.position));
      break;
    }
    case K::Crash: {
      LogEvent& e = events.add(t, "crash");
      add_robot(e, r.robot);
      add_field(e, "reason", std::string(referee::to_string(r.reason)));
      break;
    }
    case K::HalfTime:
      events.add(t, "halftime");
      break;
    case K::SecondHalf:
      events.add(t, "second_half");
      break;
    case K::TimeoutStart:
      add_team(events.add(t, "timeout"), r.team);
      break;
    case K::TimeoutEnd:
      add_team(events.add(t, "resume"), r.team);
      break;
    case K::FullTime:
      events.add(t, "full_time");
      break;
    case K::LeaderCrashRequested:
      break;
    case K::NetworkOutageStart:
      add_team(events.add(t, "network_outage_start"), r.team);
      break;
    case K::NetworkOutageEnd:
      add_team(events.add(t, "network_outage_end"), r.team);
      break;
  }
}

void add_team_leader_change(EventList& events, double time, int team, int from, int to) {
  LogEvent& e = events.add(time, "team_leader_change");
  add_team(e, team);
  add_field(e, "from", robot_or_null(from));
  add_field(e, "to", robot_or_null(to));
}

void add_leaders_split(EventList& events, double time, int team, std::span<const double> leaders) {
  LogEvent& e = events.add(time, "leaders_split");
  add_team(e, team);
  add_field(e, "leaders", std::vector<double>(leaders.begin(), leaders.end()));
}

void add_leaders_merged(EventList& events, double time, int team, int leader) {
  LogEvent& e = events.add(time, "leaders_merged");
  add_team(e, team);
  add_field(e, "leader", robot_or_null(leader));
}

void add_leader_crash(EventList& events, double time, int team, int number, const char* rule) {
  LogEvent& e = events.add(time, "leader_crash");
  add_team(e, team);
  add_field(e, "number", robot_or_null(number));
  add_field(e, "rule", number < 0 || rule == nullptr ? LogValue{} : LogValue{std::string(rule)});
}

LogEvent coach_event(double time, int team, std::string_view action, std::vector<LogField> details,
                     bool accepted, const std::string& reason) {
  LogEvent e;
  e.time = time;
  e.kind = "coach";
  add_team(e, team);
  add_field(e, "action", std::string(action));
  for (LogField& field : details) e.fields.push_back(std::move(field));
  add_field(e, "accepted", accepted);
  add_field(e, "reason", accepted ? LogValue{} : LogValue{reason});
  return e;
}

}  // namespace huddle::sim::match
