#include "experiment/trial.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/common/random.h"
#include "sim/match/match.h"
#include "sim/match/match_log.h"
#include "sim/match/metrics.h"

namespace huddle::experiment {

namespace {

using sim::match::MatchMetrics;
using sim::match::TeamMetrics;

std::string_view ending_name(sim::match::TrialEndingKind kind) {
  switch (kind) {
    case sim::match::TrialEndingKind::Goal:
      return "goal";
    case sim::match::TrialEndingKind::BackLine:
      return "back_line";
    case sim::match::TrialEndingKind::Post:
      return "post";
    case sim::match::TrialEndingKind::TimeLimit:
      return "time_limit";
  }
  return "time_limit";
}

std::vector<NamedValue> named(const std::vector<sim::match::NamedTime>& times) {
  std::vector<NamedValue> out;
  for (const auto& t : times) {
    out.push_back({t.name.empty() ? std::string(sim::match::kNoneName) : t.name, t.seconds});
  }
  return out;
}

// A team measure's value (name without its `home.`/`away.`).
MeasureValue team_measure(std::string_view name, const TeamMetrics& t) {
  MeasureValue v;
  if (name == "goals") {
    v.scalar = t.goals;
  } else if (name == "role_changes_per_minute") {
    v.scalar = t.role_switches_per_minute;
  } else if (name == "between_role_changes") {
    v.samples = t.role_change_intervals;
  } else if (name == "mean_between_role_changes") {
    if (t.between_role_changes.count > 0) v.scalar = t.between_role_changes.mean;
  } else if (name == "reversals") {
    v.scalar = t.oscillations;
  } else if (name == "reversal_share") {
    if (t.between_role_changes.count > 0) v.scalar = t.oscillation_share;
  } else if (name == "fallback_seconds") {
    v.scalar = t.fallback_seconds;
  } else if (name == "leader_changes") {
    v.scalar = t.leader_changes;
  } else if (name == "strategy_agreement") {
    v.scalar = t.strategy_agreement;
  } else if (name == "time_per_play") {
    v.breakdown = named(t.time_per_play);
  } else if (name == "time_per_role") {
    // Summed over the robots, in the first robot's order (every robot lists the playbook's
    // roles in the same order, then any others); roles nobody held are left out.
    std::vector<NamedValue> sum;
    for (const auto& robot : t.robots) {
      for (const auto& role : robot.time_per_role) {
        if (role.seconds <= 0) continue;  // the prelude's roles the playbook never uses
        const std::string role_name =
            role.name.empty() ? std::string(sim::match::kNoneName) : role.name;
        auto it = std::find_if(sum.begin(), sum.end(),
                               [&](const NamedValue& n) { return n.name == role_name; });
        if (it == sum.end()) {
          sum.push_back({role_name, role.seconds});
        } else {
          it->value += role.seconds;
        }
      }
    }
    v.breakdown = std::move(sum);
  } else if (name == "time_per_action") {
    for (const auto& role : t.time_per_action) {
      const std::string role_name =
          role.role.empty() ? std::string(sim::match::kNoneName) : role.role;
      for (const auto& action : role.actions) {
        if (action.seconds <= 0) continue;
        v.breakdown.push_back({role_name + "/" + action.name, action.seconds});
      }
    }
  }
  return v;
}

MeasureValue measure(const MeasureInfo& info, const MatchMetrics& metrics,
                     const std::optional<sim::match::TrialEnding>& ending, double end_seconds) {
  std::string_view name = info.name;
  if (name.starts_with(kLatePrefix)) name.remove_prefix(kLatePrefix.size());  // a match's own
  MeasureValue v;
  if (name.starts_with("home.") || name.starts_with("away.")) {
    v = team_measure(std::string_view(name).substr(5), metrics.teams[name[0] == 'h' ? 0 : 1]);
  } else if (name == "completion_seconds") {
    if (ending && ending->kind != sim::match::TrialEndingKind::TimeLimit) v.scalar = ending->time;
  } else if (name == "end_seconds") {
    v.scalar = end_seconds;
  } else if (name == "goal_difference") {
    v.scalar = metrics.score[0] - metrics.score[1];
  }
  v.measure = info.name;
  return v;
}

// Field-relative (-1..1) to metres on the profile's field.
Eigen::Vector2d on_field(const sim::physics::Profile& profile, double x, double y) {
  return {x * profile.field.length / 2, y * profile.field.width / 2};
}

}  // namespace

std::uint64_t trial_seed(std::uint64_t experiment_seed, int index) {
  // 53 bits: exact in every JSON reader, the viewer's included.
  return sim::Random::stream(experiment_seed, "trial", static_cast<std::uint64_t>(index))
             .next_u64() >>
         11;
}

sim::match::MatchConfig trial_match_config(const ConfigurationSpec& c, std::uint64_t seed) {
  sim::match::MatchOptions options = c.options;
  options.seed = seed;
  sim::match::MatchConfig config = sim::match::match_config(options);
  for (int team = 0; team < 2; ++team) {
    config.teams[team].playbook = c.teams[team].playbook;
    config.teams[team].scheme = c.teams[team].scheme;
  }
  const double end = [&] {
    if (c.trial) return c.trial->time_limit;
    const auto profile = sim::match::match_profile(config);
    return profile ? 2 * profile->half_seconds : 0.0;
  }();
  if (c.trial) {
    sim::match::TrialSetup trial;
    trial.opponents = c.trial->opponents;
    const auto profile = sim::match::match_profile(config);
    if (profile) {
      for (const TrialSpec::Start& s : c.trial->start) {
        sim::physics::Pose pose;
        pose.position = on_field(*profile, s.x, s.y);
        pose.heading = s.heading;
        trial.start.push_back({s.number, pose});
      }
      if (c.trial->ball)
        trial.ball = on_field(*profile, c.trial->ball->first, c.trial->ball->second);
    }
    trial.end_on_goal = c.trial->end_on_goal;
    trial.end_on_back_line = c.trial->end_on_back_line;
    trial.end_on_post = c.trial->end_on_post;
    trial.time_limit = c.trial->time_limit;
    config.trial = std::move(trial);
  }
  using Action = sim::match::ScheduledCoachAction;
  for (const ScheduleSpec::Force& f : c.schedule.force) {
    Action a;
    a.at = f.at;
    a.kind = Action::Kind::ForcePlay;
    a.play = f.play;
    config.coach_schedule.push_back(std::move(a));
  }
  for (const ScheduleSpec::Weight& w : c.schedule.weights) {
    Action a;
    a.at = w.at;
    a.kind = Action::Kind::SetWeights;
    a.weights = {{w.play, w.weight}};
    config.coach_schedule.push_back(std::move(a));
  }
  if (!c.schedule.alternate.empty() && c.schedule.alternate_every > 0) {
    for (int k = 0;; ++k) {
      const double at = k * c.schedule.alternate_every;
      if (at >= end) break;
      Action a;
      a.at = at;
      a.kind = Action::Kind::ForcePlay;
      a.play = c.schedule.alternate[static_cast<std::size_t>(k) % c.schedule.alternate.size()];
      config.coach_schedule.push_back(std::move(a));
    }
  }
  std::stable_sort(config.coach_schedule.begin(), config.coach_schedule.end(),
                   [](const Action& a, const Action& b) { return a.at < b.at; });
  return config;
}

namespace {

// One match of a trial: its metrics and ending, and the home team's weights at its end (ADAPT;
// empty otherwise). nullopt when `stop` was set.
struct MatchOutcome {
  MatchMetrics metrics;
  std::optional<sim::match::TrialEnding> ending;
  std::vector<double> home_weights;
};

std::optional<MatchOutcome> play_match(sim::match::MatchConfig config,
                                       const std::atomic<bool>* stop) {
  if (const auto why = sim::match::unplayable(config)) throw std::invalid_argument(*why);
  // The records typed, straight from the match: the log's text would cost more than the match.
  sim::match::MatchRecorder records;
  MatchOutcome outcome;
  {
    sim::match::Match match(std::move(config), records);
    while (!match.finished()) {
      if (stop && stop->load(std::memory_order_relaxed)) return std::nullopt;
      match.tick();
    }
    match.finish();
    outcome.ending = match.trial_ending();
    if (match.playbook(0).adaptation.enabled) outcome.home_weights = match.team_weights(0);
  }
  outcome.metrics = sim::match::compute_metrics(records.log());
  return outcome;
}

// A league's measures: each scalar's mean over the matches that define it, every sample, each
// breakdown's seconds summed.
// `late`: the match is in the league's later half, which the `late.` measures count alone.
void add_league_match(std::vector<MeasureValue>& sums, std::vector<int>& counts,
                      const std::vector<MeasureValue>& match, bool late) {
  for (std::size_t i = 0; i < match.size(); ++i) {
    if (match[i].measure.starts_with(kLatePrefix) && !late) continue;
    MeasureValue& sum = sums[i];
    const MeasureValue& v = match[i];
    if (v.scalar) {
      sum.scalar = sum.scalar.value_or(0) + *v.scalar;
      ++counts[i];
    }
    sum.samples.insert(sum.samples.end(), v.samples.begin(), v.samples.end());
    for (const NamedValue& n : v.breakdown) {
      auto it = std::find_if(sum.breakdown.begin(), sum.breakdown.end(),
                             [&](const NamedValue& s) { return s.name == n.name; });
      if (it == sum.breakdown.end()) {
        sum.breakdown.push_back(n);
      } else {
        it->value += n.value;
      }
    }
  }
}

}  // namespace

std::uint64_t league_match_seed(std::uint64_t trial_seed, int match) {
  if (match == 0) return trial_seed;  // a one-match trial plays as before
  return sim::Random::stream(trial_seed, "league", static_cast<std::uint64_t>(match)).next_u64() >>
         11;
}

std::optional<TrialResult> run_trial(const ExperimentSpec& spec, std::size_t configuration,
                                     int index, const std::atomic<bool>* stop) {
  const ConfigurationSpec& c = spec.configurations.at(configuration);
  TrialResult result;
  result.configuration = c.info.name;
  result.index = index;
  result.seed = trial_seed(spec.info.seed, index);

  std::vector<MeasureValue> sums(spec.info.measures.size());
  std::vector<int> counts(spec.info.measures.size(), 0);
  std::optional<std::vector<double>> learnt;
  for (int k = 0; k < c.league; ++k) {
    sim::match::MatchConfig config = trial_match_config(c, league_match_seed(result.seed, k));
    config.teams[0].start_weights = learnt;
    std::optional<MatchOutcome> match = play_match(std::move(config), stop);
    if (!match) return std::nullopt;
    result.seconds += match->metrics.match_seconds;
    result.ending = match->ending ? std::string(ending_name(match->ending->kind)) : "full_time";
    std::vector<MeasureValue> values;
    for (const MeasureInfo& m : spec.info.measures) {
      values.push_back(measure(m, match->metrics, match->ending, match->metrics.match_seconds));
    }
    if (c.league == 1) {
      result.values = std::move(values);  // one match: its measures as they are
    } else {
      add_league_match(sums, counts, values, k >= c.league / 2);
    }
    if (!match->home_weights.empty()) {
      const ir::Playbook& home = *c.teams[0].playbook;
      std::vector<NamedValue>& named = result.weights_by_match.emplace_back();
      for (std::size_t p = 0; p < home.plays.size(); ++p) {
        named.push_back({home.plays[p].name, match->home_weights[p]});
      }
      learnt = std::move(match->home_weights);
    }
  }
  if (c.league > 1) {
    for (std::size_t i = 0; i < sums.size(); ++i) {
      sums[i].measure = spec.info.measures[i].name;
      if (sums[i].scalar) *sums[i].scalar /= counts[i];
    }
    result.values = std::move(sums);
  }
  return result;
}

std::string experiment_fingerprint(const ExperimentSpec& spec) {
  std::string text = spec.info.name + "\n" + spec.info.title + "\ntrials " +
                     std::to_string(spec.info.trials) + " seed " + std::to_string(spec.info.seed) +
                     " confidence " + std::to_string(spec.info.confidence) + "\nmeasures";
  for (const MeasureInfo& m : spec.info.measures) text += " " + m.name;
  text += "\n";
  for (const ConfigurationSpec& c : spec.configurations) {
    text += c.info.name + (c.league > 1 ? " league " + std::to_string(c.league) : "") + "\n";
    text += sim::match::match_config_json(trial_match_config(c, 0)) + "\n";
    for (const TeamSpec& t : c.teams) {
      text += (t.playbook ? sim::match::playbook_hash(*t.playbook) : "-") + "\n";
    }
  }
  return sim::match::fnv1a64_hex(text);
}

}  // namespace huddle::experiment
