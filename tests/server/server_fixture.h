// The server's test fixture, shared by its test files: a real server on an ephemeral loopback
// port, in-process, and real WebSocket and HTTP clients (Beast). Header-only, so each test file
// compiles its own copy; keep the number of files that include it small (Beast is heavy).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/serve.h"

namespace huddle::server::test_support {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
namespace websocket = beast::websocket;
namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

inline constexpr const char* kHomeToken = "home-secret-0123456789";
inline constexpr const char* kAwayToken = "away-secret-9876543210";

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A folder of its own per test: a small web root (with a secret file beside it, outside the
// root) and the log folder.
inline fs::path test_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::path(HUDDLE_BINARY_DIR) / "server-test" / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir / "web" / "js");
  std::ofstream(dir / "web" / "index.html") << "<!doctype html><title>Huddle</title>\n";
  std::ofstream(dir / "web" / "js" / "app.js") << "console.log('huddle');\n";
  std::ofstream(dir / "secret.txt") << "outside the web root\n";
  return dir;
}

inline ServeOptions test_options(const fs::path& dir) {
  ServeOptions o;
  o.home = std::string(HUDDLE_SOURCE_DIR) + "/plays/cmpack_legged.play";
  o.away = std::string(HUDDLE_SOURCE_DIR) + "/plays/clockwork_orange_2001.play";
  o.port = 0;
  o.bind = "127.0.0.1";
  o.log_dir = (dir / "logs").string();
  o.web_root = (dir / "web").string();
  o.home_token = kHomeToken;
  o.away_token = kAwayToken;
  o.io_threads = 2;
  return o;
}

// A WebSocket client whose reads time out (an async read run for at most 10 s), so a missing
// message fails the test instead of hanging it.
class Client {
 public:
  explicit Client(std::uint16_t port, int receive_buffer = 0) : ws_(io_) {
    net::ip::tcp::socket& socket = ws_.next_layer();
    socket.open(net::ip::tcp::v4());
    if (receive_buffer > 0) {
      socket.set_option(net::socket_base::receive_buffer_size(receive_buffer));
    }
    socket.connect({net::ip::make_address("127.0.0.1"), port});
    ws_.handshake("127.0.0.1:" + std::to_string(port), "/ws");
  }

  json next() {
    beast::flat_buffer buffer;
    const beast::error_code ec = read(buffer);
    if (ec) throw std::runtime_error("read: " + ec.message());
    last_text_ = beast::buffers_to_string(buffer.data());
    return json::parse(last_text_);
  }
  // Reads until the server closes the connection; the error of the last read, or
  // beast::error::timeout when the connection is still open after `limit` (state frames never
  // stop coming, so a server that does not close would keep this reading for ever).
  beast::error_code read_until_closed(std::chrono::seconds limit = std::chrono::seconds(20)) {
    const auto end = Clock::now() + limit;
    while (Clock::now() < end) {
      beast::flat_buffer buffer;
      if (const beast::error_code ec = read(buffer)) return ec;
    }
    return beast::error::timeout;
  }
  // Reads until a message satisfies `match` (skipping state frames, events…).
  json next_where(const std::function<bool(const json&)>& match,
                  std::chrono::seconds limit = std::chrono::seconds(10)) {
    const auto end = Clock::now() + limit;
    while (Clock::now() < end) {
      json message = next();
      if (match(message)) return message;
    }
    ADD_FAILURE() << "no matching message within " << limit.count() << " s";
    return json{{"type", "none"}, {"code", "none"}, {"message", ""}};
  }
  json next_of(const std::string& type) {
    return next_where([&](const json& m) { return m["type"] == type; });
  }
  // The answer to a command: the next ack, error or upload_result.
  json answer() {
    return next_where([](const json& m) {
      return m["type"] == "ack" || m["type"] == "error" || m["type"] == "upload_result";
    });
  }
  void send(const json& message) { send_text(message.dump()); }
  void send_text(const std::string& text) {
    ws_.text(true);
    ws_.write(net::buffer(text));
  }
  // `text` in one frame, however long (the client otherwise splits a long message in fragments).
  void send_frame(const std::string& text) {
    ws_.auto_fragment(false);
    send_text(text);
    ws_.auto_fragment(true);
  }
  void send_binary(const std::string& bytes) {
    ws_.binary(true);
    ws_.write(net::buffer(bytes));
  }
  json command(const json& message) {
    send(message);
    return answer();
  }
  // Signs in as a coach; the hello that answers it.
  json auth(const std::string& token) {
    send({{"type", "auth"}, {"token", token}});
    const json hello = next_where([](const json& m) {
      return (m["type"] == "hello" && m["role"] == "coach") || m["type"] == "error";
    });
    EXPECT_EQ(hello["type"], "hello") << hello.dump();
    return hello;
  }
  // Reads state frames until one satisfies `match`.
  json state_where(const std::function<bool(const json&)>& match) {
    return next_where([&](const json& m) { return m["type"] == "state" && match(m); },
                      std::chrono::seconds(20));
  }
  const std::string& last_text() const { return last_text_; }
  websocket::close_reason reason() const { return ws_.reason(); }
  websocket::stream<net::ip::tcp::socket>& stream() { return ws_; }

