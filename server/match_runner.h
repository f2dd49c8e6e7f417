// The match on its own thread. It ticks the Match at `speed` times real time, paced by a steady
// clock (the clock only decides when the next tick runs: the simulation stays deterministic),
// publishes a state frame to the hub `rate` times a second of wall time and every event as it
// happens, and carries out the coaches' commands between ticks, answering each from this
// thread. It never waits for a client: frames are handed to the hub, which queues them.
//
// When the simulation cannot keep up (a high speed on a slow machine) it ticks as fast as it
// can and still publishes frames on time; a backlog of more than half a second is dropped rather
// than caught up in a burst.
//
// After full time the end record is written and the final state keeps streaming, so viewers
// see the result; stop() ends the thread and writes the end record if full time never came.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "server/hub.h"
#include "server/protocol.h"
#include "sim/match/match.h"

namespace huddle::server {

struct RunnerOptions {
  double speed = 1.0;  // match seconds per wall second, > 0
  double rate = 20.0;  // state frames per wall second, 1..60
  // Called on the runner thread about once a second and after the end record (flush the log).
  std::function<void()> flush;
};

class MatchRunner {
 public:
  MatchRunner(std::unique_ptr<sim::match::Match> match, Hub& hub, RunnerOptions options);
  ~MatchRunner();
  MatchRunner(const MatchRunner&) = delete;
  MatchRunner& operator=(const MatchRunner&) = delete;

  void start();
  // Ends the thread after the current tick and writes the end record. Idempotent.
  void stop();

  // Queues a coach command of `team`; its answer goes to `reply_to` (if still connected).
  void submit(int team, protocol::Command command, std::weak_ptr<Subscriber> reply_to);

  std::int64_t ticks() const { return ticks_.load(std::memory_order_relaxed); }
  std::int64_t frames() const { return frames_.load(std::memory_order_relaxed); }
  double state_rate() const { return options_.rate; }

 private:
  struct Job {
    int team;
    protocol::Command command;
    std::weak_ptr<Subscriber> reply_to;
  };

  void run();
  // The match description for hello and /api/match; `announce`: also a `match` message to
  // every client (a coach changed it).
  void publish_info(bool announce);
  void publish_allowed(bool force);
  void publish_events();
  void publish_state();

  std::unique_ptr<sim::match::Match> match_;
  Hub& hub_;
  RunnerOptions options_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  std::atomic<std::int64_t> ticks_{0};
  std::atomic<std::int64_t> frames_{0};
  // Runner-thread state.
  std::int64_t seq_ = 0;
  std::array<std::vector<std::string>, 3> allowed_;
  std::array<std::uint64_t, 2> last_delivered_ = {0, 0};
  std::array<double, 2> last_delivery_time_ = {0, 0};
};

}  // namespace huddle::server
