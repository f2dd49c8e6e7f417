// `huddle lsp`: the Language Server Protocol over JSON-RPC. Server is the protocol's state
// machine, one message in, the messages to send out; it holds the only JSON (server_json.cpp).
// run_stdio frames messages on stdin/stdout and debounces diagnostics (transport.cpp).
#pragma once

#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "lsp/workspace.h"

namespace huddle::lsp {

class Server {
 public:
  explicit Server(std::string prelude_uri, diag::WarningPolicy warnings = {});

  // One message's content (the bytes after the header); returns the replies to send. Never
  // throws on what a client sends: malformed JSON, unknown methods and bad parameters get the
  // protocol's error replies.
  std::vector<std::string> receive(std::string_view message);
  // The reply to a frame whose header could not be read.
  std::string unreadable_frame(std::string_view why) const;

  // Documents whose diagnostics changed since they were last published.
  bool has_pending() const { return !pending_.empty(); }
  // publishDiagnostics for each of them.
  std::vector<std::string> publish_pending();

  bool exited() const { return exited_; }
  // The protocol's: 0 after a shutdown request, 1 when the client exits without one.
  int exit_code() const { return shut_down_ ? 0 : 1; }

 private:
  friend class Dispatch;  // server_json.cpp: every method, where the JSON is

  Workspace workspace_;
  std::set<std::string> pending_;
  bool initialized_ = false;
  bool shut_down_ = false;
  bool exited_ = false;
};

// How long diagnostics wait for the next keystroke: typing produces a burst of changes, and
// only the last needs compiling.
inline constexpr std::chrono::milliseconds kDebounce{10};

// Serves on file descriptors `in` and `out` (stdin and stdout) until `exit` or the end of the
// input; returns the exit code. The prelude is written read-only under `prelude_dir`.
int run_stdio(int in, int out, const std::string& prelude_dir,
              const diag::WarningPolicy& warnings = {});

}  // namespace huddle::lsp
