// How many viewers one `huddle serve` holds: N WebSocket viewers on loopback against a server
// started in this process, at 30 state frames per second, N = 50, 200, 1000 (or the counts given
// as arguments). Per run it prints the frames per second each viewer received, the delay of a
// state frame from its serialisation (the frame's `sent_at`, the server's wall clock) to its
// arrival at the viewer (p50, p99, max), the server's CPU and resident memory, and the match's
// tick rate while loaded (100 ticks/s undisturbed).
// Target: 1000 viewers at 30 Hz with p99 under 10 ms, under 256 MB, the tick rate undisturbed.
//
//   cmake --preset release && cmake --build --preset release --target load_bench
//   build/release/bench/load_bench [--reference] [--floor] [--io-threads=K]
//                                  [--viewer-threads=T] [--viewers-compete] [N…]
//
// --reference: after each count, the same viewers against bench/reference/ws_fanout.mjs, a Node
// `ws` server broadcasting frames of the size huddle's were (`npm ci` in bench/reference first).
// --floor: after each count, the same viewers against a bare sender (floor_fanout below): no
// server at all, one send() of one prebuilt frame per viewer from as many threads as huddle
// serve has lanes by default (four per core; one per core does no better). Every
// WebSocket server on loopback pays at least that; on a two-core virtual machine a send costs
// some 7 us whatever the frame's size, so 1000 viewers are a sweep of several milliseconds
// before any server's own work.
//
// The viewers run in a child process (forked before the server starts any thread), T threads
// (default 2) each with epoll and a minimal WebSocket client, so that the process's memory is the
// server's alone. They stand for N browsers on other machines, so by default they run under
// SCHED_IDLE: they get only the CPU the server leaves and never preempt it mid-broadcast, as a
// remote viewer cannot. --viewers-compete runs them as ordinary threads instead, for the figure
// of a server sharing its two cores with 1000 busy clients. Two delays are reported:
//   arrival: sent_at to the kernel's receive timestamp of the frame's last segment on the
//            viewer's socket (SO_TIMESTAMPNS): what the server and the network add, the target;
//   read:    sent_at to the moment the viewer process read it: arrival plus the wait for this one
//            client thread to get round to that socket among N, which N browsers would not have.
// Both clocks are CLOCK_REALTIME on the same machine.
//
// The file-descriptor limit is raised to its hard maximum (setrlimit): each viewer costs two
// descriptors, its client socket and the server's.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sched.h>
#include <sys/epoll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <barrier>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "server/serve.h"

namespace {

using Clock = std::chrono::steady_clock;

double realtime_seconds(const timespec& ts) {
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double realtime_now() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return realtime_seconds(ts);
}

// Another process's CPU time (user and system, s) and resident memory (KiB), from /proc.
double cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  // Fields after the command name, which is in parentheses and may hold spaces.
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(field);  // utime, stime
  }
  return ticks / static_cast<double>(sysconf(_SC_CLK_TCK));
}

long resident_kib(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return 0;
}

