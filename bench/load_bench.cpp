// How many viewers one `huddle serve` holds: N WebSocket viewers on loopback against a server
// started in-process, at 30 state frames per second, N = 50, 200, 1000 (or the counts given as
// arguments). Per run it prints the frames per second each viewer received, the delay of a
// state frame from its serialisation (the frame's `sent_at`, the server's wall clock) to its
// arrival at a viewer (p50, p99, max), the process's resident memory (server and clients: an
// upper bound on the server's), and the match's tick rate while loaded (100 ticks/s undisturbed).
// Target: 1000 viewers at 30 Hz with p99 under 10 ms, under 256 MB, the tick rate undisturbed.
//
//   cmake --preset release && cmake --build --preset release --target load_bench
//   build/release/bench/load_bench [N…]          (from the repository root)
//
// The file-descriptor limit is raised to its hard maximum (setrlimit): each viewer costs two
// descriptors here, its client socket and the server's.
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <boost/asio/connect.hpp>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "server/serve.h"

namespace {

namespace beast = boost::beast;
namespace net = boost::asio;
namespace websocket = beast::websocket;
using Clock = std::chrono::steady_clock;

double unix_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

long resident_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

// Whether the viewers are inside the measured window.
struct Measure {
  std::atomic<bool> recording{false};
};

class Viewer : public std::enable_shared_from_this<Viewer> {
 public:
  Viewer(net::io_context& io, Measure& measure) : ws_(net::make_strand(io)), measure_(measure) {}

  void start(const net::ip::tcp::endpoint& endpoint) {
    beast::get_lowest_layer(ws_).async_connect(
        endpoint, [self = shared_from_this()](beast::error_code ec) {
          if (ec) return self->failed("connect", ec);
          self->ws_.async_handshake("127.0.0.1", "/ws", [self](beast::error_code hec) {
            if (hec) return self->failed("handshake", hec);
            self->connected = true;
            self->read();
          });
        });
  }
  void close() {
    net::post(ws_.get_executor(), [self = shared_from_this()] {
      beast::error_code ignored;
      beast::get_lowest_layer(self->ws_).socket().close(ignored);
    });
  }

  std::atomic<bool> connected{false};
  std::atomic<long> frames{0};
  std::vector<double> delays;  // this viewer's, merged at the end (its strand only)

 private:
  void failed(const char* what, beast::error_code ec) {
    if (ec != net::error::operation_aborted) {
      std::fprintf(stderr, "viewer %s: %s\n", what, ec.message().c_str());
    }
  }
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return;
      self->on_message();
      self->read();
    });
  }
  void on_message() {
    const double now = unix_seconds();
    const auto data = buffer_.cdata();
    const std::string_view text(static_cast<const char*>(data.data()), data.size());
    if (measure_.recording.load(std::memory_order_relaxed)) {
      const auto at = text.find(R"("sent_at":)");
      if (at != std::string_view::npos && text.find(R"("type":"state")") != std::string_view::npos) {
        const double sent = std::strtod(text.data() + at + 10, nullptr);
        delays.push_back((now - sent) * 1000.0);
        frames.fetch_add(1, std::memory_order_relaxed);
      }
    }
    buffer_.consume(buffer_.size());
  }

  websocket::stream<beast::tcp_stream> ws_;
  beast::flat_buffer buffer_;
  Measure& measure_;
};

double percentile(std::vector<double>& values, double p) {
  if (values.empty()) return 0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

void raise_fd_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    setrlimit(RLIMIT_NOFILE, &limit);
  }
  getrlimit(RLIMIT_NOFILE, &limit);
  std::printf("file descriptors: limit %llu\n", static_cast<unsigned long long>(limit.rlim_cur));
}

void run(int viewers, double window_seconds) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "huddle-load-bench";
  fs::create_directories(dir / "web");
  huddle::server::ServeOptions options;
  options.home = std::string(HUDDLE_SOURCE_DIR) + "/plays/cmpack_legged.play";
  options.away = std::string(HUDDLE_SOURCE_DIR) + "/plays/clockwork_orange_2001.play";
  options.port = 0;
  options.rate = 30;
  options.log_dir = (dir / "logs").string();
  options.web_root = (dir / "web").string();
  const long rss_idle_before = resident_kib();
  huddle::server::Server server(options);
  server.start();

  // Undisturbed tick rate first: the server alone for a second.
  auto t0 = Clock::now();
  std::int64_t k0 = server.ticks();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double idle_tick_rate = static_cast<double>(server.ticks() - k0) /
                                std::chrono::duration<double>(Clock::now() - t0).count();

  Measure measure;
  net::io_context io;
  auto guard = net::make_work_guard(io);
  std::thread client_thread([&] { io.run(); });
  const net::ip::tcp::endpoint endpoint(net::ip::make_address("127.0.0.1"), server.port());
  std::vector<std::shared_ptr<Viewer>> list;
  for (int i = 0; i < viewers; ++i) {
    list.push_back(std::make_shared<Viewer>(io, measure));
    list.back()->start(endpoint);
    if (i % 50 == 49) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (Clock::now() < deadline &&
         std::count_if(list.begin(), list.end(), [](const auto& v) { return v->connected.load(); }) <
             viewers) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const long connected =
      std::count_if(list.begin(), list.end(), [](const auto& v) { return v->connected.load(); });
  std::this_thread::sleep_for(std::chrono::seconds(1));  // warm up

  measure.recording = true;
  t0 = Clock::now();
  k0 = server.ticks();
  std::this_thread::sleep_for(std::chrono::duration<double>(window_seconds));
  measure.recording = false;
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  const double tick_rate = static_cast<double>(server.ticks() - k0) / elapsed;
  const long rss = resident_kib();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));

  for (auto& v : list) v->close();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  guard.reset();
  io.stop();
  client_thread.join();

  std::vector<double> fps;
  std::vector<double> delays;
  for (auto& v : list) {
    fps.push_back(static_cast<double>(v->frames.load()) / elapsed);
    delays.insert(delays.end(), v->delays.begin(), v->delays.end());
  }
  std::sort(fps.begin(), fps.end());
  const double p50 = percentile(delays, 0.50);
  const double p99 = percentile(delays, 0.99);
  const double max = delays.empty() ? 0 : *std::max_element(delays.begin(), delays.end());
  std::printf(
      "viewers %5d (connected %ld): frames/s per viewer min %.1f median %.1f | delay ms p50 %.2f "
      "p99 %.2f max %.2f | RSS %.1f MB (%.1f MB before) | ticks/s %.1f loaded, %.1f alone | "
      "stale states dropped %llu\n",
      viewers, connected, fps.empty() ? 0 : fps.front(), fps.empty() ? 0 : fps[fps.size() / 2],
      p50, p99, max, static_cast<double>(rss) / 1024.0,
      static_cast<double>(rss_idle_before) / 1024.0, tick_rate, idle_tick_rate,
      static_cast<unsigned long long>(server.replaced_states()));
  std::fflush(stdout);
  server.stop();
}

}  // namespace

int main(int argc, char** argv) {
  raise_fd_limit();
  std::vector<int> counts;
  for (int i = 1; i < argc; ++i) counts.push_back(std::atoi(argv[i]));
  if (counts.empty()) counts = {50, 200, 1000};
  for (int n : counts) {
    if (n > 0) run(n, 5.0);
  }
  return 0;
}
