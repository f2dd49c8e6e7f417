#include "server/serve.h"

#include <sys/resource.h>

#include <algorithm>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/ssl/context.hpp>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "compiler/compile.h"
#include "server/coach.h"
#include "server/context.h"
#include "server/hub.h"
#include "server/listener.h"
#include "server/log_file.h"
#include "server/match_runner.h"
#include "sim/match/match.h"

#ifndef HUDDLE_DEFAULT_WEB_ROOT
#error "HUDDLE_DEFAULT_WEB_ROOT must name the source tree's web/ folder (server/CMakeLists.txt)"
#endif

namespace huddle::server {

namespace net = boost::asio;
namespace fs = std::filesystem;

namespace {

struct Playbook {
  std::shared_ptr<const ir::Playbook> ir;
  std::string source;
};

Playbook load_playbook(const std::string& path, const diag::WarningPolicy& warnings) {
  if (path.empty()) throw ServeError(2, "both playbooks, home and away, must be given", true);
  diag::SourceManager sources;
  compiler::FileCompileOutput compiled = compiler::compile_file(sources, path, warnings);
  if (compiled.read_error) throw ServeError(2, *compiled.read_error);
  compiler::CompileOutput& output = compiled.output;
  if (!output.playbook) {
    std::string diagnostics;
    for (const diag::Diagnostic& d : output.diagnostics.all()) {
      diagnostics += diag::render_console(d, sources);
    }
    throw ServeError(1, diagnostics);
  }
  return {std::make_shared<const ir::Playbook>(std::move(*output.playbook)),
          sources.file(compiled.file).text};
}

// logs/match-YYYYMMDD-HHMMSS-seedN.jsonl, made unique with a counter.
fs::path new_log_path(const fs::path& dir, std::uint64_t seed) {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &local);
  const std::string base = std::string("match-") + stamp + "-seed" + std::to_string(seed);
  fs::path path = dir / (base + ".jsonl");
  for (int n = 2; fs::exists(path); ++n) path = dir / (base + "-" + std::to_string(n) + ".jsonl");
  return path;
}

// Lower case, without a trailing slash: the form routes.cpp compares an Origin header in.
std::string normal_origin(std::string_view origin) {
  std::string out(origin);
  while (!out.empty() && out.back() == '/') out.pop_back();
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Runs one lane until it is stopped. An exception that escapes a handler is our bug: it is
// logged, the objects of that handler (one connection's) are gone with it, and the lane goes on
// serving every other connection.
void run_lane(net::io_context& io) {
  for (;;) {
    try {
      io.run();
      return;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "huddle serve: internal error on an I/O thread: %s\n", e.what());
    } catch (...) {
      std::fprintf(stderr, "huddle serve: internal error on an I/O thread\n");
    }
  }
}

// The soft descriptor limit raised to the hard one: each viewer holds a socket, and the common
// soft default of 1024 would stop the server short of a thousand viewers.
void raise_descriptor_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur >= limit.rlim_max) return;
  limit.rlim_cur = limit.rlim_max;
  if (setrlimit(RLIMIT_NOFILE, &limit) != 0) {
    std::fprintf(stderr, "huddle serve: cannot raise the descriptor limit\n");
  }
}

// The server's TLS: 1.2 or later, the certificate chain and key of --tls-cert and --tls-key.
std::unique_ptr<net::ssl::context> tls_context(const std::string& cert, const std::string& key) {
  auto context = std::make_unique<net::ssl::context>(net::ssl::context::tls_server);
  context->set_options(net::ssl::context::default_workarounds | net::ssl::context::no_sslv2 |
                       net::ssl::context::no_sslv3 | net::ssl::context::no_tlsv1 |
                       net::ssl::context::no_tlsv1_1 | net::ssl::context::single_dh_use);
  boost::system::error_code ec;
  context->use_certificate_chain_file(cert, ec);
  if (ec) throw ServeError(2, "cannot use the TLS certificate " + cert + ": " + ec.message());
  context->use_private_key_file(key, net::ssl::context::pem, ec);
  if (ec) throw ServeError(2, "cannot use the TLS private key " + key + ": " + ec.message());
  if (SSL_CTX_check_private_key(context->native_handle()) != 1) {
    throw ServeError(2,
                     "the TLS private key " + key + " does not belong to the certificate " + cert);
  }
  return context;
}

}  // namespace

std::string rate_bounds() {
  return std::to_string(static_cast<int>(kMinRate)) + " to " +
         std::to_string(static_cast<int>(kMaxRate)) + " Hz";
}

std::string token_problem(std::string_view token) {
  if (token.empty()) return "a token cannot be empty";
  bool hex = true;
  for (const char c : token) {
    if (c <= ' ' || c > '~') return "a token is printable ASCII without spaces";
    hex = hex && std::isxdigit(static_cast<unsigned char>(c)) != 0;
  }
  // A hex digit carries 4 bits; any other printable character is counted as a base64url one, 6.
  const std::size_t bits = token.size() * (hex ? 4 : 6);
  if (bits < 128) {
    return "a token must carry at least 128 bits: 32 hex digits or 22 letters and digits (this "
           "one has " +
           std::to_string(bits) + "; `openssl rand -hex 16` makes one)";
  }
  return "";
}