double percentile(std::vector<double>& values, double p) {
  if (values.empty()) return 0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

[[noreturn]] void die(const char* what) {
  std::fprintf(stderr, "load_bench: %s: %s\n", what, std::strerror(errno));
  std::_Exit(2);
}

// --- the viewers (child process) ---------------------------------------------------------------

// One viewer: a non-blocking socket through connect, the upgrade, and then server frames (never
// masked, never fragmented by huddle serve: see websocket_session.cpp).
struct Viewer {
  enum class Stage { Connecting, Upgrading, Open, Closed };
  int fd = -1;
  Stage stage = Stage::Connecting;
  std::string in;  // received bytes not yet consumed, from `consumed` on
  std::size_t consumed = 0;
  long frames = 0;  // state frames inside the window
};

// What the viewers measured inside the window.
struct Tally {
  bool recording = false;
  double frame_bytes = 0;  // summed over the frames below
  std::vector<double> arrival_ms;
  std::vector<double> read_ms;
};

constexpr char kUpgrade[] =
    "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";

void send_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(fd, data, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the viewer's problem, seen as a close on the next read
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// memmem, not string_view::find: the latter runs memchr for the first character, a quote,
// which JSON has every few bytes.
const char* find(std::string_view text, std::string_view what) {
  return static_cast<const char*>(memmem(text.data(), text.size(), what.data(), what.size()));
}
bool contains(std::string_view text, std::string_view what) { return find(text, what) != nullptr; }

// Handles the complete frames in `v.in`; `arrived` is the receive timestamp of the newest bytes.
void consume_frames(Viewer& v, Tally& tally, double arrived, double read_at) {
  for (;;) {
    const std::size_t avail = v.in.size() - v.consumed;
    const auto* p = reinterpret_cast<const unsigned char*>(v.in.data() + v.consumed);
    if (avail < 2) break;
    const int opcode = p[0] & 0x0f;
    std::size_t header = 2;
    std::uint64_t length = p[1] & 0x7f;
    if (length == 126) {
      if (avail < 4) break;
      length = (std::uint64_t{p[2]} << 8) | p[3];
      header = 4;
    } else if (length == 127) {
      if (avail < 10) break;
      length = 0;
      for (int i = 0; i < 8; ++i) length = (length << 8) | p[2 + i];
      header = 10;
    }
    if (avail < header + length) break;
    const std::string_view payload(v.in.data() + v.consumed + header, length);
    if (opcode == 0x1 && tally.recording && contains(payload, R"("type":"state")")) {
      if (const char* at = find(payload, R"("sent_at":)")) {
        const double sent = std::strtod(at + 10, nullptr);
        tally.arrival_ms.push_back((arrived - sent) * 1000.0);
        tally.read_ms.push_back((read_at - sent) * 1000.0);
        tally.frame_bytes += static_cast<double>(length);
        ++v.frames;
      }
    } else if (opcode == 0x9) {
      // Ping: a pong with the same payload, masked (client to server) with a zero key.
      std::string pong = {static_cast<char>(0x8a), static_cast<char>(0x80 | length), 0, 0, 0, 0};
      pong.append(payload);
      send_all(v.fd, pong.data(), pong.size());
    } else if (opcode == 0x8) {
      v.stage = Viewer::Stage::Closed;
    }
    v.consumed += header + length;
  }
  if (v.consumed > 0 && v.consumed == v.in.size()) {
    v.in.clear();
    v.consumed = 0;
  } else if (v.consumed > 64 * 1024) {
    v.in.erase(0, v.consumed);
    v.consumed = 0;
  }
}

// Reads what the socket has; returns false when the viewer is gone.
bool read_viewer(Viewer& v, Tally& tally) {
  char data[64 * 1024];
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  for (;;) {
    iovec iov{data, sizeof data};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(v.fd, &msg, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    if (n <= 0) return false;
    const double read_at = realtime_now();
    double arrived = read_at;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        arrived = realtime_seconds(ts);
      }
    }
    v.in.append(data, static_cast<std::size_t>(n));
    if (v.stage == Viewer::Stage::Upgrading) {
      const auto end = v.in.find("\r\n\r\n");
      if (end == std::string::npos) continue;
      if (v.in.compare(0, 12, "HTTP/1.1 101") != 0) return false;
      v.consumed = end + 4;
      v.stage = Viewer::Stage::Open;
    }
    consume_frames(v, tally, arrived, read_at);
    if (v.stage == Viewer::Stage::Closed) return false;
  }
}

// Some of the viewers, on one thread of the child with its own epoll set.
class ViewerGroup {
 public:
  ViewerGroup(int port, int count, bool compete, const std::atomic<bool>& recording)
      : viewers_(static_cast<std::size_t>(count)), recording_(recording) {
    epoll_ = epoll_create1(0);
    if (epoll_ < 0) die("epoll_create1");
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    for (std::size_t i = 0; i < viewers_.size(); ++i) {
      Viewer& v = viewers_[i];
      v.fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
      if (v.fd < 0) die("socket");
      const int one = 1;
      setsockopt(v.fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
      setsockopt(v.fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      if (::connect(v.fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 &&
          errno != EINPROGRESS) {
        die("connect");
      }
      epoll_event out{EPOLLOUT, {.u64 = i}};
      epoll_ctl(epoll_, EPOLL_CTL_ADD, v.fd, &out);
    }
    thread_ = std::thread([this, compete] {
      if (!compete) {
        const sched_param none{};
        if (sched_setscheduler(0, SCHED_IDLE, &none) != 0) die("sched_setscheduler");
      }
      loop();
    });
  }
  ~ViewerGroup() {
    stop();
    for (Viewer& v : viewers_) {
      if (v.stage != Viewer::Stage::Closed) ::close(v.fd);
    }
    ::close(epoll_);
  }
  ViewerGroup(const ViewerGroup&) = delete;
  ViewerGroup& operator=(const ViewerGroup&) = delete;

  // How many are open once none is still connecting or upgrading, else -1.
  long settled_open() const {
    const int open = open_.load();
    return open + failed_.load() == static_cast<int>(viewers_.size()) ? open : -1;
  }
  // Ends the thread; the figures below may be read from then on.
  void stop() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
  }
  const Tally& tally() const { return tally_; }
  const std::vector<Viewer>& viewers() const { return viewers_; }

 private:
  void loop() {
    std::vector<epoll_event> events(1024);
    while (!done_) {
      const int n = epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), 50);
      if (n < 0 && errno != EINTR) die("epoll_wait");
      tally_.recording = recording_.load(std::memory_order_relaxed);
      for (int e = 0; e < n; ++e) handle(events[e].data.u64);
    }
  }
  void handle(std::uint64_t index) {
    Viewer& v = viewers_[index];
    if (v.stage == Viewer::Stage::Connecting) {
      int error = 0;
      socklen_t len = sizeof error;
      getsockopt(v.fd, SOL_SOCKET, SO_ERROR, &error, &len);
      if (error != 0) {
        std::fprintf(stderr, "viewer connect: %s\n", std::strerror(error));
        close(v);
        return;
      }
      send_all(v.fd, kUpgrade, sizeof kUpgrade - 1);
      v.stage = Viewer::Stage::Upgrading;
      epoll_event in{EPOLLIN, {.u64 = index}};
      epoll_ctl(epoll_, EPOLL_CTL_MOD, v.fd, &in);
      return;
    }
    if (v.stage == Viewer::Stage::Closed) return;
    const bool upgrading = v.stage == Viewer::Stage::Upgrading;
    const bool alive = read_viewer(v, tally_);
    if (upgrading && v.stage == Viewer::Stage::Open) ++open_;
    if (!alive) close(v);
  }
  void close(Viewer& v) {
    if (v.stage == Viewer::Stage::Open) --open_;
    if (v.stage != Viewer::Stage::Open) ++failed_;
    v.stage = Viewer::Stage::Closed;
    ::close(v.fd);
  }

  std::vector<Viewer> viewers_;
  const std::atomic<bool>& recording_;
  Tally tally_;
  int epoll_ = -1;
  std::atomic<int> open_{0};
  std::atomic<int> failed_{0};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// The child: reads commands from `control` ("connect PORT N THREADS COMPETE", "record", "stop"),
// answers on `answer` ("connected K", then the figures). Never returns.
[[noreturn]] void viewers_main(int control, int answer) {
  FILE* commands = fdopen(control, "r");
  std::atomic<bool> recording{false};
  std::vector<std::unique_ptr<ViewerGroup>> groups;
  double window_start = 0;
  double cpu_start = 0;
  char line[256];
  const auto say = [answer](const std::string& text) {
    if (::write(answer, text.data(), text.size()) < 0) die("write");
  };
  while (std::fgets(line, sizeof line, commands) != nullptr) {
    const std::string command(line, std::strcspn(line, "\n"));
    if (command.rfind("connect ", 0) == 0) {
      int port = 0;
      int count = 0;
      int threads = 1;
      int compete = 0;
      std::sscanf(command.c_str(), "connect %d %d %d %d", &port, &count, &threads, &compete);
      for (int t = 0; t < threads; ++t) {
        const int share = count / threads + (t < count % threads ? 1 : 0);
        groups.push_back(std::make_unique<ViewerGroup>(port, share, compete != 0, recording));
      }
      long open = 0;
      for (const auto& group : groups) {
        long k;
        while ((k = group->settled_open()) < 0) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        open += k;
      }
      say("connected " + std::to_string(open) + "\n");
    } else if (command == "record") {
      window_start = realtime_now();
      cpu_start = cpu_seconds(getpid());
      recording = true;
    } else if (command == "stop") {
      recording = false;
      const double window = realtime_now() - window_start;
      const double cpu = (cpu_seconds(getpid()) - cpu_start) / window;
      std::vector<double> fps;
      std::vector<double> arrival;
      std::vector<double> read;
      double bytes = 0;
      for (auto& group : groups) {
        group->stop();
        for (const Viewer& v : group->viewers()) {
          fps.push_back(static_cast<double>(v.frames) / window);
        }
        const Tally& t = group->tally();
        arrival.insert(arrival.end(), t.arrival_ms.begin(), t.arrival_ms.end());
        read.insert(read.end(), t.read_ms.begin(), t.read_ms.end());
        bytes += t.frame_bytes;
      }
      std::sort(fps.begin(), fps.end());
      const auto max_of = [](const std::vector<double>& xs) {
        return xs.empty() ? 0.0 : *std::max_element(xs.begin(), xs.end());
      };
      char figures[512];
      std::snprintf(figures, sizeof figures,
                    "%.0f B frames, per viewer %.1f/s (min %.1f) | arrival ms p50 %.2f p99 "
                    "%.2f max %.2f | read ms p50 %.2f p99 %.2f max %.2f | viewers' CPU %.0f%%\n",
                    arrival.empty() ? 0 : bytes / static_cast<double>(arrival.size()),
                    fps.empty() ? 0 : fps[fps.size() / 2], fps.empty() ? 0 : fps.front(),
                    percentile(arrival, 0.50), percentile(arrival, 0.99), max_of(arrival),
                    percentile(read, 0.50), percentile(read, 0.99), max_of(read), 100 * cpu);
      say(figures);
      break;
    }
  }
  std::_Exit(0);
}

// --- the bench (parent process: the server) ----------------------------------------------------

// The parent's end of the viewers' process.
class ViewerProcess {
 public:
  ViewerProcess() {
    int to_child[2];
    int from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) die("pipe");
    std::fflush(nullptr);
    pid_ = fork();
    if (pid_ < 0) die("fork");
    if (pid_ == 0) {
      ::close(to_child[1]);
      ::close(from_child[0]);
      viewers_main(to_child[0], from_child[1]);
    }
    ::close(to_child[0]);
    ::close(from_child[1]);
    control_ = to_child[1];
    answer_ = from_child[0];
  }
  ~ViewerProcess() {
    ::close(control_);
    ::close(answer_);
    waitpid(pid_, nullptr, 0);
  }
  ViewerProcess(const ViewerProcess&) = delete;
  ViewerProcess& operator=(const ViewerProcess&) = delete;

  void tell(const std::string& command) {
    const std::string line = command + "\n";
    if (::write(control_, line.data(), line.size()) < 0) die("write");
  }
  std::string answer() {
    std::string line;
    char c = 0;
    while (::read(answer_, &c, 1) == 1 && c != '\n') line.push_back(c);
    return line;
  }

 private:
  pid_t pid_ = -1;
  int control_ = -1;
  int answer_ = -1;
};

void raise_fd_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    setrlimit(RLIMIT_NOFILE, &limit);
  }
  getrlimit(RLIMIT_NOFILE, &limit);
  std::printf("file descriptors: limit %llu\n", static_cast<unsigned long long>(limit.rlim_cur));
}

