// The HTTP side of `huddle serve` against hostile and careless clients, as an attacker on the lab
// network would probe it: malformed and non-UTF-8 requests, oversized headers, other origins,
// one address taking every connection, descriptor exhaustion, slow downloads, signals. Each test
// runs the real server (in-process, or the real executable where the process itself is the
// point) and asserts what its users would notice: it keeps serving, says why it refuses, and
// leaves a complete log.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <boost/asio/read.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/ssl.hpp>
#include <cstdio>
#include <thread>

#include "tests/server/server_fixture.h"

namespace huddle::server {
namespace {

using namespace huddle::server::test_support;

// Whether `raw` holds a whole response: its headers and Content-Length bytes of body (none for
// HEAD).
bool complete(const std::string& raw, bool head) {
  const std::size_t end = raw.find("\r\n\r\n");
  if (end == std::string::npos) return false;
  const std::size_t length = raw.find("Content-Length: ");
  if (head || length == std::string::npos || length > end) return true;
  return raw.size() >= end + 4 + std::stoul(raw.substr(length + 16));
}

// Sends `bytes` as they are and reads what comes back until a whole response has come, the
// server closes, or `limit` passes.
std::string raw_exchange(std::uint16_t port, const std::string& bytes,
                         std::chrono::milliseconds limit = std::chrono::milliseconds(5000)) {
  net::io_context io;
  net::ip::tcp::socket socket(io);
  socket.connect({net::ip::make_address("127.0.0.1"), port});
  net::write(socket, net::buffer(bytes));
  std::string answer;
  std::array<char, 4096> chunk{};
  bool done = false;
  std::function<void()> read_more = [&] {
    socket.async_read_some(net::buffer(chunk), [&](beast::error_code ec, std::size_t n) {
      answer.append(chunk.data(), n);
      if (ec || complete(answer, bytes.starts_with("HEAD"))) {
        done = true;
        return;
      }
      read_more();
    });
  };
  read_more();
  const auto end = Clock::now() + limit;
  while (!done && Clock::now() < end) io.run_one_for(end - Clock::now());
  return answer;
}

unsigned status_of(const std::string& raw) {
  if (!raw.starts_with("HTTP/1.1 ") || raw.size() < 12) return 0;
  return static_cast<unsigned>(std::stoi(raw.substr(9, 3)));
}

std::string body_of(const std::string& raw) {
  const std::size_t at = raw.find("\r\n\r\n");
  return at == std::string::npos ? "" : raw.substr(at + 4);
}

std::string upgrade_request(const std::string& target, const std::string& extra_headers) {
  return "GET " + target +
         " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: Upgrade\r\nUpgrade: websocket\r\n"
         "Sec-WebSocket-Version: 13\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n" +
         extra_headers + "\r\n";
}

// A WebSocket handshake with `origin` (empty: none) and `host`; the HTTP status it got.
unsigned upgrade_status(std::uint16_t port, const std::string& origin,
                        const std::string& host = "") {
  const std::string h = host.empty() ? "127.0.0.1:" + std::to_string(port) : host;
  std::string request =
      "GET /ws HTTP/1.1\r\nHost: " + h +
      "\r\nConnection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n";
  if (!origin.empty()) request += "Origin: " + origin + "\r\n";
  request += "\r\n";
  return status_of(raw_exchange(port, request, std::chrono::milliseconds(10000)));
}

class HttpHardeningTest : public ServerTest {};

TEST_F(HttpHardeningTest, PathsThatAreNotUtf8GetAnAnswerAndTheServerCarriesOn) {
  start();
  Client viewer(port());
  viewer.next_of("state");
  const std::vector<std::pair<std::string, unsigned>> probes = {
      {"GET /%ff HTTP/1.1\r\nHost: x\r\n\r\n", 404},
      {"GET /caf%E9.html HTTP/1.1\r\nHost: x\r\n\r\n", 404},
      {"GET /api/%ff HTTP/1.1\r\nHost: x\r\n\r\n", 404},
      {"GET /api/logs/%ff.jsonl HTTP/1.1\r\nHost: x\r\n\r\n", 404},
      {"POST /%ff HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n", 404},
      {upgrade_request("/ws%ff", ""), 404},
  };
  for (const auto& [request, expected] : probes) {
    const std::string answer = raw_exchange(port(), request, std::chrono::milliseconds(10000));
    EXPECT_EQ(status_of(answer), expected) << request;
    const json body = json::parse(body_of(answer), nullptr, false);
    ASSERT_TRUE(body.is_object()) << body_of(answer);
    EXPECT_TRUE(body["error"].is_string());
  }
  // A raw 0xff byte in the target names no file.
  EXPECT_EQ(status_of(raw_exchange(port(), "GET /\xff HTTP/1.1\r\nHost: x\r\n\r\n",
                                   std::chrono::milliseconds(10000))),
            404u);
  // The viewer connected before the probes still gets state frames, and new clients are served.
  EXPECT_EQ(viewer.next_of("state")["type"], "state");
  EXPECT_EQ(http_get(port(), "/").status, 200u);
}

TEST_F(HttpHardeningTest, EveryAnswerCarriesTheSecurityHeadersAndTheApiIsNeverStored) {
  start();
  for (const std::string target : {"/", "/api/match", "/no-such-file"}) {
    const std::string answer =
        raw_exchange(port(), "GET " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_NE(answer.find("X-Content-Type-Options: nosniff\r\n"), std::string::npos) << target;
    EXPECT_NE(answer.find("X-Frame-Options: DENY\r\n"), std::string::npos) << target;
    EXPECT_NE(answer.find("Content-Security-Policy: default-src 'self';"), std::string::npos);
    EXPECT_NE(answer.find("frame-ancestors 'none'"), std::string::npos) << target;
  }
  const std::string api =
      raw_exchange(port(), "GET /api/match HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_NE(api.find("Cache-Control: no-store\r\n"), std::string::npos);
}

TEST_F(HttpHardeningTest, HeadGivesGetsHeadersWithoutABody) {
  start();
  for (const std::string target : {"/", "/api/match", "/api/logs"}) {
    const std::string get =
        raw_exchange(port(), "GET " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    const std::string head = raw_exchange(
        port(), "HEAD " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(status_of(head), 200u) << target;
    EXPECT_EQ(body_of(head), "") << target;
    EXPECT_FALSE(body_of(get).empty()) << target;
    EXPECT_NE(head.find("Content-Length: "), std::string::npos) << target;
  }
}

TEST_F(HttpHardeningTest, OversizedHeadersGet431AndTheServerCarriesOn) {
  start();
  const std::string answer = raw_exchange(
      port(), "GET / HTTP/1.1\r\nHost: x\r\nX-Padding: " + std::string(9000, 'a') + "\r\n\r\n");
  EXPECT_EQ(status_of(answer), 431u);
  EXPECT_NE(body_of(answer).find("8192 bytes"), std::string::npos) << body_of(answer);
  EXPECT_EQ(http_get(port(), "/").status, 200u);
}

TEST_F(HttpHardeningTest, OnlyTheServersOwnPagesAndAllowedOriginsOpenTheWebSocket) {
  start([](ServeOptions& o) { o.allowed_origins = {"https://Lab.Example:8443/"}; });
  const std::string own = "http://127.0.0.1:" + std::to_string(port());
  EXPECT_EQ(upgrade_status(port(), ""), 101u);  // not a browser: no Origin
  EXPECT_EQ(upgrade_status(port(), own), 101u);
  EXPECT_EQ(upgrade_status(port(), "https://lab.example:8443"), 101u);
  EXPECT_EQ(upgrade_status(port(), "http://evil.example"), 403u);
  EXPECT_EQ(upgrade_status(port(), "null"), 403u);
  EXPECT_EQ(upgrade_status(port(), "http://127.0.0.1:1"), 403u);  // another port, another site
  const std::string refused =
      raw_exchange(port(), upgrade_request("/ws", "Origin: http://evil.example\r\n"),
                   std::chrono::milliseconds(10000));
  EXPECT_NE(body_of(refused).find("--allow-origin http://evil.example"), std::string::npos)
      << body_of(refused);
}

TEST_F(HttpHardeningTest, OneAddressGetsAtMostItsConnectionsAndThenA503) {
  start([](ServeOptions& o) { o.max_per_address = 3; });
  std::vector<std::unique_ptr<Client>> viewers;
  for (int i = 0; i < 3; ++i) viewers.push_back(std::make_unique<Client>(port()));
  for (auto& v : viewers) v->next_of("hello");
  const std::string refused =
      raw_exchange(port(), "GET / HTTP/1.1\r\nHost: x\r\n\r\n", std::chrono::milliseconds(10000));
  EXPECT_EQ(status_of(refused), 503u) << refused;
  EXPECT_NE(body_of(refused).find("too many connections from your address (at most 3)"),
            std::string::npos)
      << body_of(refused);
  // A place freed is a place for the next connection.
  // (The server notices a close a moment later: a few tries.)
  viewers.pop_back();
  unsigned status = 0;
  for (int attempt = 0; attempt < 200 && status != 200; ++attempt) {
    status = http_get(port(), "/").status;
    if (status != 200) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(status, 200u);
}

TEST_F(HttpHardeningTest, TheViewerCapAnswers503WithTheReason) {
  start([](ServeOptions& o) { o.max_viewers = 2; });
  Client a(port());
  Client b(port());
  a.next_of("hello");
  b.next_of("hello");
  const std::string refused =
      raw_exchange(port(), upgrade_request("/ws", ""), std::chrono::milliseconds(10000));
  EXPECT_EQ(status_of(refused), 503u);
  EXPECT_NE(body_of(refused).find("most viewers (2)"), std::string::npos) << body_of(refused);
  EXPECT_EQ(http_get(port(), "/api/match").status, 200u);  // pages still load
}

TEST_F(HttpHardeningTest, LogsAreServedButNoSymbolicLinkOutOfTheLogFolder) {
  start();
  fs::create_symlink(dir_ / "secret.txt", dir_ / "logs" / "match-evil.jsonl");
  EXPECT_EQ(http_get(port(), "/api/logs/match-evil.jsonl").status, 404u);
  const json logs = json::parse(http_get(port(), "/api/logs").body);
  ASSERT_EQ(logs["logs"].size(), 1u) << logs.dump();  // the match's own log only
  EXPECT_NE(logs["logs"][0]["name"], "match-evil.jsonl");
}

TEST_F(HttpHardeningTest, ADownloadThatKeepsMovingOutlastsTheIdleTimeout) {
  // A 24 MB "log" read at a trickle for longer than the (shortened) idle timeout.
  start([](ServeOptions& o) { o.idle_timeout_seconds = 1; });
  {
    std::ofstream big(dir_ / "logs" / "match-big.jsonl", std::ios::binary);
    const std::string line = std::string(1023, 'x') + "\n";
    for (int i = 0; i < 24 * 1024; ++i) big << line;
  }
  net::io_context io;
  net::ip::tcp::socket socket(io);
  socket.open(net::ip::tcp::v4());
  socket.set_option(net::socket_base::receive_buffer_size(64 * 1024));
  socket.connect({net::ip::make_address("127.0.0.1"), port()});
  const std::string request = "GET /api/logs/match-big.jsonl HTTP/1.1\r\nHost: x\r\n\r\n";
  net::write(socket, net::buffer(request));
  std::size_t received = 0;
  std::array<char, 64 * 1024> chunk{};
  const auto start_time = Clock::now();
  // 3 s of slow reading (three idle timeouts, about 1 MB/s), then as fast as it comes.
  while (Clock::now() - start_time < std::chrono::seconds(3)) {
    beast::error_code ec;
    received += socket.read_some(net::buffer(chunk), ec);
    ASSERT_FALSE(ec) << "cut after " << received << " bytes: " << ec.message();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (;;) {
    beast::error_code ec;
    received += socket.read_some(net::buffer(chunk), ec);
    ASSERT_FALSE(ec) << "cut after " << received << " bytes: " << ec.message();
    if (received >= 24u * 1024 * 1024) break;
  }
  EXPECT_GE(received, 24u * 1024 * 1024);
}

TEST_F(HttpHardeningTest, AConnectionThatSendsNothingIsClosedAfterTheIdleTimeout) {
  start([](ServeOptions& o) { o.idle_timeout_seconds = 0.5; });
  net::io_context io;
  net::ip::tcp::socket socket(io);
  socket.connect({net::ip::make_address("127.0.0.1"), port()});
  std::array<char, 16> chunk{};
  beast::error_code ec;
  socket.read_some(net::buffer(chunk), ec);  // blocks until the server closes
  EXPECT_EQ(ec, net::error::eof);
}

// --- TLS -----------------------------------------------------------------------------------------

// A self-signed certificate for 127.0.0.1 and its key, made with openssl in `dir`.
std::pair<fs::path, fs::path> make_certificate(const fs::path& dir) {
  const fs::path cert = dir / "cert.pem";
  const fs::path key = dir / "key.pem";
  const std::string command =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=127.0.0.1 "
      "-addext subjectAltName=IP:127.0.0.1 -keyout " +
      key.string() + " -out " + cert.string() + " >/dev/null 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return {cert, key};
}

TEST_F(HttpHardeningTest, WithACertificateTheViewerAndItsWebSocketAreServedOverTls) {
  const auto [cert, key] = make_certificate(dir_);
  start([&](ServeOptions& o) {
    o.tls_cert = cert.string();
    o.tls_key = key.string();
  });
  net::io_context io;
  net::ssl::context client(net::ssl::context::tls_client);
  client.load_verify_file(cert.string());
  client.set_verify_mode(net::ssl::verify_peer);

  // https://: the page, verified against the server's certificate.
  beast::ssl_stream<beast::tcp_stream> https(io, client);
  beast::get_lowest_layer(https).connect({net::ip::make_address("127.0.0.1"), port()});
  https.handshake(net::ssl::stream_base::client);
  http::request<http::string_body> request{http::verb::get, "/", 11};
  request.set(http::field::host, "127.0.0.1");
  http::write(https, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> page;
  http::read(https, buffer, page);
  EXPECT_EQ(page.result_int(), 200u);
  EXPECT_NE(page.body().find("<title>Huddle</title>"), std::string::npos);

  // wss://: hello and state frames, as over plain TCP.
  websocket::stream<beast::ssl_stream<beast::tcp_stream>> wss(io, client);
  beast::get_lowest_layer(wss).connect({net::ip::make_address("127.0.0.1"), port()});
  wss.next_layer().handshake(net::ssl::stream_base::client);
  wss.handshake("127.0.0.1:" + std::to_string(port()), "/ws");
  beast::flat_buffer frame;
  wss.read(frame);
  EXPECT_EQ(json::parse(beast::buffers_to_string(frame.data()))["type"], "hello");
  // Two state frames among the next messages (events and `allowed` may come between them).
  int states = 0;
  for (int i = 0; i < 200 && states < 2; ++i) {
    frame.clear();
    wss.read(frame);
    if (json::parse(beast::buffers_to_string(frame.data()))["type"] == "state") ++states;
  }
  EXPECT_EQ(states, 2);
  wss.close(websocket::close_code::normal);

  // Plain HTTP to the TLS port gets no page.
  const std::string plain =
      raw_exchange(port(), "GET / HTTP/1.1\r\nHost: x\r\n\r\n", std::chrono::milliseconds(3000));
  EXPECT_EQ(plain.find("<title>"), std::string::npos);
}

TEST_F(HttpHardeningTest, AMissingOrBadCertificateStopsTheStartWithTheReason) {
  const auto [cert, key] = make_certificate(dir_);
  ServeOptions options = test_options(dir_);
  options.tls_cert = (dir_ / "no-such.pem").string();
  options.tls_key = key.string();
  try {
    Server server(options);
    ADD_FAILURE() << "a missing certificate was taken";
  } catch (const ServeError& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find("no-such.pem"), std::string::npos) << e.what();
  }
  options.tls_cert = cert.string();
  options.tls_key = cert.string();  // a certificate is no private key
  EXPECT_THROW(Server server(options), ServeError);
}

// --- the real executable ------------------------------------------------------------------------

// `huddle serve` as a child process on a port of its choosing, read from its first lines.
class ServeProcess {
 public:
  ServeProcess(const fs::path& dir, std::vector<std::string> args, rlim_t descriptors = 0)
      : dir_(dir) {
    const fs::path out = dir / "serve.out";
    const fs::path err = dir / "serve.err";
    fs::remove(out);  // so that the port read below is this server's
    fs::remove(err);
    std::vector<std::string> argv = {std::string(HUDDLE_BINARY_DIR) + "/huddle",
                                     "serve",
                                     "--port",
                                     "0",
                                     "--log-dir",
                                     (dir / "logs").string(),
                                     "--web-root",
                                     (dir / "web").string()};
    argv.insert(argv.end(), args.begin(), args.end());
    pid_ = fork();
    if (pid_ == 0) {
      if (descriptors > 0) {
        const rlimit limit{descriptors, descriptors};
        setrlimit(RLIMIT_NOFILE, &limit);
      }
      const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(o, 1);
      dup2(e, 2);
      std::vector<char*> c_args;
      for (std::string& a : argv) c_args.push_back(a.data());
      c_args.push_back(nullptr);
      execv(c_args[0], c_args.data());
      _exit(127);
    }
    const auto end = Clock::now() + std::chrono::seconds(30);
    while (Clock::now() < end && port_ == 0 && alive()) {
      const std::string text = read_text(out);
      const std::size_t at = text.find("serving http://127.0.0.1:");
      if (at != std::string::npos) {
        port_ = static_cast<std::uint16_t>(std::stoi(text.substr(at + 25)));
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
  }
  ~ServeProcess() {
    if (pid_ > 0 && alive()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  std::uint16_t port() const { return port_; }
  pid_t pid() const { return pid_; }
  bool alive() {
    if (exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
      return false;
    }
    return true;
  }
  // Signals the server and waits (at most 20 s) for its exit; its wait status.
  int stop(int signal) {
    kill(pid_, signal);
    const auto end = Clock::now() + std::chrono::seconds(20);
    while (alive() && Clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return status_;
  }
  // CPU seconds the server has used (user + system).
  double cpu_seconds() const {
    std::ifstream stat("/proc/" + std::to_string(pid_) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    std::istringstream fields(text.substr(text.rfind(')') + 2));
    std::string field;
    double ticks = 0;
    for (int i = 3; i <= 15 && fields >> field; ++i) {
      if (i == 14 || i == 15) ticks += std::stod(field);
    }
    return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  std::string err() const { return read_text(dir_ / "serve.err"); }

 private:
  fs::path dir_;
  pid_t pid_ = -1;
  std::uint16_t port_ = 0;
  bool exited_ = false;
  int status_ = -1;
};

// The last line of the newest log in `dir`.
std::string last_log_line(const fs::path& dir) {
  std::string last;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::istringstream lines(read_text(entry.path()));
    for (std::string line; std::getline(lines, line);) {
      if (!line.empty()) last = line;
    }
  }
  return last;
}

TEST_F(HttpHardeningTest, EachStopSignalLeavesTheLogComplete) {
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    fs::remove_all(dir_ / "logs");
    ServeProcess serve(dir_, {"--speed", "4"});
    ASSERT_NE(serve.port(), 0) << serve.err();
    EXPECT_EQ(status_of(raw_exchange(serve.port(), "GET /%ff HTTP/1.1\r\nHost: x\r\n\r\n",
                                     std::chrono::milliseconds(10000))),
              404u);
    const int status = serve.stop(signal);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "signal " << signal;
    const json end = json::parse(last_log_line(dir_ / "logs"), nullptr, false);
    EXPECT_EQ(end["type"], "end") << "signal " << signal;
  }
}

TEST_F(HttpHardeningTest, OutOfDescriptorsTheServerPausesInsteadOfSpinningAndRecovers) {
  // 64 descriptors, soft and hard, so that raising the soft limit cannot help; no per-address
  // cap, so that one client can take them all.
  ServeProcess serve(dir_, {"--max-per-address", "0"}, 64);
  ASSERT_NE(serve.port(), 0) << serve.err();
  net::io_context io;
  std::vector<std::unique_ptr<net::ip::tcp::socket>> hogs;
  for (int i = 0; i < 100; ++i) {
    auto socket = std::make_unique<net::ip::tcp::socket>(io);
    beast::error_code ec;
    socket->connect({net::ip::make_address("127.0.0.1"), serve.port()}, ec);
    if (!ec) hogs.push_back(std::move(socket));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double cpu_before = serve.cpu_seconds();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double cpu = serve.cpu_seconds() - cpu_before;
  // Spinning on EMFILE burned both seconds; paused, the server only plays its match.
  EXPECT_LT(cpu, 1.0) << "CPU seconds in 2 s while out of descriptors";
  const std::string err = serve.err();
  std::size_t pauses = 0;
  for (std::size_t at = err.find("pausing new connections"); at != std::string::npos;
       at = err.find("pausing new connections", at + 1)) {
    ++pauses;
  }
  // Once an episode: a descriptor freed for a moment may end one and start another, but the log
  // stays a few lines, where the spinning server wrote thousands a second.
  EXPECT_GE(pauses, 1u);
  EXPECT_LE(pauses, 5u) << err.substr(0, 2000);
  hogs.clear();
  // Descriptors free again: a new client is served.
  unsigned status = 0;
  for (int attempt = 0; attempt < 40 && status != 200; ++attempt) {
    try {
      status = http_get(serve.port(), "/").status;
    } catch (const std::exception&) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  EXPECT_EQ(status, 200u);
  EXPECT_TRUE(serve.alive());
}

}  // namespace
}  // namespace huddle::server