std::string resolve_web_root(const ServeOptions& options) {
  if (!options.web_root.empty()) return options.web_root;
  if (const char* env = std::getenv("HUDDLE_WEB_ROOT"); env != nullptr && *env != '\0') {
    return env;
  }
  return HUDDLE_DEFAULT_WEB_ROOT;
}

struct Server::Impl {
  explicit Impl(const ServeOptions& options)
      : tokens(options.home_token, options.away_token),
        limits(options.max_per_address, options.max_viewers) {
    if (!(options.speed > 0 && options.speed <= kMaxSpeed)) {
      throw ServeError(
          2, "the speed must be a number > 0 and <= " + std::to_string(static_cast<int>(kMaxSpeed)),
          true);
    }
    if (!(options.idle_timeout_seconds > 0 && options.idle_timeout_seconds <= 86400)) {
      throw ServeError(2, "the idle timeout must be > 0 and at most a day", true);
    }
    if (!(options.rate >= kMinRate && options.rate <= kMaxRate)) {
      throw ServeError(2, "the state rate must be " + rate_bounds(), true);
    }
    for (const auto& [team, token] :
         {std::pair{"home", &options.home_token}, std::pair{"away", &options.away_token}}) {
      if (token->empty()) continue;
      if (std::string problem = token_problem(*token); !problem.empty()) {
        throw ServeError(2, std::string("the ") + team + " coach token: " + problem, true);
      }
    }
    if (options.home_token == options.away_token && !options.home_token.empty()) {
      throw ServeError(2, "the two teams' tokens must differ", true);
    }
    if (options.tls_cert.empty() != options.tls_key.empty()) {
      throw ServeError(2, "TLS needs both a certificate and its private key", true);
    }
    if (!options.tls_cert.empty()) tls = tls_context(options.tls_cert, options.tls_key);
    Playbook home = load_playbook(options.home, options.warnings);
    Playbook away = load_playbook(options.away, options.warnings);
    // The match is checked as `huddle run` checks it, before anything is written.
    sim::match::MatchConfig config = sim::match::match_config(options.match);
    config.teams[0].playbook = home.ir;
    config.teams[1].playbook = away.ir;
    if (const auto why = sim::match::unplayable(config)) throw ServeError(2, *why, true);

    std::error_code ec;
    web_root = fs::weakly_canonical(resolve_web_root(options), ec);
    if (ec || !fs::is_directory(web_root)) {
      throw ServeError(2, "the web root " + resolve_web_root(options) + " is not a folder", true);
    }
    if (!fs::is_regular_file(web_root / "index.html", ec)) {
      throw ServeError(2,
                       "the web root " + resolve_web_root(options) +
                           " has no index.html: it must be the viewer's folder (web/ of "
                           "the sources, share/huddle/web where huddle is installed)",
                       true);
    }
    log_dir = options.log_dir;
    fs::create_directories(log_dir, ec);
    if (ec)
      throw ServeError(2, "cannot create the log folder " + options.log_dir + ": " + ec.message());
    log = std::make_unique<LogFile>(new_log_path(log_dir, options.match.seed).string());
    if (!log->ok()) throw ServeError(2, "cannot write the log " + log->path());

    std::unique_ptr<sim::match::Match> match;
    try {
      match = std::make_unique<sim::match::Match>(std::move(config), log.get());
    } catch (const std::exception& e) {
      throw ServeError(2, std::string("the match cannot be played: ") + e.what());
    }
    board.set_playbook(0, std::move(home.source), home.ir->source);
    board.set_playbook(1, std::move(away.source), away.ir->source);
    RunnerOptions runner_options;
    runner_options.speed = options.speed;
    runner_options.rate = options.rate;
    runner_options.flush = [this] { log->flush(); };
    runner_options.warnings = options.warnings;
    runner = std::make_unique<MatchRunner>(std::move(match), hub, board, std::move(runner_options));
    std::vector<std::string> origins;
    for (const std::string& origin : options.allowed_origins)
      origins.push_back(normal_origin(origin));
    context = std::make_unique<Context>(Context{
        .hub = hub,
        .board = board,
        .runner = *runner,
        .tokens = tokens,
        .limits = limits,
        .web_root = web_root,
        .log_dir = log_dir,
        .allowed_origins = std::move(origins),
        .http_idle_timeout = std::chrono::milliseconds(
            static_cast<std::int64_t>(options.idle_timeout_seconds * 1000)),
        .tls = tls.get(),
        .logins = logins,
    });

    boost::system::error_code address_ec;
    const auto address = net::ip::make_address(options.bind, address_ec);
    if (address_ec) throw ServeError(2, "`" + options.bind + "` is not an IP address", true);
    // Four lanes a core. On loopback a send also runs the viewer's half of TCP, and a lane
    // that the kernel holds up there, or that the match's tick preempts, holds back only its
    // share of the sweep (docs/performance.md, "Lanes per core", has the figures).
    const int threads =
        options.io_threads > 0
            ? options.io_threads
            : std::clamp(4 * static_cast<int>(std::thread::hardware_concurrency()), 1, 16);
    std::vector<LanePost> posts;
    std::vector<net::io_context*> contexts;
    for (int i = 0; i < threads; ++i) {
      auto& lane = lanes.emplace_back(std::make_unique<Lane>());
      contexts.push_back(&lane->io);
      posts.emplace_back(
          [io = &lane->io](std::function<void()> task) { net::post(*io, std::move(task)); });
    }
    hub.set_lanes(std::move(posts));
    try {
      listener = std::make_shared<Listener>(
          std::move(contexts), net::ip::tcp::endpoint(address, options.port), *context);
    } catch (const boost::system::system_error& e) {
      throw ServeError(2, "cannot listen on " + options.bind + ":" + std::to_string(options.port) +
                              ": " + e.code().message());
    }
  }