struct Setup {
  int io_threads = 0;      // the server's: 0 for its default (four per core)
  int viewer_threads = 2;  // the viewers' process's
  double window_seconds = 5;
  bool reference = false;        // also measure bench/reference/ws_fanout.mjs
  bool floor = false;            // also measure the bare sender (floor_fanout)
  bool viewers_compete = false;  // the viewers as ordinary threads, not SCHED_IDLE
};

// What the viewers saw of one server, and what that server cost.
struct Figures {
  std::string connected;  // "connected K"
  std::string viewers;    // the viewers' line
  double cpu = 0;         // the server's, in cores
  long rss_kib = 0;
  double frame_bytes = 0;
};

// Connects `viewers` viewers to `port`, warms up, and measures a window.
Figures measure(ViewerProcess& clients, int port, int viewers, pid_t server, const Setup& setup) {
  Figures figures;
  clients.tell("connect " + std::to_string(port) + " " + std::to_string(viewers) + " " +
               std::to_string(setup.viewer_threads) + " " + (setup.viewers_compete ? "1" : "0"));
  figures.connected = clients.answer();
  std::this_thread::sleep_for(std::chrono::seconds(1));  // warm up
  clients.tell("record");
  const double cpu0 = cpu_seconds(server);
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(setup.window_seconds));
  clients.tell("stop");
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  figures.cpu = (cpu_seconds(server) - cpu0) / elapsed;
  figures.rss_kib = resident_kib(server);
  figures.viewers = clients.answer();
  figures.frame_bytes = std::atof(figures.viewers.c_str());
  return figures;
}

