#include "sim/match/match_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ir/names.h"
#include "ir/validate.h"
#include "sim/physics/profile.h"

namespace huddle::sim::match {

namespace {

// Every team a match can field is one a playbook can describe.
static_assert(referee::kMaxTeamSize <= ir::kMaxTeamSize);

const char* side(int team) { return team == 0 ? "home" : "away"; }

bool positive_finite(double value) { return std::isfinite(value) && value > 0; }

// "(x, y) is off the L m x W m field", for a trial's start that is.
std::string off_field(const Eigen::Vector2d& at, const physics::Profile& profile) {
  return "(" + number_text(at.x()) + ", " + number_text(at.y()) + ") is off the " +
         number_text(profile.field.length) + " m x " + number_text(profile.field.width) +
         " m field";
}

// The trial's set-up, against the profile's field (when known) and the home team's size (when
// known, > 0).
void trial_problems(const TrialSetup& trial, const physics::Profile* profile, int size,
                    std::vector<std::string>& problems) {
  if (!positive_finite(trial.time_limit)) {
    problems.push_back("trial: the time limit must be a number of seconds > 0, not " +
                       number_text(trial.time_limit));
  }
  std::vector<int> seen;
  for (const StartPose& start : trial.start) {
    const std::string robot = "trial: home robot " + std::to_string(start.number);
    if (start.number < 1 || (size > 0 && start.number > size)) {
      problems.push_back("trial: no home robot " + std::to_string(start.number) + " to place" +
                         (size > 0 ? " (TEAM " + std::to_string(size) + ")" : std::string()));
      continue;
    }
    if (std::find(seen.begin(), seen.end(), start.number) != seen.end()) {
      problems.push_back(robot + " has two start poses");
    }
    seen.push_back(start.number);
    const physics::Pose& pose = start.pose;
    if (profile != nullptr && !referee::on_field(*profile, pose.position)) {
      problems.push_back(robot + "'s start " + off_field(pose.position, *profile));
    }
    if (!std::isfinite(pose.heading)) {
      problems.push_back(robot + "'s start heading must be a finite number of radians");
    }
  }
  if (trial.ball && profile != nullptr && !referee::on_field(*profile, *trial.ball)) {
    problems.push_back("trial: the ball's start " + off_field(*trial.ball, *profile));
  }
  if (!std::isfinite(trial.ball_velocity.x()) || !std::isfinite(trial.ball_velocity.y())) {
    problems.push_back("trial: the ball's start velocity must be finite");
  }
}

bool has_play(const ir::Playbook& playbook, std::string_view play) {
  return std::any_of(playbook.plays.begin(), playbook.plays.end(),
                     [&](const ir::Play& p) { return p.name == play; });
}

// The coach schedule: each action's time, team and what it asks of the team's playbook.
void schedule_problems(const MatchConfig& config, std::vector<std::string>& problems) {
  for (std::size_t i = 0; i < config.coach_schedule.size(); ++i) {
    const ScheduledCoachAction& action = config.coach_schedule[i];
    const std::string what = "coach schedule: action " + std::to_string(i + 1) + " (at " +
                             number_text(action.at) + " s)";
    if (!std::isfinite(action.at) || action.at < 0) {
      problems.push_back(what + ": its time must be a number of seconds >= 0");
    }
    if (action.team != 0 && action.team != 1) {
      problems.push_back(what + ": the team must be 0 or 1, not " + std::to_string(action.team));
      continue;
    }
    if (fielded_robots(config, action.team, 1) == 0) {
      problems.push_back(what + ": the away team fields no robot in this trial");
      continue;
    }
    const std::shared_ptr<const ir::Playbook>& playbook =
        config.teams[static_cast<std::size_t>(action.team)].playbook;
    if (!playbook) continue;  // reported above
    const std::string in =
        " in the " + std::string(side(action.team)) + " team's playbook `" + playbook->source + "`";
    switch (action.kind) {
      case ScheduledCoachAction::Kind::ForcePlay:
        if (!has_play(*playbook, action.play)) {
          problems.push_back(what + ": no play `" + action.play + "`" + in);
        }
        if (!(action.hold_seconds >= 0)) {
          problems.push_back(what + ": the hold must be a number of seconds >= 0");
        }
        break;
      case ScheduledCoachAction::Kind::SetWeights:
        if (action.weights.empty()) problems.push_back(what + ": no weights to set");
        for (const PlayWeight& w : action.weights) {
          if (!has_play(*playbook, w.play)) {
            problems.push_back(what + ": no play `" + w.play + "`" + in);
          } else if (!std::isfinite(w.weight)) {
            problems.push_back(what + ": the weight of `" + w.play + "` must be a finite number");
          }
        }
        break;
    }
  }
}

}  // namespace

int fielded_robots(const MatchConfig& config, int team, int team_size) {
  return team == 1 && config.trial && !config.trial->opponents ? 0 : team_size;
}

MatchConfig default_match_config(std::string_view profile) {
  MatchConfig config;
  config.profile = std::string(profile);
  return config;
}

MatchConfig match_config(const MatchOptions& options) {
  MatchConfig config = default_match_config(options.profile);
  config.seed = options.seed;
  config.half_seconds = options.half_seconds;
  if (options.halftime_seconds) config.referee.halftime_seconds = *options.halftime_seconds;
  if (options.penalty_rate) config.referee.random_penalty_rate = *options.penalty_rate;
  if (options.crash_rate) config.referee.random_crash_rate = *options.crash_rate;
  config.faults = options.faults;
  for (net::NetworkConfig& network : config.network) {
    if (options.latency) network.latency = *options.latency;
    if (options.jitter) network.jitter = *options.jitter;
    if (options.loss) network.loss = *options.loss;
  }
  return config;
}

perception::CameraModel profile_camera(std::string_view profile) {
  return profile == "midsize" ? perception::midsize_camera() : perception::legged_camera();
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string bounds_text(const ir::Adaptation& adaptation) {
  return "BOUNDS " + number_text(adaptation.min_weight) + " " + number_text(adaptation.max_weight);
}

std::vector<std::string> match_config_problems(const MatchConfig& config) {
  std::vector<std::string> problems;
  const physics::Profile* profile = physics::find_profile(config.profile);
  if (profile == nullptr) {
    std::string names;
    for (std::string_view name : physics::profile_names()) {
      names += names.empty() ? "" : ", ";
      names += name;
    }
    problems.push_back("unknown profile `" + config.profile + "` (the profiles: " + names + ")");
  }

  std::array<int, 2> sizes = {0, 0};
  for (int team = 0; team < 2; ++team) {
    const TeamSetup& setup = config.teams[static_cast<std::size_t>(team)];
    if (fielded_robots(config, team, 1) == 0) continue;  // no robot, no playbook needed
    if (!setup.playbook) {
      problems.push_back(std::string("the ") + side(team) + " team has no playbook");
      continue;
    }
    const std::vector<ir::IrError> errors = ir::validate(*setup.playbook);
    if (!errors.empty()) {
      problems.push_back(std::string("the ") + side(team) + " team's playbook `" +
                         setup.playbook->source +
                         "` is not a valid IR: " + errors.front().to_string());
      continue;
    }
    sizes[static_cast<std::size_t>(team)] = setup.playbook->team_size;
    if (setup.scheme && !ir::is_valid(*setup.scheme)) {
      problems.push_back(std::string("the ") + side(team) + " team's scheme override is unknown");
    }
    if (setup.start_weights) {
      const ir::Playbook& playbook = *setup.playbook;
      const ir::Adaptation& adaptation = playbook.adaptation;
      const std::string whose = std::string("the ") + side(team) + " team's learnt weights";
      if (!adaptation.enabled) {
        problems.push_back(whose + " are for a playbook that adapts, and `" + playbook.source +
                           "` has no ADAPT");
      } else if (setup.start_weights->size() != playbook.plays.size()) {
        problems.push_back(whose + ": " + std::to_string(setup.start_weights->size()) +
                           " weights for " + std::to_string(playbook.plays.size()) + " plays");
      } else {
        for (std::size_t p = 0; p < playbook.plays.size(); ++p) {
          const double w = (*setup.start_weights)[p];
          if (!ir::within_bounds(adaptation, w)) {
            problems.push_back(whose + ": `" + playbook.plays[p].name + "` " + number_text(w) +
                               " is outside the " + bounds_text(adaptation));
          }
        }
      }
    }
  }
  const int size = sizes[0] != 0 ? sizes[0] : sizes[1];
  if (sizes[0] != 0 && sizes[1] != 0 && sizes[0] != sizes[1]) {
    problems.push_back("the playbooks field teams of different sizes (home TEAM " +
                       std::to_string(sizes[0]) + ", away TEAM " + std::to_string(sizes[1]) +
                       "): both teams must field the same number of robots");
  }
  if (size > referee::kMaxTeamSize) {
    problems.push_back("TEAM " + std::to_string(size) + ": a match serves teams of 1 to " +
                       std::to_string(referee::kMaxTeamSize) +
                       " (the referee's kickoff formations)");
  }

  if (config.half_seconds && !positive_finite(*config.half_seconds)) {
    problems.push_back("half length must be a number of seconds > 0, not " +
                       number_text(*config.half_seconds));
  }
  if (!positive_finite(config.state_rate)) {
    problems.push_back("state rate must be a number of records per second > 0, not " +
                       number_text(config.state_rate));
  }
  if (size >= 1 && size <= net::kMaxRobotsPerTeam) {
    for (int team = 0; team < 2; ++team) {
      for (const std::string& problem : net::network_config_problems(
               config.network[static_cast<std::size_t>(team)], {size, size})) {
        problems.push_back(std::string("the ") + side(team) + " team's network: " + problem);
      }
    }
  }
  const perception::CameraModel camera =
      config.camera ? *config.camera : profile_camera(config.profile);
  for (const std::string& problem : perception::camera_model_problems(camera)) {
    problems.push_back("camera: " + problem);
  }

  if (config.trial) trial_problems(*config.trial, profile, size, problems);
  schedule_problems(config, problems);

  const FaultScript& faults = config.faults;
  for (const RobotFault& fault : faults.robot_faults) {
    const bool known_team = fault.robot.team == 0 || fault.robot.team == 1;
    const int robots = known_team ? fielded_robots(config, fault.robot.team, size) : 0;
    if (!known_team || fault.robot.number < 1 || (size > 0 && fault.robot.number > robots)) {
      std::string team = known_team ? std::string("the ") + side(fault.robot.team) + " team"
                                    : "team " + std::to_string(fault.robot.team);
      if (known_team && robots == 0 && size > 0) {
        team += " (it fields no robot in this trial)";
      } else if (size > 0) {
        team += " (TEAM " + std::to_string(size) + ")";
      }
      problems.push_back("fault script: no robot " + std::to_string(fault.robot.number) + " in " +
                         team);
    }
    if (!std::isfinite(fault.at) || fault.at < 0 || !std::isfinite(fault.duration) ||
        fault.duration < 0) {
      problems.push_back("fault script: a robot fault's time and duration must be seconds >= 0");
    }
  }
  for (const net::Outage& outage : faults.network_outages) {
    if (outage.team != 0 && outage.team != 1) {
      problems.push_back("fault script: an outage's team must be 0 or 1, not " +
                         std::to_string(outage.team));
    }
    if (!std::isfinite(outage.start) || !std::isfinite(outage.end) || outage.end < outage.start) {
      problems.push_back("fault script: outage [" + number_text(outage.start) + ", " +
                         number_text(outage.end) + ") must be finite with start <= end");
    }
  }
  for (const LeaderCrash& crash : faults.leader_crashes) {
    if (crash.team != 0 && crash.team != 1) {
      problems.push_back("fault script: a leader crash's team must be 0 or 1, not " +
                         std::to_string(crash.team));
    }
    if (!std::isfinite(crash.at) || crash.at < 0) {
      problems.push_back("fault script: a leader crash's time must be seconds >= 0");
    }
  }
  return problems;
}

std::optional<std::string> unplayable(const MatchConfig& config) {
  const std::vector<std::string> problems = match_config_problems(config);
  if (problems.empty()) return std::nullopt;
  std::string message = "the match cannot be played:";
  for (const std::string& problem : problems) message += "\n  " + problem;
  return message;
}

}  // namespace huddle::sim::match
