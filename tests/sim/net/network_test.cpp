#include "sim/net/network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <vector>

namespace huddle::sim::net {
namespace {

struct Note {
  int value = 0;
};

constexpr double kTick = 0.01;  // s, the simulator's step
constexpr std::array<int, kTeams> kFourASide{4, 4};

double tick_time(int tick) { return tick * kTick; }

// One delivered copy, as a receiver sees it, with the time of the deliver() call that handed it
// over.
struct Received {
  RobotId receiver;
  Envelope<Note> envelope;
  double delivered_at = 0;
};

// Steps the network for `ticks`, letting `sender` broadcast every `every` ticks, and returns
// every copy delivered to anyone, in delivery order.
std::vector<Received> run(Network<Note>& network, const std::vector<RobotId>& senders, int every,
                          int ticks) {
  std::vector<Received> received;
  int value = 0;
  for (int tick = 0; tick < ticks; ++tick) {
    const double now = tick_time(tick);
    if (tick % every == 0) {
      for (const RobotId& sender : senders) network.send(sender, Note{value++}, now);
    }
    network.deliver(now);
    for (int team = 0; team < kTeams; ++team) {
      for (int number = 1; number <= 4; ++number) {
        for (const auto& envelope : network.inbox({team, number})) {
          received.push_back({{team, number}, envelope, now});
        }
      }
    }
  }
  return received;
}

NetworkConfig quiet_config() {
  NetworkConfig config = default_network_config();
  config.jitter = 0;
  config.loss = 0;
  config.rate_cap = 0;
  config.seed = 7;
  return config;
}

struct Moments {
  double mean = 0;
  double stddev = 0;
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
};

Moments delay_moments(const std::vector<Received>& received) {
  Moments m;
  double sum = 0;
  double sum_sq = 0;
  for (const auto& r : received) {
    const double delay = r.envelope.arrives_at - r.envelope.sent_at;
    sum += delay;
    sum_sq += delay * delay;
    m.min = std::min(m.min, delay);
    m.max = std::max(m.max, delay);
  }
  const double n = static_cast<double>(received.size());
  m.mean = sum / n;
  m.stddev = std::sqrt(std::max(0.0, sum_sq / n - m.mean * m.mean));
  return m;
}

TEST(NetworkTest, ZeroJitterAndLossDeliverEveryMessageAfterExactlyTheLatencyInOrder) {
  NetworkConfig config = quiet_config();
  config.latency = 0.25;
  Network<Note> network(config, kFourASide);
  const auto received = run(network, {{0, 1}}, 10, 1000);  // 10 Hz for 10 s

  std::map<int, std::vector<Received>> by_receiver;
  for (const auto& r : received) by_receiver[r.receiver.number].push_back(r);
  ASSERT_EQ(by_receiver.size(), 3u);
  for (const auto& [number, copies] : by_receiver) {
    // Sent at ticks 0, 10, …, 990; the last two arrive after the run ends.
    ASSERT_EQ(copies.size(), 98u) << "receiver " << number;
    for (std::size_t i = 0; i < copies.size(); ++i) {
      const auto& e = copies[i].envelope;
      EXPECT_EQ(e.sequence, i);
      EXPECT_EQ(e.arrives_at, e.sent_at + 0.25);
      EXPECT_GE(copies[i].delivered_at + 1e-9, e.arrives_at);
      EXPECT_LT(copies[i].delivered_at, e.arrives_at + kTick);
    }
  }
  EXPECT_EQ(network.stats(0).delivered, 3u * 98u);
  EXPECT_EQ(network.stats(0).in_flight, 3u * 2u);
  EXPECT_DOUBLE_EQ(network.stats(0).mean_latency(), 0.25);
}

TEST(NetworkTest, DelaysStayWithinJitterBoundsAverageTheLatencyAndReorder) {
  NetworkConfig config = quiet_config();
  config.latency = 0.3;
  config.jitter = 0.1;
  Network<Note> network(config, kFourASide);
  // 50 Hz from two robots: sends 0.02 s apart, far closer than the 0.2 s jitter range.
  const auto received = run(network, {{0, 1}, {0, 2}}, 2, 20000);

  ASSERT_GT(received.size(), 50000u);
  const Moments m = delay_moments(received);
  EXPECT_GE(m.min, 0.2);
  EXPECT_LE(m.max, 0.4);
  EXPECT_LT(m.min, 0.201);  // the whole range is used, not a narrower one
  EXPECT_GT(m.max, 0.399);
  EXPECT_NEAR(m.mean, 0.3, 0.002);
  EXPECT_NEAR(m.stddev, 0.1 / std::sqrt(3.0), 0.002);  // uniform on [0.2, 0.4]
  EXPECT_NEAR(network.stats(0).mean_latency(), 0.3, 0.002);

  // Reordering: some copy from robot 1 to robot 3 arrives before one sent earlier.
  std::uint64_t last_sequence = 0;
  bool reordered = false;
  for (const auto& r : received) {
    if (r.receiver.number != 3 || r.envelope.sender.number != 1) continue;
    if (r.envelope.sequence < last_sequence) reordered = true;
    last_sequence = std::max(last_sequence, r.envelope.sequence);
  }
  EXPECT_TRUE(reordered);
}

TEST(NetworkTest, JitterWiderThanTheLatencyNeverGivesANegativeDelay) {
  NetworkConfig config = quiet_config();
  config.latency = 0.05;
  config.jitter = 0.5;
  Network<Note> network(config, kFourASide);
  const auto received = run(network, {{1, 4}}, 1, 5000);

  const Moments m = delay_moments(received);
  EXPECT_GE(m.min, 0.0);
  EXPECT_LE(m.max, 0.1);
  EXPECT_NEAR(m.mean, 0.05, 0.002);
}

TEST(NetworkTest, LossFractionMatchesTheConfiguration) {
  NetworkConfig config = quiet_config();
  config.loss = 0.3;
  Network<Note> network(config, kFourASide);
  const auto received = run(network, {{0, 1}, {0, 2}, {0, 3}, {0, 4}}, 1, 3000);

  const TeamNetworkStats& stats = network.stats(0);
  const double copies = static_cast<double>(stats.sent * 3);
  EXPECT_EQ(stats.sent, 4u * 3000u);
  EXPECT_NEAR(static_cast<double>(stats.lost) / copies, 0.3, 0.01);
  EXPECT_EQ(stats.delivered, received.size());
  EXPECT_EQ(stats.delivered + stats.lost + stats.in_flight, stats.sent * 3);
}

TEST(NetworkTest, LossNeverChangesTheDelayOfAMessageThatSurvives) {
  NetworkConfig clean = quiet_config();
  clean.latency = 0.2;
  clean.jitter = 0.1;
  NetworkConfig lossy = clean;
  lossy.loss = 0.5;
  Network<Note> clean_network(clean, kFourASide);
  Network<Note> lossy_network(lossy, kFourASide);
  const auto all = run(clean_network, {{0, 1}, {0, 2}}, 3, 2000);
  const auto survivors = run(lossy_network, {{0, 1}, {0, 2}}, 3, 2000);

  std::map<std::tuple<int, int, std::uint64_t>, double> arrival;
  for (const auto& r : all) {
    arrival[{r.receiver.number, r.envelope.sender.number, r.envelope.sequence}] =
        r.envelope.arrives_at;
  }
  ASSERT_LT(survivors.size(), all.size() * 3 / 4);
  for (const auto& r : survivors) {
    EXPECT_EQ(r.envelope.arrives_at,
              (arrival[{r.receiver.number, r.envelope.sender.number, r.envelope.sequence}]));
  }
}

TEST(NetworkTest, OutageLosesEveryMessageOfThatTeamInItsWindowOnly) {
  NetworkConfig config = quiet_config();
  config.latency = 0.1;
  config.jitter = 0.05;
  config.outages = {{0, 2.0, 3.0, {}}};
  Network<Note> network(config, kFourASide);
  const auto received = run(network, {{0, 1}, {1, 1}}, 5, 500);

  int team0_before = 0;
  int team0_after = 0;
  int team1_during = 0;
  for (const auto& r : received) {
    if (r.receiver.team == 0) {
      // Nothing of team 0 arrives in the window, nothing sent in it arrives later.
      EXPECT_FALSE(r.envelope.arrives_at >= 2.0 && r.envelope.arrives_at < 3.0);
      EXPECT_FALSE(r.envelope.sent_at >= 2.0 && r.envelope.sent_at < 3.0);
      if (r.envelope.arrives_at < 2.0) ++team0_before;
      if (r.envelope.sent_at >= 3.0) ++team0_after;
    } else if (r.envelope.arrives_at >= 2.0 && r.envelope.arrives_at < 3.0) {
      ++team1_during;
    }
  }
  // 20 Hz to 3 teammates: about 3 x 20 copies per second on either side of the window.
  EXPECT_GT(team0_before, 3 * 35);
  EXPECT_GT(team0_after, 3 * 35);
  // Team 1 loses nothing, in the window or out of it.
  EXPECT_GE(team1_during, 3 * 18);
  EXPECT_EQ(network.stats(1).blacked_out, 0u);
  EXPECT_EQ(network.stats(1).lost, 0u);
  EXPECT_EQ(network.stats(1).delivered + network.stats(1).in_flight, network.stats(1).sent * 3);
  // 20 sends in the window, plus those still in the air when it opened.
  EXPECT_GE(network.stats(0).blacked_out, 3u * 20u);
  EXPECT_LE(network.stats(0).blacked_out, 3u * 23u);

  // The viewer's link health: at the window's end the link has been silent for about 1 s.
  Network<Note> probe(config, kFourASide);
  run(probe, {{0, 1}}, 5, 300);
  EXPECT_GT(probe.seconds_since_last_delivery({0, 1}, {0, 2}, 2.99), 0.99);
  EXPECT_LT(probe.seconds_since_last_delivery({0, 1}, {0, 2}, 2.99), 1.2);
}

TEST(NetworkTest, RateCapDropsTheExcessButNeverAPoliteSender) {
  NetworkConfig config = quiet_config();
  config.rate_cap = 10;
  Network<Note> network(config, kFourASide);
  // Robot 1 tries 100 Hz, robot 2 keeps exactly to 10 Hz, for 10 s.
  int chatty_accepted = 0;
  int polite_refused = 0;
  for (int tick = 0; tick < 1000; ++tick) {
    const double now = tick_time(tick);
    if (network.send({0, 1}, Note{tick}, now)) ++chatty_accepted;
    if (tick % 10 == 0 && !network.send({0, 2}, Note{tick}, now)) ++polite_refused;
    network.deliver(now);
  }
  // 10 Hz over 10 s plus the two-message burst allowance.
  EXPECT_GE(chatty_accepted, 100);
  EXPECT_LE(chatty_accepted, 102);
  EXPECT_EQ(polite_refused, 0);
  EXPECT_EQ(network.stats(0).rate_capped, static_cast<std::uint64_t>(1000 - chatty_accepted));
  EXPECT_EQ(network.stats(0).sent, static_cast<std::uint64_t>(chatty_accepted + 100));
}

TEST(NetworkTest, BroadcastReachesTeammatesOnlyNeverOpponentsOrTheSender) {
  Network<Note> network(quiet_config(), {4, 3});
  network.send({0, 2}, Note{42}, 0.0);
  network.deliver(1.0);
  for (int number = 1; number <= 4; ++number) {
    const auto inbox = network.inbox({0, number});
    if (number == 2) {
      EXPECT_TRUE(inbox.empty());
    } else {
      ASSERT_EQ(inbox.size(), 1u);
      EXPECT_EQ(inbox[0].payload.value, 42);
      EXPECT_EQ(inbox[0].sender, (RobotId{0, 2}));
    }
  }
  for (int number = 1; number <= 3; ++number) EXPECT_TRUE(network.inbox({1, number}).empty());
  EXPECT_THROW(network.send({1, 4}, Note{}, 0.0), std::out_of_range);
}

TEST(NetworkTest, SameSeedGivesTheSameDeliveriesAndAnotherSeedDoesNot) {
  NetworkConfig config = default_network_config();
  config.latency = 0.2;
  config.jitter = 0.15;
  config.loss = 0.2;
  config.seed = 2024;
  auto sequence = [](const NetworkConfig& c) {
    Network<Note> network(c, kFourASide);
    std::vector<std::tuple<int, int, int, int, std::uint64_t, double>> out;
    for (const auto& r : run(network, {{0, 1}, {0, 3}, {1, 2}}, 7, 3000)) {
      out.emplace_back(r.receiver.team, r.receiver.number, r.envelope.sender.team,
                       r.envelope.sender.number, r.envelope.sequence, r.envelope.arrives_at);
    }
    return out;
  };
  const auto first = sequence(config);
  EXPECT_GT(first.size(), 1000u);
  EXPECT_EQ(first, sequence(config));
  NetworkConfig other = config;
  other.seed = 2025;
  EXPECT_NE(first, sequence(other));
}

TEST(NetworkTest, InFlightQueueIsBoundedAndOverflowIsCounted) {
  NetworkConfig config = quiet_config();
  config.latency = 2.0;
  config.max_in_flight = 50;
  Network<Note> network(config, kFourASide);
  for (int tick = 0; tick < 400; ++tick) {
    network.send({0, 1}, Note{tick}, tick_time(tick));
    network.deliver(tick_time(tick));
    EXPECT_LE(network.in_flight(), 50u);
  }
  const TeamNetworkStats& stats = network.stats(0);
  EXPECT_EQ(network.in_flight(), 50u);
  EXPECT_GT(stats.overflowed, 0u);
  EXPECT_EQ(stats.delivered + stats.overflowed + stats.in_flight, stats.sent * 3);
}

TEST(NetworkTest, RejectsAnUnusableConfiguration) {
  NetworkConfig config = default_network_config();
  EXPECT_TRUE(network_config_problems(config, kFourASide).empty());
  config.loss = 1.5;
  config.jitter = -0.1;
  config.outages = {{2, 1.0, 0.5, {}}};
  EXPECT_EQ(network_config_problems(config, kFourASide).size(), 4u);
  EXPECT_THROW({ Network<Note> network(config, kFourASide); }, std::invalid_argument);
  EXPECT_FALSE(network_config_problems(default_network_config(), {4, 12}).empty());
}

}  // namespace
}  // namespace huddle::sim::net