// Returns the mean state frame size the viewers saw.
double run_huddle(int viewers, const Setup& setup) {
  // Forked first, while this process has no other thread.
  ViewerProcess clients;

  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "huddle-load-bench";
  fs::create_directories(dir);
  huddle::server::ServeOptions options;
  options.home = std::string(HUDDLE_SOURCE_DIR) + "/plays/cmpack_legged.play";
  options.away = std::string(HUDDLE_SOURCE_DIR) + "/plays/clockwork_orange_2001.play";
  options.port = 0;
  options.rate = 30;
  options.io_threads = setup.io_threads;
  options.log_dir = (dir / "logs").string();
  options.web_root = std::string(HUDDLE_SOURCE_DIR) + "/web";  // the server wants the viewer's
  // A thousand viewers from one loopback address: the per-address cap would refuse all but 64.
  options.max_per_address = 0;
  const long rss_before = resident_kib(getpid());
  huddle::server::Server server(options);
  server.start();

  // Undisturbed tick rate first: the server alone for a second.
  auto t0 = Clock::now();
  std::int64_t k0 = server.ticks();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double idle_tick_rate = static_cast<double>(server.ticks() - k0) /
                                std::chrono::duration<double>(Clock::now() - t0).count();
  t0 = Clock::now();
  k0 = server.ticks();
  const Figures f = measure(clients, server.port(), viewers, getpid(), setup);
  const double tick_rate = static_cast<double>(server.ticks() - k0) /
                           std::chrono::duration<double>(Clock::now() - t0).count();
  std::printf(
      "%5d viewers, huddle serve: %s (%s) | server CPU %.0f%%, RSS %.1f MB (%.1f MB before) | "
      "ticks/s %.1f loaded, %.1f alone | stale states dropped %llu\n",
      viewers, f.viewers.c_str(), f.connected.c_str(), 100 * f.cpu,
      static_cast<double>(f.rss_kib) / 1024.0, static_cast<double>(rss_before) / 1024.0, tick_rate,
      idle_tick_rate, static_cast<unsigned long long>(server.replaced_states()));
  std::fflush(stdout);
  server.stop();
  return f.frame_bytes;
}

