// `huddle serve`: a match between two playbooks, streamed to browsers (docs/protocol.md).
// Beast-free, so that the cli can call it without compiling Beast.
//
// Threads: the match runner's thread (the Match, paced; coach commands are carried out there),
// its compiler thread (uploaded playbooks), and `io_threads` threads running the sockets, each with
// its own io_context: a lane of hub.h, the only thread its sessions run on. SIGINT/SIGTERM/SIGHUP
// (serve) or Server::stop() stop cleanly: the runner writes the match log's end record, the log is
// flushed and closed, every WebSocket is closed with 1001 (going away).
//
// After full time the server keeps serving: the final state keeps streaming so that viewers
// show the result, and the logs stay available; a new match needs a new `huddle serve`.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/diag/warning_policy.h"
#include "sim/match/match_config.h"

namespace huddle::server {

// The bounds of ServeOptions' speed and rate, checked by the server and by `huddle serve`'s flags.
inline constexpr double kMaxSpeed = 1000;  // match seconds per wall second
inline constexpr double kMinRate = 1;      // state frames per wall second
inline constexpr double kMaxRate = 60;
// "1 to 60 Hz": the rate's bounds in the words of every message that names them.
std::string rate_bounds();

struct ServeOptions {
  // The playbooks' files (required; `huddle serve` gives the example playbooks when --home or
  // --away is missing: cli/flags.h).
  std::string home;
  std::string away;
  // The rest of the match (profile, seed, halves, radios, faults): the options `huddle run`
  // takes, with its defaults.
  sim::match::MatchOptions match;
  diag::WarningPolicy warnings;  // both playbooks' and every upload's (-Wno-, -Werror)
  std::uint16_t port = 8080;     // 0: any free port (Server::port() tells which)
  std::string bind = "127.0.0.1";
  double speed = 1.0;            // match seconds per second, > 0 and <= kMaxSpeed
  double rate = 20;              // state frames per second, kMinRate..kMaxRate
  std::string log_dir = "logs";  // created when missing
  std::string web_root;          // empty: $HUDDLE_WEB_ROOT, else the source tree's web/
  // Empty: random. A given token must carry at least 128 bits (token_problem()).
  std::string home_token;
  std::string away_token;
  int io_threads = 0;  // 0: four per core, at most 16
  // Connections at once from one IP address, HTTP and WebSocket (0: no limit), and WebSocket
  // viewers in all (0: no limit); one more is answered 503.
  std::size_t max_per_address = 64;
  std::size_t max_viewers = 2000;
  // Origins besides the server's own whose pages may open the WebSocket (`http://host:port`).
  std::vector<std::string> allowed_origins;
  // An HTTP connection that neither sends nor takes a byte for this long is closed (a download
  // that keeps moving never is).
  double idle_timeout_seconds = 30;
  // Both set: https:// and wss:// with this PEM certificate (chain) and private key.
  std::string tls_cert;
  std::string tls_key;
};

// Why `token` is no good as a coach token, or "" when it is: it must be printable ASCII without
// spaces and carry at least 128 bits, counted as 4 a character when all are hex digits, else 6
// (a base64url character's).
std::string token_problem(std::string_view token);

// Why a server could not start: exit code 1 for a playbook with errors (the message is its
// diagnostics, as `huddle check` prints them), 2 for anything else. `usage`: the options
// themselves are wrong (a bad value, a match that cannot be played), not the machine (a file
// that cannot be read, a port taken), so `huddle serve` points at its --help as for a bad flag.
class ServeError : public std::runtime_error {
 public:
  ServeError(int exit_code, const std::string& message, bool usage = false)
      : std::runtime_error(message), exit_code_(exit_code), usage_(usage) {}
  int exit_code() const { return exit_code_; }
  bool usage() const { return usage_; }

 private:
  int exit_code_;
  bool usage_;
};

// The web root that `options` resolves to: --web-root, else $HUDDLE_WEB_ROOT, else the
// source tree's web/ folder.
std::string resolve_web_root(const ServeOptions& options);

// One running server (tests and benchmarks run it in-process).
class Server {
 public:
  // Compiles both playbooks, opens the log, builds the match and binds the port. Throws
  // ServeError.
  explicit Server(const ServeOptions& options);
  ~Server();  // stop()
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Starts the match and the socket threads.
  void start();
  // Stops cleanly (see the header comment). Idempotent; callable from any thread but the
  // server's own.
  void stop();

  std::uint16_t port() const;
  const std::string& token(int team) const;
  const std::string& log_path() const;
  std::int64_t ticks() const;             // match ticks so far
  std::int64_t frames() const;            // state frames published so far
  std::size_t sessions() const;           // WebSocket sessions connected
  std::uint64_t replaced_states() const;  // state frames dropped for slow viewers

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs a server until SIGINT, SIGTERM or SIGHUP; raises the soft descriptor limit to the hard one
// first (a thousand viewers need more than the common default of 1024); prints each team's coach
// token and `Huddle serving http://ADDR:PORT/` on stdout. Throws ServeError, before printing
// anything, when the server cannot start; the caller reports it (`huddle serve` as its other
// errors). Returns 0 after a clean stop.
int serve(const ServeOptions& options);

}  // namespace huddle::server
