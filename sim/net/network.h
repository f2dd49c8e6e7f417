// The simulated team radio: every message a robot sends is a broadcast to its own teammates,
// each copy delayed (latency with jitter), possibly lost, blacked out by a scripted outage, or
// refused at the sender by a per-robot rate cap. Physics and network know nothing of agents:
// the payload type is the coordination runtime's, so the network is a template over it.
//
// Deterministic by construction: every directed link (sender -> receiver) has its own loss and
// latency streams derived from the seed, every copy draws one value from each whatever its fate,
// and delivery is ordered by (arrival time, sender, sender's sequence number). Changing the loss
// fraction therefore never changes the latency of a message that survives, and the same seed and
// sends give the same deliveries, byte for byte.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ir/ir.h"
#include "sim/common/random.h"
#include "sim/common/robot.h"

namespace huddle::sim::net {

inline constexpr int kTeams = 2;
// Robots per team the network can address (numbers 1..kMaxRobotsPerTeam): any team a playbook
// can describe. It also lays out the links' random streams, so a match depends on it.
inline constexpr int kMaxRobotsPerTeam = ir::kMaxTeamSize;

using sim::RobotId;

// Every message of `team` whose transit overlaps [start, end) is lost: nothing of that team is
// received during the window and nothing sent in it ever arrives. Other teams are unaffected.
// With `robots`, a partition: only the copies between those robots and the rest of the team are
// lost, so each side still hears itself (and may elect a leader of its own).
struct Outage {
  int team = 0;
  double start = 0;         // s, match time, inclusive
  double end = 0;           // s, exclusive
  std::vector<int> robots;  // robot numbers of one side; empty: the whole radio
};

struct NetworkConfig {
  // s, mean one-way delay of every copy.
  double latency = 0.05;
  // s, half-width of a uniform jitter around `latency`: a copy's delay is uniform in
  // [latency - j, latency + j] with j = min(jitter, latency), so a delay is never negative and
  // the mean stays exactly `latency`. Copies of one sender may overtake each other (reordering)
  // whenever 2 j exceeds the interval between its sends.
  double jitter = 0.01;
  // Fraction 0..1 of copies lost, drawn independently per receiver.
  double loss = 0.0;
  // Messages/s a robot may send (token bucket); sends beyond it are refused and counted.
  // 0 means no cap.
  double rate_cap = 10.0;
  // Messages a robot that has been quiet may send back to back before the cap bites (the
  // bucket's depth, >= 1). Two lets a robot at exactly `rate_cap` never lose a send to rounding
  // of tick times.
  double rate_burst = 2.0;
  std::vector<Outage> outages;
  std::uint64_t seed = 0;
  // Copies in flight over the whole network, the bound on its memory (each copy holds one
  // payload). When full, a new copy is dropped and counted as `overflowed`. 4096 holds 8
  // robots at 10 Hz (240 copies/s) with 16 s of latency; a queue that fills means the
  // configuration asks for more than any experiment does.
  std::size_t max_in_flight = 4096;
};

NetworkConfig default_network_config();

// What is wrong with a configuration, one line per problem; empty when it is usable. Callers that
// take a configuration from a user (command-line flags) report these; the network itself throws
// std::invalid_argument on a configuration with problems, which is a bug in its caller.
std::vector<std::string> network_config_problems(const NetworkConfig& config,
                                                 std::array<int, kTeams> team_sizes);

// Counters of one team's radio since the match began. Counts are of per-receiver copies except
// `sent` and `rate_capped`, which count broadcasts.
struct TeamNetworkStats {
  std::uint64_t sent = 0;               // broadcasts accepted
  std::uint64_t rate_capped = 0;        // broadcasts refused by the sender's rate cap
  std::uint64_t delivered = 0;          // copies delivered
  std::uint64_t lost = 0;               // copies lost at random (`loss`)
  std::uint64_t blacked_out = 0;        // copies lost to a scripted outage
  std::uint64_t overflowed = 0;         // copies dropped because `max_in_flight` was reached
  std::uint64_t in_flight = 0;          // copies scheduled and not yet delivered
  double latency_sum = 0;               // s, sum of the delays of delivered copies
  std::optional<double> last_delivery;  // s, arrival time of the last copy delivered; none yet