// The same viewers against the Node reference, sending frames of `frame_bytes`.
void run_reference(int viewers, double frame_bytes, const Setup& setup) {
  ViewerProcess clients;
  const std::string script = std::string(HUDDLE_SOURCE_DIR) + "/bench/reference/ws_fanout.mjs";
  int out[2];
  if (pipe(out) != 0) die("pipe");
  const pid_t node = fork();
  if (node < 0) die("fork");
  if (node == 0) {
    dup2(out[1], STDOUT_FILENO);
    ::close(out[0]);
    const std::string bytes = std::to_string(static_cast<long>(frame_bytes));
    execlp("node", "node", script.c_str(), "30", bytes.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  ::close(out[1]);
  FILE* said = fdopen(out[0], "r");
  int port = 0;
  if (std::fscanf(said, "port %d", &port) != 1) {
    std::fprintf(stderr,
                 "load_bench: the reference did not start (run `npm ci` in "
                 "bench/reference)\n");
    waitpid(node, nullptr, 0);
    std::fclose(said);
    return;
  }
  const Figures f = measure(clients, port, viewers, node, setup);
  std::printf("%5d viewers, Node ws:      %s (%s) | server CPU %.0f%%, RSS %.1f MB\n", viewers,
              f.viewers.c_str(), f.connected.c_str(), 100 * f.cpu,
              static_cast<double>(f.rss_kib) / 1024.0);
  std::fflush(stdout);
  kill(node, SIGTERM);
  waitpid(node, nullptr, 0);
  std::fclose(said);
}

// The floor (--floor), in a child process: accepts the viewers on `listener`, answers each
// upgrade with a fixed 101 (the viewers send one fixed key, RFC 6455's example, whose accept value
// is the RFC's too), and every 1/30 s builds one text frame of about `frame_bytes`, shaped like
// huddle's where the viewers look, and send()s it to every viewer, its sockets split over as
// many threads as huddle's default lanes split its sessions. Nothing else: the kernel's share of
// any fan-out.
[[noreturn]] void floor_fanout(int listener, double frame_bytes) {
  static constexpr char kAccepted[] =
      "HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Accept: s3pPLMBiTxaQ9kYGzzhZRbK+xOo=\r\n\r\n";
  std::vector<int> viewers;
  std::mutex lock;
  std::thread acceptor([&] {
    for (;;) {
      const int fd = ::accept(listener, nullptr, nullptr);
      if (fd < 0) continue;
      char request[2048];
      std::string seen;
      while (seen.find("\r\n\r\n") == std::string::npos) {
        const ssize_t n = ::read(fd, request, sizeof request);
        if (n <= 0) break;
        seen.append(request, static_cast<std::size_t>(n));
      }
      send_all(fd, kAccepted, sizeof kAccepted - 1);
      const int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      const std::lock_guard<std::mutex> hold(lock);
      viewers.push_back(fd);
    }
  });
  acceptor.detach();
  const std::string padding(static_cast<std::size_t>(std::max(0.0, frame_bytes - 60)), 'x');
  // The lanes live as long as the sender, as huddle's do, and each frame is a round of the
  // barrier: the frame is ready when they pass it once, sent when they pass it again.
  const unsigned threads = 4 * std::max(1U, std::thread::hardware_concurrency());
  std::barrier<> round(static_cast<std::ptrdiff_t>(threads) + 1);
  std::string frame;
  std::vector<int> to;
  std::vector<std::thread> lanes;
  for (unsigned t = 0; t < threads; ++t) {
    lanes.emplace_back([&, t] {
      for (;;) {
        round.arrive_and_wait();
        for (std::size_t i = t; i < to.size(); i += threads) {
          ::send(to[i], frame.data(), frame.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
        }
        round.arrive_and_wait();
      }
    });
  }
  for (auto due = Clock::now();; due += std::chrono::microseconds(33333)) {
    std::this_thread::sleep_until(due);
    char sent_at[32];
    std::snprintf(sent_at, sizeof sent_at, "%.6f", realtime_now());
    const std::string payload = std::string(R"({"type":"state","sent_at":)") + sent_at +
                                R"(,"padding":")" + padding + "\"}";
    frame = {static_cast<char>(0x81), 126, static_cast<char>(payload.size() >> 8),
             static_cast<char>(payload.size() & 0xff)};
    frame += payload;
    {
      const std::lock_guard<std::mutex> hold(lock);
      to = viewers;
    }
    round.arrive_and_wait();  // the lanes send
    round.arrive_and_wait();  // and are done
  }
}

// The same viewers against the floor.
void run_floor(int viewers, double frame_bytes, const Setup& setup) {
  ViewerProcess clients;
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener < 0) die("socket");
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  if (::bind(listener, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ||
      ::listen(listener, 4096) != 0 ||
      ::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    die("listen");
  }
  const pid_t sender = fork();
  if (sender < 0) die("fork");
  if (sender == 0) floor_fanout(listener, frame_bytes);
  ::close(listener);
  const Figures f = measure(clients, ntohs(address.sin_port), viewers, sender, setup);
  std::printf("%5d viewers, bare send(): %s (%s) | sender CPU %.0f%%\n", viewers, f.viewers.c_str(),
              f.connected.c_str(), 100 * f.cpu);
  std::fflush(stdout);
  kill(sender, SIGKILL);
  waitpid(sender, nullptr, 0);
}

}  // namespace

int main(int argc, char** argv) {
  Setup setup;
  std::vector<int> counts;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.starts_with("--io-threads=")) {
      setup.io_threads = std::atoi(argv[i] + 13);
    } else if (arg == "--reference") {
      setup.reference = true;
    } else if (arg == "--floor") {
      setup.floor = true;
    } else if (arg.starts_with("--viewer-threads=")) {
      setup.viewer_threads = std::max(1, std::atoi(argv[i] + 17));
    } else if (arg == "--viewers-compete") {
      setup.viewers_compete = true;
    } else if (const int n = std::atoi(argv[i]); n > 0) {
      counts.push_back(n);
    } else {
      std::fprintf(stderr,
                   "usage: load_bench [--reference] [--floor] [--io-threads=K]\n"
                   "                  [--viewer-threads=T] [--viewers-compete] [N...]\n");
      return 2;
    }
  }
  if (counts.empty()) counts = {50, 200, 1000};
  raise_fd_limit();
  std::printf("viewers: %s\n", setup.viewers_compete ? "ordinary threads, competing with the server"
                                                     : "SCHED_IDLE, yielding to the server");
  try {
    for (int n : counts) {
      const double frame_bytes = run_huddle(n, setup);
      if (setup.reference) run_reference(n, frame_bytes, setup);
      if (setup.floor) run_floor(n, frame_bytes, setup);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "load_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
