// The hub: the registry of connected WebSocket sessions (weak pointers: a session's lifetime is
// its own) and the broadcast of one serialised frame to all of them. The match's published facts
// are the board's (board.h).
//
// Sessions live on lanes: one I/O thread each (serve.cpp), whose handlers never run
// concurrently. A broadcast hands each lane one task that gives the frame to every session of
// that lane in turn, rather than one task per session: with a thousand viewers the fan-out is
// then a loop of writes on each I/O thread instead of a thousand cross-thread wake-ups. Each lane
// keeps its own sessions, and its task walks them there: the thread that broadcasts (the
// match's) only posts the frame, and never touches a session, whose reference counts then stay
// in the cache of the core that runs it.
//
// Thread-safe. A lane's task takes its sessions under that lane's lock and sends outside it, so a
// session that sends or leaves while a broadcast runs never deadlocks. Beast-free:
// sessions are seen through the Subscriber interface, lanes through the function that runs a
// task on them.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "server/board.h"

namespace huddle::server {

enum class FrameKind {
  State,  // a state frame: a slow session keeps only the newest
  // hello, match, allowed, events, ack, error, upload_result, coach_joined: kept, up to the
  // session's cap
  Message,
};

class Subscriber {
 public:
  virtual ~Subscriber() = default;
  // Queues a frame; callable from any thread, returns at once.
  virtual void send(Frame frame, FrameKind kind) = 0;
  // The same, called on the session's own lane.
  virtual void deliver(Frame frame, FrameKind kind) = 0;
  // The answer to one of this session's commands (a Message); `refusal` is the error's code
  // when it was refused, "" otherwise (the session counts refusals). Callable from any thread.
  virtual void answer(Frame frame, std::string refusal) = 0;
  // The team this session coaches, -1 for a spectator; callable from any thread.
  virtual int team() const = 0;
  // Closes the connection with 1001 (going away); callable from any thread.
  virtual void shut_down() = 0;
  // Closes the socket at once, without a close handshake; callable from any thread.
  virtual void drop() = 0;
};

// Runs a task on one lane's thread, later; callable from any thread.
using LanePost = std::function<void(std::function<void()>)>;

class Hub {
 public:
  // One poster per lane, set once before the I/O threads start.
  void set_lanes(std::vector<LanePost> lanes);
  // `lane` is the index of the session's lane in set_lanes' vector; throws std::out_of_range for
  // another.
  void join(const std::shared_ptr<Subscriber>& session, std::size_t lane);
  void leave(const Subscriber* session);
  std::size_t size() const;

  void broadcast(const Frame& frame, FrameKind kind);
  // One `allowed` frame per role: [0] spectators, [1] home's coach, [2] away's coach.
  void broadcast_by_role(const std::array<Frame, 3>& frames);
  // The sessions that coach `team` now.
  std::vector<std::shared_ptr<Subscriber>> coaches(int team) const;
  void shut_down_all();
  void drop_all();

  // State frames a slow session replaced by a newer one before sending it (for tests and the
  // load benchmark: the slow-viewer policy at work).
  void count_replaced_state() { replaced_.fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t replaced_states() const { return replaced_.load(std::memory_order_relaxed); }

 private:
  using Batch = std::vector<std::shared_ptr<Subscriber>>;
  // One lane and its sessions, in the order they joined.
  struct Lane {
    LanePost post;
    mutable std::mutex mutex;  // guards sessions
    std::vector<std::pair<const Subscriber*, std::weak_ptr<Subscriber>>> sessions;
    std::atomic<std::size_t> size{0};  // sessions.size(), read without the lock
    Batch scratch;  // the broadcast task's, on the lane's thread: its capacity is kept
  };
  // The sessions of `lane` still alive, appended to `out`.
  static void live(const Lane& lane, Batch& out);
  Batch live() const;
  static void deliver_all(Lane& lane, const Frame& frame, FrameKind kind);

  std::vector<std::unique_ptr<Lane>> lanes_;  // set once, before any session joins

  std::atomic<std::uint64_t> replaced_{0};
};

}  // namespace huddle::server