 private:
  beast::error_code read(beast::flat_buffer& buffer) {
    beast::error_code result;
    bool done = false;
    ws_.async_read(buffer, [&](beast::error_code ec, std::size_t) {
      result = ec;
      done = true;
    });
    io_.restart();
    io_.run_for(std::chrono::seconds(10));
    if (!done) {
      beast::error_code ignored;
      ws_.next_layer().cancel(ignored);
      io_.restart();
      io_.run();
      throw std::runtime_error("no message within 10 s");
    }
    return result;
  }

  net::io_context io_;
  websocket::stream<net::ip::tcp::socket> ws_;
  std::string last_text_;
};

// Polls `done` until it holds; false when `limit` passed first (a limit that only ends a hung
// test, never a bound on how fast the server is).
inline bool eventually(const std::function<bool()>& done,
                       std::chrono::seconds limit = std::chrono::seconds(30)) {
  const auto end = Clock::now() + limit;
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// Every record of the match log at `path`, one JSON object a line.
inline std::vector<json> log_records(const std::string& path) {
  std::vector<json> records;
  std::istringstream lines(read_text(path));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) records.push_back(json::parse(line));
  }
  return records;
}

// The `coach` events of `records` (the log's, or the events messages' elements).
inline std::vector<json> coach_events(const std::vector<json>& records) {
  std::vector<json> calls;
  for (const json& r : records) {
    if (r.value("event", "") == "coach") calls.push_back(r);
  }
  return calls;
}

// A match that is over within a few seconds of wall time: two halves of 2 s with no break,
// at 20 times real time.
inline void finish_quickly(ServeOptions& o) {
  o.speed = 20;
  o.match.half_seconds = 2;
  o.match.halftime_seconds = 0;
}

inline bool full_time(const json& state) { return state["phase"] == "full_time"; }

struct HttpAnswer {
  unsigned status = 0;
  std::string content_type;
  std::string body;
};

inline HttpAnswer http_request(std::uint16_t port, http::verb method, const std::string& target) {
  net::io_context io;
  beast::tcp_stream stream(io);
  stream.connect({net::ip::make_address("127.0.0.1"), port});
  http::request<http::string_body> request{method, target, 11};
  request.set(http::field::host, "127.0.0.1");
  request.prepare_payload();
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(stream, buffer, response);
  beast::error_code ignored;
  stream.socket().shutdown(net::ip::tcp::socket::shutdown_both, ignored);
  return {response.result_int(), std::string(response[http::field::content_type]), response.body()};
}

inline HttpAnswer http_get(std::uint16_t port, const std::string& target) {
  return http_request(port, http::verb::get, target);
}

class ServerTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test_folder(); }
  void start(const std::function<void(ServeOptions&)>& adjust = {}) {
    ServeOptions options = test_options(dir_);
    if (adjust) adjust(options);
    server_ = std::make_unique<Server>(options);
    server_->start();
  }
  std::uint16_t port() const { return server_->port(); }

  // A coach of `team` that has called its timeout (after the answer, in the timeout).
  std::unique_ptr<Client> coach_in_timeout(int team) {
    auto coach = std::make_unique<Client>(port());
    coach->auth(team == 0 ? kHomeToken : kAwayToken);
    const json ack = coach->command({{"type", "timeout"}, {"id", 1}});
    EXPECT_EQ(ack["type"], "ack") << ack.dump();
    return coach;
  }

  fs::path dir_;
  std::unique_ptr<Server> server_;
};

inline std::string playbook_text(const char* name) {
  return read_text(fs::path(HUDDLE_SOURCE_DIR) / "plays" / name);
}

// The home playbook with every play renamed (Balanced -> BalancedTwo, …): any play the home team
// runs after it is installed must come from it.
inline std::string home_playbook_with_plays_renamed() {
  std::string source = playbook_text("cmpack_legged.play");
  for (const char* play :
       {"Balanced", "Pressure", "StrongDefense", "ShortHanded", "AllOutAttack"}) {
    source = std::regex_replace(source, std::regex(std::string("\\b") + play + "\\b"),
                                std::string(play) + "Two");
  }
  return source;
}

// The home playbook with one error, `Goalie` for `Goalkeeper` on its four-robot ROLES line, and
// the number of that line.
inline std::pair<std::string, int> home_playbook_with_an_error() {
  std::string source = playbook_text("cmpack_legged.play");
  const std::string line = "ROLES 4 Goalkeeper Defender Midfielder Striker";
  const std::size_t at = source.find(line);
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return {source, 0};
  const int line_number =
      1 + static_cast<int>(
              std::count(source.begin(), source.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  source.replace(at, line.size(), "ROLES 4 Goalie Defender Midfielder Striker");
  return {source, line_number};
}

// Whether `diagnostics` (the document of `huddle check --format=json`) has an error at `line`.
inline bool has_error_at_line(const json& diagnostics, int line) {
  for (const json& d : diagnostics["diagnostics"]) {
    if (d["level"] == "error" && !d["spans"].empty() && d["spans"][0]["line_start"] == line) {
      return true;
    }
  }
  return false;
}

// The region the match object gives `role` of `team`: {x0, y0, x1, y1}, or null.
inline json region_of(const json& match, int team, const std::string& role) {
  const json& t = match["teams"][static_cast<std::size_t>(team)];
  for (std::size_t i = 0; i < t["roles"].size(); ++i) {
    if (t["roles"][i] == role) return t["regions"][i];
  }
  return nullptr;
}

inline json region(double x0, double y0, double x1, double y1) {
  return {{"x0", x0}, {"y0", y0}, {"x1", x1}, {"y1", y1}};
}

}  // namespace huddle::server::test_support
