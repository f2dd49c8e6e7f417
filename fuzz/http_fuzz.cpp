// libFuzzer target: any bytes as what a client sends on a new HTTP connection, through Beast's
// request parser with the session's limits (http_session.h) and, when a request comes out, the
// server's routes (routes.h) against a server built as serve.cpp builds it: both playbooks of
// plays/, the source tree's web/, a log folder with one log, a Match that is never started, no
// socket. Every byte there comes from anyone who can reach the port, so nothing may crash,
// throw, leak or hang. Besides the sanitizers' findings, the checks below abort on what an
// attacker would gain: a file served from outside the web root and the log folder, a WebSocket
// upgrade for another site's page, a response without the security headers or with no status.
// Run it with `scripts/fuzz.sh http_fuzz`.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <cctype>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <variant>
#include <vector>

#include "compiler/compile.h"
#include "server/coach.h"
#include "server/connection_limits.h"
#include "server/context.h"
#include "server/http_session.h"
#include "server/hub.h"
#include "server/match_runner.h"
#include "server/routes.h"
#include "sim/match/match.h"

#ifndef HUDDLE_SOURCE_DIR
#error "HUDDLE_SOURCE_DIR must name the source tree (fuzz/CMakeLists.txt)"
#endif

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace fs = std::filesystem;
using namespace huddle;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "http_fuzz: invariant violated: %s\n", what);
  std::abort();
}

// The one origin --allow-origin adds in this server.
constexpr std::string_view kAllowedOrigin = "http://viewer.example:8080";

// A playbook of plays/ compiled as `huddle serve` compiles it, with its text.
struct Compiled {
  std::shared_ptr<const ir::Playbook> playbook;
  std::string text;
};
Compiled compile_play(const fs::path& path) {
  diag::SourceManager sources;
  compiler::FileCompileOutput compiled = compiler::compile_file(sources, path.string());
  if (compiled.read_error || !compiled.output.playbook) {
    std::fprintf(stderr, "http_fuzz: %s does not compile\n", path.c_str());
    std::exit(2);
  }
  return {std::make_shared<const ir::Playbook>(std::move(*compiled.output.playbook)),
          sources.file(compiled.file).text};
}

// The server's shared state as serve.cpp builds it, made once for the whole run.
struct Server {
  Server() {
    const fs::path source = HUDDLE_SOURCE_DIR;
    web_root = fs::canonical(source / "web");
    // A log folder of our own with one log in it, so that /api/logs/<name> serves a file.
    log_dir = fs::temp_directory_path() / ("huddle_http_fuzz." + std::to_string(::getpid()));
    fs::create_directories(log_dir);
    log_dir = fs::canonical(log_dir);
    std::ofstream(log_dir / "match-20260101-120000-seed1.jsonl") << "{\"record\":\"start\"}\n";

    const fs::path home = source / "plays/cmpack_legged.play";
    const fs::path away = source / "plays/clockwork_orange_2001.play";
    sim::match::MatchConfig config = sim::match::default_match_config("legged");
    Compiled home_play = compile_play(home);
    Compiled away_play = compile_play(away);
    config.teams[0].playbook = home_play.playbook;
    config.teams[1].playbook = away_play.playbook;
    board.set_playbook(0, std::move(home_play.text), home_play.playbook->source);
    board.set_playbook(1, std::move(away_play.text), away_play.playbook->source);
    runner = std::make_unique<server::MatchRunner>(
        std::make_unique<sim::match::Match>(std::move(config)), hub, board,
        server::RunnerOptions{});
    // Plain HTTP (no TLS context) and the default idle timeout, as `huddle serve` without flags.
    std::vector<std::string> origins = {std::string(kAllowedOrigin)};
    context = std::make_unique<server::Context>(server::Context{
        .hub = hub,
        .board = board,
        .runner = *runner,
        .tokens = tokens,
        .limits = limits,
        .web_root = web_root,
        .log_dir = log_dir,
        .allowed_origins = std::move(origins),
        .http_idle_timeout = std::chrono::seconds(30),
        .tls = nullptr,
        .logins = logins,
    });
  }
  ~Server() {
    std::error_code ignored;
    fs::remove_all(log_dir, ignored);
  }

  server::Hub hub;
  server::Board board;
  server::LoginGuard logins;
  server::CoachTokens tokens{"0123456789abcdef0123456789abcdef",
                             "fedcba9876543210fedcba9876543210"};
  server::ConnectionLimits limits{8, 64};
  fs::path web_root;
  fs::path log_dir;
  std::unique_ptr<server::MatchRunner> runner;
  std::unique_ptr<server::Context> context;
};

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view field(const server::HttpRequest& request, http::field name) {
  const auto value = request[name];
  return {value.data(), value.size()};
}

bool inside(const fs::path& root, const fs::path& path) {
  const auto mismatch = std::mismatch(root.begin(), root.end(), path.begin(), path.end());
  return mismatch.first == root.end();
}

// docs/protocol.md: a WebSocket only for an upgrade of /ws whose Origin is absent, the server's
// own (the Host it was reached as) or allowed.
void check_upgrade(const server::HttpRequest& request) {
  if (!beast::websocket::is_upgrade(request)) fail("an upgrade of a request that asks for none");
  const std::string origin = lower(field(request, http::field::origin));
  const std::string host = lower(field(request, http::field::host));
  if (origin.empty() || origin == kAllowedOrigin) return;
  if (!host.empty() && (origin == "http://" + host || origin == "https://" + host)) return;
  fail("a WebSocket for another site's page");
}

template <class Response>
void check_headers(const Response& response) {
  const unsigned status = response.result_int();
  if (status < 200 || status > 599) fail("a response without a final status");
  if (response["X-Content-Type-Options"] != "nosniff") fail("a response without nosniff");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Server server;

  http::request_parser<http::string_body> parser;
  parser.header_limit(server::kHeaderLimit);
  parser.body_limit(server::kBodyLimit);
  parser.eager(true);
  // As http::read would: feed what there is, then the end of the stream.
  beast::error_code ec;
  boost::asio::const_buffer input(data, size);
  while (!ec && !parser.is_done() && input.size() > 0) {
    const std::size_t used = parser.put(input, ec);
    if (ec == http::error::need_more) ec = {};
    if (used == 0) break;
    input += used;
  }
  if (!ec && !parser.is_done()) parser.put_eof(ec);
  if (ec || !parser.is_done()) return 0;  // the session answers 400, 413 or 431, or just closes

  const server::HttpRequest& request = parser.get();
  server::Routed routed = server::route(*server.context, request);
  if (std::holds_alternative<server::UpgradeToWebSocket>(routed)) {
    check_upgrade(request);
  } else if (auto* file = std::get_if<server::FileResponse>(&routed)) {
    check_headers(*file);
    // The file the response would send, by its open descriptor: under the web root or a log.
    const std::string fd_link =
        "/proc/self/fd/" + std::to_string(file->body().file().native_handle());
    std::error_code link_ec;
    const fs::path opened = fs::read_symlink(fd_link, link_ec);
    if (link_ec) fail("a file response without an open file");
    if (!inside(server.web_root, opened) && !inside(server.log_dir, opened)) {
      fail("a file served from outside the web root and the log folder");
    }
  } else {
    const auto& response = std::get<server::StringResponse>(routed);
    check_headers(response);
    // The bytes the session would write.
    std::ostringstream wire;
    wire << response;
    if (wire.str().empty()) fail("a response that serialises to nothing");
  }
  return 0;
}
