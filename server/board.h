// The board: the match's published facts, which the match runner writes and every session and
// HTTP request reads (its description for hello and /api/match, each team's playbook text, what
// each role may send now, the newest state frame). Sessions themselves are the hub's (hub.h).
//
// Thread-safe: one lock, held only to copy a fact in or out.
#pragma once

#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace huddle::server {

using Frame = std::shared_ptr<const std::string>;

class Board {
 public:
  void set_match_info(std::string json);
  std::string match_info() const;  // "{}" until set
  void set_playbook(int team, std::string source, std::string path);
  std::pair<std::string, std::string> playbook(int team) const;  // source, path
  // What a role may send now: index 0 spectators, 1 home, 2 away.
  void set_allowed(std::array<std::vector<std::string>, 3> allowed);
  std::vector<std::string> allowed(int team) const;  // team -1: a spectator's
  void set_latest_state(Frame frame);
  Frame latest_state() const;  // null until set

 private:
  mutable std::mutex mutex_;  // guards what follows
  std::string match_info_ = "{}";
  std::array<std::pair<std::string, std::string>, 2> playbooks_;
  std::array<std::vector<std::string>, 3> allowed_;
  Frame latest_state_;
};

// The index of a role in the board's and the hub's per-role arrays: 0 spectators, 1 home, 2 away.
inline std::size_t role_index(int team) { return team == 0 ? 1 : team == 1 ? 2 : 0; }

}  // namespace huddle::server
