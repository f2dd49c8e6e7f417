// The hub: what every session shares. The registry of connected WebSocket sessions (weak
// pointers: a session's lifetime is its own), the broadcast of one serialised frame to all of
// them, and the match's published facts (its description, each team's playbook text, what each
// role may do now, the newest state frame) that the match runner writes and sessions read.
//
// Thread-safe. A broadcast copies the sessions' weak pointers under the lock and sends outside
// it, so a session that sends or leaves while a broadcast runs never deadlocks. Beast-free:
// sessions are seen through the Subscriber interface.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

namespace huddle::server {

using Frame = std::shared_ptr<const std::string>;

enum class FrameKind {
  State,    // a state frame: a slow session keeps only the newest
  Message,  // hello, allowed, event, ack, error, upload_result: kept, up to the session's cap
};

class Subscriber {
 public:
  virtual ~Subscriber() = default;
  // Queues a frame; callable from any thread, returns at once.
  virtual void send(Frame frame, FrameKind kind) = 0;
  // The team this session coaches, -1 for a spectator; callable from any thread.
  virtual int team() const = 0;
  // Closes the connection with 1001 (going away); callable from any thread.
  virtual void shut_down() = 0;
  // Closes the socket at once, without a close handshake; callable from any thread.
  virtual void drop() = 0;
};

class Hub {
 public:
  void join(const std::shared_ptr<Subscriber>& session);
  void leave(const Subscriber* session);
  std::size_t size() const;

  void broadcast(const Frame& frame, FrameKind kind);
  // One `allowed` frame per role: [0] spectators, [1] home's coach, [2] away's coach.
  void broadcast_by_role(const std::array<Frame, 3>& frames);
  void shut_down_all();
  void drop_all();

  // State frames a slow session replaced by a newer one before sending it (for tests and the
  // load benchmark: the slow-viewer policy at work).
  void count_replaced_state() { replaced_.fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t replaced_states() const { return replaced_.load(std::memory_order_relaxed); }

  // --- what the match runner publishes ------------------------------------------------------
  void set_match_info(std::string json);
  std::string match_info() const;
  void set_playbook(int team, std::string source, std::string path);
  std::pair<std::string, std::string> playbook(int team) const;  // source, path
  // What a role may send now: index 0 spectators, 1 home, 2 away.
  void set_allowed(std::array<std::vector<std::string>, 3> allowed);
  std::vector<std::string> allowed(int team) const;
  void set_latest_state(Frame frame);
  Frame latest_state() const;

 private:
  std::vector<std::shared_ptr<Subscriber>> live() const;

  mutable std::mutex mutex_;
  std::unordered_map<const Subscriber*, std::weak_ptr<Subscriber>> sessions_;
  std::string match_info_ = "{}";
  std::array<std::pair<std::string, std::string>, 2> playbooks_;
  std::array<std::vector<std::string>, 3> allowed_;
  Frame latest_state_;
  std::atomic<std::uint64_t> replaced_{0};
};

}  // namespace huddle::server