  // s, mean delay of delivered copies; 0 before the first delivery.
  double mean_latency() const {
    return delivered == 0 ? 0.0 : latency_sum / static_cast<double>(delivered);
  }
};

template <class Payload>
struct Envelope {
  RobotId sender;
  std::uint64_t sequence = 0;  // the sender's broadcast count, from 0: gaps are lost messages
  double sent_at = 0;          // s, match time of send()
  double arrives_at = 0;       // s, match time at which it became deliverable
  Payload payload;
};

namespace detail {

// Everything the network decides that does not depend on the payload: the rate buckets, the
// per-link random streams, outages, statistics. Network<Payload> only stores and orders copies.
class NetworkCore {
 public:
  NetworkCore(NetworkConfig config, std::array<int, kTeams> team_sizes);

  const NetworkConfig& config() const { return config_; }
  int team_size(int team) const { return team_sizes_[static_cast<std::size_t>(team)]; }
  bool valid(RobotId id) const {
    return id.team >= 0 && id.team < kTeams && id.number >= 1 && id.number <= team_size(id.team);
  }

  // The rate cap: true when `sender` may broadcast at `now` (and charges it), false when the
  // broadcast is refused (and counts it).
  bool admit(RobotId sender, double now);
  std::uint64_t next_sequence(RobotId sender);
  // One copy's fate: its arrival time, or nothing when it is lost (and counted).
  std::optional<double> route(RobotId sender, RobotId receiver, double now);
  void on_delivered(RobotId sender, RobotId receiver, double sent_at, double arrives_at);

  const TeamNetworkStats& stats(int team) const { return stats_[static_cast<std::size_t>(team)]; }
  double last_delivery(RobotId from, RobotId to) const { return last_delivery_[link(from, to)]; }
  std::size_t in_flight() const { return in_flight_; }

 private:
  static std::size_t robot(RobotId id) {
    return static_cast<std::size_t>(id.team * kMaxRobotsPerTeam + id.number - 1);
  }
  static std::size_t link(RobotId from, RobotId to) {
    return robot(from) * kMaxRobotsPerTeam + static_cast<std::size_t>(to.number - 1);
  }
  bool blacked_out(RobotId sender, RobotId receiver, double sent_at, double arrives_at) const;

  static constexpr std::size_t kRobots = kTeams * kMaxRobotsPerTeam;
  static constexpr std::size_t kLinks = kRobots * kMaxRobotsPerTeam;

  NetworkConfig config_;
  std::array<int, kTeams> team_sizes_;
  std::array<TeamNetworkStats, kTeams> stats_{};
  std::array<double, kRobots> tokens_{};
  std::array<double, kRobots> last_send_{};
  std::array<std::uint64_t, kRobots> sequence_{};
  std::vector<Random> loss_streams_;     // one per link
  std::vector<Random> latency_streams_;  // one per link
  std::array<double, kLinks> last_delivery_{};
  std::size_t in_flight_ = 0;
};

// A robot id outside the network's teams is a bug in the caller: std::out_of_range.
[[noreturn]] void throw_invalid_robot(RobotId id);

}  // namespace detail

template <class Payload>
class Network {
 public:
  // Robots of team t are numbered 1..team_sizes[t].
  Network(NetworkConfig config, std::array<int, kTeams> team_sizes)
      : core_(std::move(config), team_sizes) {
    queue_.reserve(core_.config().max_in_flight);
    free_slots_.reserve(core_.config().max_in_flight);
    for (std::size_t t = 0; t < kTeams; ++t) {
      inboxes_[t].resize(static_cast<std::size_t>(team_sizes[t]));
    }
  }

  // Broadcasts `payload` from `sender` to each of its teammates (never to itself, never to the
  // other team). Returns false when the rate cap refused it: then no teammate gets it. The
  // payload is copied once per receiver, so it should be small plain data; copies wait in slots
  // that are reused, so steady-state sending allocates nothing.
  bool send(RobotId sender, const Payload& payload, double now) {
    check(sender);
    if (!core_.admit(sender, now)) return false;
    const std::uint64_t sequence = core_.next_sequence(sender);
    for (int number = 1; number <= core_.team_size(sender.team); ++number) {
      if (number == sender.number) continue;
      const RobotId receiver{sender.team, number};
      if (const auto arrives_at = core_.route(sender, receiver, now)) {
        std::uint32_t slot = 0;
        if (free_slots_.empty()) {
          slot = static_cast<std::uint32_t>(slots_.size());
          slots_.push_back(Envelope<Payload>{sender, sequence, now, *arrives_at, payload});
        } else {
          slot = free_slots_.back();
          free_slots_.pop_back();
          Envelope<Payload>& e = slots_[slot];
          e.sender = sender;
          e.sequence = sequence;
          e.sent_at = now;
          e.arrives_at = *arrives_at;
          e.payload = payload;
        }
        queue_.push_back(InFlight{*arrives_at, sender, sequence, receiver, slot});
        std::push_heap(queue_.begin(), queue_.end(), later);
      }
    }
    return true;
  }

