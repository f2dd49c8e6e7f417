// The match on its own thread. It ticks the Match at `speed` times real time, paced by a steady
// clock (the clock only decides when the next tick runs: the simulation stays deterministic),
// publishes a state frame to the hub `rate` times a second of wall time and every event as it
// happens (but a refused coach call's, which only the log and its coach get), and carries out
// the coaches' commands between ticks, answering each from this thread. It never waits for a
// client (frames are handed to the hub, which queues them) nor for the compiler: an upload is
// compiled on the runner's compiler thread (one for both teams, at most one upload per team at a
// time), and the match thread only installs the finished IR. The command queue is bounded
// (kMaxJobs, kMaxJobBytes): beyond it, and for a team's second upload while one is pending, a
// command is refused at once with `busy`.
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
#include <optional>
#include <thread>

#include "server/board.h"
#include "server/coach.h"
#include "server/hub.h"
#include "server/protocol.h"
#include "sim/match/match.h"

namespace huddle::server {

struct RunnerOptions {
  double speed = 1.0;  // match seconds per wall second, > 0
  double rate = 20.0;  // state frames per wall second, kMinRate..kMaxRate (serve.h)
  // Called on the runner thread about once a second and after the end record (flush the log).
  std::function<void()> flush;
  diag::WarningPolicy warnings;  // how coaches' uploads are compiled (the playbooks' policy)
};

class MatchRunner {
 public:
  MatchRunner(std::unique_ptr<sim::match::Match> match, Hub& hub, Board& board,
              RunnerOptions options);
  ~MatchRunner();
  MatchRunner(const MatchRunner&) = delete;
  MatchRunner& operator=(const MatchRunner&) = delete;

  void start();
  // Ends the thread after the current tick and writes the end record. Idempotent.
  void stop();

  // Commands waiting for the match thread, and their bytes (client text: play names, …).
  static constexpr std::size_t kMaxJobs = 64;
  static constexpr std::size_t kMaxJobBytes = 1 << 20;

  // Queues a coach command of `team`; its answer goes to `reply_to` (if still connected). A
  // command refused at once (`busy`) is not queued: its error is returned, for the caller to
  // send. Callable from any thread.
  std::optional<protocol::Error> submit(int team, protocol::Command command,
                                        std::weak_ptr<Subscriber> reply_to);

  std::int64_t ticks() const { return ticks_.load(std::memory_order_relaxed); }
  std::int64_t frames() const { return frames_.load(std::memory_order_relaxed); }
  double state_rate() const { return options_.rate; }

 private:
  struct Job {
    int team;
    protocol::Command command;
    std::weak_ptr<Subscriber> reply_to;
    std::optional<CompiledUpload> compiled;  // an upload to install (command: its source)
  };
  struct Compile {
    int team;
    protocol::Command command;  // the upload
    std::string file_name;      // the team's playbook's, for the diagnostics
    std::weak_ptr<Subscriber> reply_to;
  };

  void run();
  void compile_uploads();  // the compiler thread
  void execute(Job& job);
  // The match description for hello and /api/match; `announce`: also a `match` message to
  // every client (a coach changed it).
  void publish_info(bool announce);
  void publish_allowed(bool force);
  void publish_events();
  void publish_state();

  std::unique_ptr<sim::match::Match> match_;
  Hub& hub_;      // the sessions, to broadcast to
  Board& board_;  // what the match publishes
  RunnerOptions options_;
  std::thread thread_;
  std::thread compiler_;
  std::mutex mutex_;  // guards what follows up to the atomics
  std::condition_variable wake_;
  std::condition_variable compile_wake_;
  std::deque<Job> jobs_;
  std::size_t job_bytes_ = 0;
  std::deque<Compile> compiles_;
  std::array<bool, 2> upload_pending_ = {false, false};  // queued, compiling or installing
  bool stopping_ = false;
  std::atomic<std::int64_t> ticks_{0};
  std::atomic<std::int64_t> frames_{0};
  // Runner-thread state.
  std::int64_t seq_ = 0;
  std::array<std::vector<std::string>, 3> allowed_;
};

}  // namespace huddle::server