  // One I/O thread and its context (hub.h): a concurrency hint of 1, as only that thread runs
  // it; the guard keeps it running while it has no socket yet.
  struct Lane {
    net::io_context io{1};
    net::executor_work_guard<net::io_context::executor_type> guard = net::make_work_guard(io);
  };

  Hub hub;
  Board board;
  CoachTokens tokens;
  ConnectionLimits limits;
  std::unique_ptr<net::ssl::context> tls;  // null: plain
  LoginGuard logins;
  fs::path web_root;
  fs::path log_dir;
  std::unique_ptr<LogFile> log;
  std::unique_ptr<MatchRunner> runner;
  std::unique_ptr<Context> context;
  std::vector<std::unique_ptr<Lane>> lanes;
  std::shared_ptr<Listener> listener;
  std::vector<std::thread> pool;
  bool started = false;
  bool stopped = false;
};

Server::Server(const ServeOptions& options) : impl_(std::make_unique<Impl>(options)) {}

Server::~Server() { stop(); }

void Server::start() {
  Impl& s = *impl_;
  if (s.started) return;
  s.started = true;
  s.runner->start();
  s.listener->run();
  for (auto& lane : s.lanes) s.pool.emplace_back([&io = lane->io] { run_lane(io); });
}

void Server::stop() {
  Impl& s = *impl_;
  if (s.stopped) return;
  s.stopped = true;
  // The match first: its end record is written and the log closed complete whatever the
  // sockets do next.
  s.runner->stop();
  s.log->flush();
  s.log->close();
  if (s.started) {
    s.listener->close();
    // A second for the close handshakes (1001), then every remaining socket is dropped, and a
    // moment for the sessions to notice.
    const auto wait_for_sessions = [&s](std::chrono::milliseconds limit) {
      const auto deadline = std::chrono::steady_clock::now() + limit;
      while (s.hub.size() > 0 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    };
    s.hub.shut_down_all();
    wait_for_sessions(std::chrono::milliseconds(1000));
    s.hub.drop_all();
    wait_for_sessions(std::chrono::milliseconds(500));
    for (auto& lane : s.lanes) lane->io.stop();
    for (std::thread& t : s.pool) t.join();
    s.pool.clear();
  }
}

std::uint16_t Server::port() const { return impl_->listener->port(); }
const std::string& Server::token(int team) const { return impl_->tokens.token(team); }
const std::string& Server::log_path() const { return impl_->log->path(); }
std::int64_t Server::ticks() const { return impl_->runner->ticks(); }
std::int64_t Server::frames() const { return impl_->runner->frames(); }
std::size_t Server::sessions() const { return impl_->hub.size(); }
std::uint64_t Server::replaced_states() const { return impl_->hub.replaced_states(); }

int serve(const ServeOptions& options) {
  // Signals are caught before any thread starts, so every thread inherits the handling.
  raise_descriptor_limit();
  net::io_context signals_io;
  net::signal_set signals(signals_io, SIGINT, SIGTERM, SIGHUP);
  const auto server = std::make_unique<Server>(options);  // throws ServeError: the caller reports
  std::printf("coach token home: %s\ncoach token away: %s\n", server->token(0).c_str(),
              server->token(1).c_str());
  server->start();
  std::printf("Huddle serving %s://%s:%u/\n", options.tls_cert.empty() ? "http" : "https",
              options.bind.c_str(), static_cast<unsigned>(server->port()));
  std::fflush(stdout);
  int caught = 0;
  signals.async_wait([&](const boost::system::error_code& ec, int signal) {
    if (!ec) caught = signal;
  });
  signals_io.run();
  std::printf("huddle serve: signal %d, stopping; the match log is %s\n", caught,
              server->log_path().c_str());
  server->stop();
  std::fflush(stdout);
  return 0;
}

}  // namespace huddle::server
