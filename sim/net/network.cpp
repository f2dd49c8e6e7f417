#include "sim/net/network.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace huddle::sim::net {

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

bool finite_at_least(double value, double minimum) {
  return std::isfinite(value) && value >= minimum;
}

}  // namespace

NetworkConfig default_network_config() { return NetworkConfig{}; }

std::vector<std::string> network_config_problems(const NetworkConfig& config,
                                                 std::array<int, kTeams> team_sizes) {
  std::vector<std::string> problems;
  if (!finite_at_least(config.latency, 0)) {
    problems.push_back("latency must be a number of seconds >= 0, not " + number(config.latency));
  }
  if (!finite_at_least(config.jitter, 0)) {
    problems.push_back("jitter must be a number of seconds >= 0, not " + number(config.jitter));
  }
  if (!(config.loss >= 0 && config.loss <= 1)) {
    problems.push_back("loss must be a fraction in [0, 1], not " + number(config.loss));
  }
  if (!finite_at_least(config.rate_cap, 0)) {
    problems.push_back("rate cap must be messages/s >= 0 (0: no cap), not " +
                       number(config.rate_cap));
  }
  if (!finite_at_least(config.rate_burst, 1)) {
    problems.push_back("rate burst must be >= 1 message, not " + number(config.rate_burst));
  }
  if (config.max_in_flight == 0) problems.push_back("max in flight must be at least 1");
  for (const Outage& outage : config.outages) {
    if (outage.team < 0 || outage.team >= kTeams) {
      problems.push_back("outage team must be 0 or 1, not " + std::to_string(outage.team));
    }
    if (!std::isfinite(outage.start) || !std::isfinite(outage.end) || outage.end < outage.start) {
      problems.push_back("outage [" + number(outage.start) + ", " + number(outage.end) +
                         ") must be finite with start <= end");
    }
    for (int robot : outage.robots) {
      if (robot < 1 || robot > kMaxRobotsPerTeam) {
        problems.push_back("outage robot must be 1.." + std::to_string(kMaxRobotsPerTeam) +
                           ", not " + std::to_string(robot));
      }
    }
  }
  for (int team = 0; team < kTeams; ++team) {
    const int size = team_sizes[static_cast<std::size_t>(team)];
    if (size < 1 || size > kMaxRobotsPerTeam) {
      problems.push_back("team " + std::to_string(team) + " has " + std::to_string(size) +
                         " robots; the network serves 1.." + std::to_string(kMaxRobotsPerTeam));
    }
  }
  return problems;
}

namespace detail {

NetworkCore::NetworkCore(NetworkConfig config, std::array<int, kTeams> team_sizes)
    : config_(std::move(config)), team_sizes_(team_sizes) {
  if (const auto problems = network_config_problems(config_, team_sizes_); !problems.empty()) {
    std::string message = "invalid network configuration:";
    for (const auto& problem : problems) message += "\n  " + problem;
    throw std::invalid_argument(message);
  }
  tokens_.fill(config_.rate_burst);
  last_send_.fill(-std::numeric_limits<double>::infinity());
  last_delivery_.fill(-std::numeric_limits<double>::infinity());
  loss_streams_.reserve(kLinks);
  latency_streams_.reserve(kLinks);
  for (std::size_t l = 0; l < kLinks; ++l) {
    loss_streams_.push_back(Random::stream(config_.seed, "net.loss", l));
    latency_streams_.push_back(Random::stream(config_.seed, "net.latency", l));
  }
}

bool NetworkCore::admit(RobotId sender, double now) {
  TeamNetworkStats& stats = stats_[static_cast<std::size_t>(sender.team)];
  if (config_.rate_cap > 0) {
    const std::size_t r = robot(sender);
    // The first send finds the bucket full; time running backwards refills nothing.
    const double elapsed = std::max(0.0, now - last_send_[r]);
    tokens_[r] = std::min(config_.rate_burst, tokens_[r] + elapsed * config_.rate_cap);
    last_send_[r] = std::max(last_send_[r], now);
    // A token short by rounding only (sums of tick times) still pays for a message.
    constexpr double kRounding = 1e-9;
    if (tokens_[r] < 1.0 - kRounding) {
      ++stats.rate_capped;
      return false;
    }
    tokens_[r] -= 1.0;
  }
  ++stats.sent;
  return true;
}

std::uint64_t NetworkCore::next_sequence(RobotId sender) { return sequence_[robot(sender)]++; }

bool NetworkCore::blacked_out(RobotId sender, RobotId receiver, double sent_at,
                              double arrives_at) const {
  const auto on_side = [](const Outage& outage, int number) {
    return std::find(outage.robots.begin(), outage.robots.end(), number) != outage.robots.end();
  };
  for (const Outage& outage : config_.outages) {
    if (outage.team != sender.team || sent_at >= outage.end || arrives_at < outage.start) continue;
    if (outage.robots.empty() ||
        on_side(outage, sender.number) != on_side(outage, receiver.number)) {
      return true;
    }
  }
  return false;
}

std::optional<double> NetworkCore::route(RobotId sender, RobotId receiver, double now) {
  TeamNetworkStats& stats = stats_[static_cast<std::size_t>(sender.team)];
  const std::size_t l = link(sender, receiver);
  // Both draws happen for every copy, whatever its fate, so that one knob (loss, outages, the
  // queue bound) never shifts the random numbers another copy sees.
  const bool lost = loss_streams_[l].chance(config_.loss);
  const double spread = latency_streams_[l].uniform(-1.0, 1.0);
  const double half_width = std::min(config_.jitter, config_.latency);
  const double arrives_at = now + (config_.latency + half_width * spread);

  if (blacked_out(sender, receiver, now, arrives_at)) {
    ++stats.blacked_out;
    return std::nullopt;
  }
  if (lost) {
    ++stats.lost;
    return std::nullopt;
  }
  if (in_flight_ >= config_.max_in_flight) {
    ++stats.overflowed;
    return std::nullopt;
  }
  ++in_flight_;
  ++stats.in_flight;
  return arrives_at;
}

void NetworkCore::on_delivered(RobotId sender, RobotId receiver, double sent_at,
                               double arrives_at) {
  TeamNetworkStats& stats = stats_[static_cast<std::size_t>(sender.team)];
  --in_flight_;
  --stats.in_flight;
  ++stats.delivered;
  stats.latency_sum += arrives_at - sent_at;
  stats.last_delivery = arrives_at;
  last_delivery_[link(sender, receiver)] = arrives_at;
}

void throw_invalid_robot(RobotId id) {
  throw std::out_of_range("no robot " + std::to_string(id.number) + " in team " +
                          std::to_string(id.team) + " on this network");
}

}  // namespace detail

}  // namespace huddle::sim::net