  // Empties every inbox, then moves into them the copies due by `now`, in (arrival time, sender,
  // sequence) order. Call it once per agent step, before the agents read their inboxes. A copy
  // due within a nanosecond of `now` counts as due, so rounding in tick times never holds a
  // message back a tick. Returns the number of copies delivered.
  std::size_t deliver(double now) {
    for (auto& team : inboxes_) {
      for (auto& inbox : team) inbox.clear();
    }
    std::size_t count = 0;
    while (!queue_.empty() && queue_.front().arrives_at <= now + kDueTolerance) {
      std::pop_heap(queue_.begin(), queue_.end(), later);
      const InFlight copy = queue_.back();
      queue_.pop_back();
      Envelope<Payload>& envelope = slots_[copy.slot];
      core_.on_delivered(envelope.sender, copy.receiver, envelope.sent_at, envelope.arrives_at);
      inbox_of(copy.receiver).push_back(std::move(envelope));
      free_slots_.push_back(copy.slot);
      ++count;
    }
    return count;
  }

  // What `receiver` got at the last deliver(); valid until the next one.
  std::span<const Envelope<Payload>> inbox(RobotId receiver) const {
    check(receiver);
    return inboxes_[static_cast<std::size_t>(receiver.team)]
                   [static_cast<std::size_t>(receiver.number - 1)];
  }

  const TeamNetworkStats& stats(int team) const {
    check(RobotId{team, 1});
    return core_.stats(team);
  }

  // s, arrival time of the last copy delivered on the link `from` -> `to`; -infinity if none.
  double last_delivery(RobotId from, RobotId to) const {
    check(from);
    check(to);
    return core_.last_delivery(from, to);
  }
  // s since the last copy delivered on the link (the viewer's "network health"); +infinity if
  // none ever was.
  double seconds_since_last_delivery(RobotId from, RobotId to, double now) const {
    return now - last_delivery(from, to);
  }

  std::size_t in_flight() const { return core_.in_flight(); }
  const NetworkConfig& config() const { return core_.config(); }

 private:
  static constexpr double kDueTolerance = 1e-9;  // s

  // A copy in flight: its heap key, and the slot holding its envelope (the heap moves only
  // these few bytes, never a payload).
  struct InFlight {
    double arrives_at = 0;
    RobotId sender;
    std::uint64_t sequence = 0;
    RobotId receiver;
    std::uint32_t slot = 0;  // index into slots_
  };

  // Heap order: the root is the copy to deliver first. Ties are broken down to the receiver so
  // that the order is total and no detail of the heap algorithm can show through.
  static bool later(const InFlight& a, const InFlight& b) {
    if (a.arrives_at != b.arrives_at) return a.arrives_at > b.arrives_at;
    if (a.sender != b.sender) return a.sender > b.sender;
    if (a.sequence != b.sequence) return a.sequence > b.sequence;
    return a.receiver > b.receiver;
  }

  void check(RobotId id) const {
    if (!core_.valid(id)) detail::throw_invalid_robot(id);
  }

  std::vector<Envelope<Payload>>& inbox_of(RobotId id) {
    return inboxes_[static_cast<std::size_t>(id.team)][static_cast<std::size_t>(id.number - 1)];
  }

  detail::NetworkCore core_;
  std::vector<InFlight> queue_;  // a binary heap, capacity max_in_flight from the start
  // The envelopes in flight, by slot; a delivered copy's slot is reused by a later one (with the
  // storage its moved-from payload kept).
  std::vector<Envelope<Payload>> slots_;
  std::vector<std::uint32_t> free_slots_;
  std::array<std::vector<std::vector<Envelope<Payload>>>, kTeams> inboxes_;
};

}  // namespace huddle::sim::net
