// What the hardening issue's attacks do to `huddle serve`, before and after a fix, side by side
// in one run. For each executable given and each attack, a fresh `huddle serve` is started as a
// child process on a free loopback port (known 32-hex-digit coach tokens, a temporary
// --log-dir, --web-root the source tree's web/, --rate 20, halves long enough that the game is on
// throughout), one normal viewer is connected, a quiet baseline window is measured, then the
// attack runs for a fixed window and the server is checked afterwards.
//
//   cmake --preset release && cmake --build --preset release --target huddle attack_bench
//   build/release/bench/attack_bench --huddle OLD/huddle [--huddle NEW/huddle …]
//                                    [--attack NAME …] [--window S] [--baseline S]
//
// Target after the fixes: every row keeps ~20 fps during the attack, RSS and CPU near the
// baseline's, alive, GET / 200, the viewer open; refused-flood costs viewers no broadcast,
// auth-guessing is slowed or cut off, cross-origin is refused (403).
//
// Columns of the table (one row per attack and executable, the executables numbered as listed):
//   base fps     state frames per second the viewer received in the quiet baseline window
//   atk fps      the same during the attack window (the server sends --rate, 20, per second)
//   max gap      the longest wait between two state frames in the attack window, s
//   view KB/s    everything the viewer received during the attack, KB/s: the broadcast's cost
//   RSS MB       the server's largest VmRSS sampled every 100 ms in the window
//   HWM MB       the server's VmHWM (its peak resident memory over its life) after the window
//   base CPU     the server's utime+stime over the baseline window, % of one core
//   CPU %        the same over the attack window (200 = both cores)
//   alive        the server process still running after the attack (else how it ended)
//   GET /        the status of `GET /` on a new connection after the attack (5 s to answer)
//   viewer       whether the viewer's WebSocket is still open after that
//   figure       what the attack itself saw; per attack:
//     bad-utf8-path  requests answered per second and their statuses: GET /%ff, /%c0%af,
//                    /%ed%a0%80, a raw 0xff byte, … each on its own connection
//     upload-flood   the coach's timeout (ack or refusal), then how many of 200 pipelined
//                    upload_playbook frames the server took in the window, replies unread; the
//                    playbook is 60 KB that compiles clean, so each one is compiled and
//                    installed (a longer --window shows how long the server takes to recover)
//     fd-exhaustion  server under RLIMIT_NOFILE 1024 (set in the child before exec, as
//                    `prlimit --nofile=1024:1024` does): how many of 1000 WebSockets from one
//                    client were accepted (101), and whether a new viewer then got 101, 503 or
//                    nothing within 3 s, from the same address and from another (127.0.0.2)
//     refused-flood  force_play with a 60 KB play name while the game is on (refused), as fast
//                    as the server answers (at most 64 unanswered): replies per second
//     auth-guessing  auth with a wrong token as fast as the server answers on one connection (at
//                    most 1000 unanswered): replies (guesses evaluated) per second, and whether the
//                    server closed the connection
//     cross-origin   the status of an upgrade with `Origin: http://evil.example`, and of one with
//                    the server's own origin (which must stay 101)
//
// A server that dies, hangs or refuses is reported in its row; the bench itself goes on. Each
// server is this process's child, stopped by its pid (SIGTERM, then SIGKILL after 3 s) at the end
// of its row, also on SIGINT/SIGTERM to the bench. Its stdout and stderr go to the temporary
// folder, which is removed afterwards.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr double kRate = 20;  // --rate: state frames per second
constexpr char kHomeToken[] = "0123456789abcdef0123456789abcdef";
constexpr char kAwayToken[] = "fedcba9876543210fedcba9876543210";

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

int remaining_ms(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 1000));
}

// --- the server, a child process --------------------------------------------------------------

// The child being run, for the signal handler: the bench never leaves a server behind.
std::atomic<pid_t> g_child{0};

extern "C" void on_signal(int signal) {
  const pid_t child = g_child.load();
  if (child > 0) ::kill(child, SIGKILL);
  ::_exit(128 + signal);
}

std::string exit_description(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return std::string("no (SIG") + (name != nullptr ? name : std::to_string(sig).c_str()) + ")";
  }
  return "no (exit " + std::to_string(WEXITSTATUS(status)) + ")";
}

class ServerProcess {
 public:
  // Starts `huddle serve` on `port`; `nofile`: the child's descriptor limit (0: inherited).
  ServerProcess(const std::string& huddle, const fs::path& dir, int port, rlim_t nofile) {
    const std::string port_text = std::to_string(port);
    const std::string log_dir = (dir / "logs").string();
    const std::string web_root = std::string(HUDDLE_SOURCE_DIR) + "/web";
    const std::string rate = std::to_string(static_cast<int>(kRate));
    std::vector<std::string> args = {huddle,         "serve",    "--port",         port_text,
                                     "--home-token", kHomeToken, "--away-token",   kAwayToken,
                                     "--log-dir",    log_dir,    "--web-root",     web_root,
                                     "--rate",       rate,       "--half-seconds", "3000"};
    const std::string out = (dir / "server.out").string();
    pid_ = ::fork();
    if (pid_ < 0) {
      std::perror("attack_bench: fork");
      std::exit(2);
    }
    if (pid_ == 0) {
      // The playbooks' default paths are relative to the repository root.
      if (::chdir(HUDDLE_SOURCE_DIR) != 0) ::_exit(126);
      const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        ::close(fd);
      }
      if (nofile > 0) {
        const rlimit limit{nofile, nofile};
        if (::setrlimit(RLIMIT_NOFILE, &limit) != 0) ::_exit(126);
      }
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    g_child = pid_;
  }
  ~ServerProcess() { stop(); }
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  pid_t pid() const { return pid_; }

  // "yes" while the child runs, else how it ended.
  std::string alive() {
    poll_exit();
    return exited_ ? exit_description(status_) : "yes";
  }
  bool running() {
    poll_exit();
    return !exited_;
  }

  void stop() {
    if (pid_ <= 0) return;
    poll_exit();
    if (!exited_) {
      ::kill(pid_, SIGTERM);
      const auto deadline = Clock::now() + std::chrono::seconds(3);
      while (!exited_ && Clock::now() < deadline) {
        std::this_thread::sleep_for(milliseconds(20));
        poll_exit();
      }
      if (!exited_) {
        ::kill(pid_, SIGKILL);
        if (::waitpid(pid_, &status_, 0) == pid_) exited_ = true;
      }
    }
    g_child = 0;
    pid_ = -1;
  }

 private:
  void poll_exit() {
    if (exited_ || pid_ <= 0) return;
    if (::waitpid(pid_, &status_, WNOHANG) == pid_) exited_ = true;
  }

  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

// A loopback port nobody listens on now (the kernel's pick; the server binds it a moment later).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof address;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &len) != 0) {
    std::perror("attack_bench: free port");
    std::exit(2);
  }
  ::close(fd);
  return ntohs(address.sin_port);
}

// The server's CPU time (user + system, s) from /proc/PID/stat; nullopt once it is gone.
std::optional<double> cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto paren = text.rfind(')');
  if (paren == std::string::npos) return std::nullopt;
  // Fields after the command name, which is in parentheses and may hold spaces.
  std::istringstream fields(text.substr(paren + 2));
  std::string field;
  double ticks = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14 || i == 15) ticks += std::stod(field);  // utime, stime
  }
  return ticks / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// A field of /proc/PID/status in KiB ("VmRSS", "VmHWM"); 0 once the process is gone.
long status_kib(pid_t pid, std::string_view field) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.starts_with(field) && line.size() > field.size() && line[field.size()] == ':') {
      return std::stol(line.substr(field.size() + 1));
    }
  }
  return 0;
}

// --- a minimal client: sockets with deadlines, HTTP status lines, WebSocket frames ------------

class Socket {
 public:
  Socket() = default;
  explicit Socket(int fd) : fd_(fd) {}
  ~Socket() { reset(); }
  Socket(Socket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
  Socket& operator=(Socket&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
  }
  int fd() const { return fd_; }
  explicit operator bool() const { return fd_ >= 0; }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
};

// A non-blocking socket whose connect to 127.0.0.1:port has been started, from `source` if set (an
// address of the loopback network, 127.0.0.0/8: another client as the server counts them).
Socket start_connect(int port, const char* source = nullptr) {
  Socket s(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0));
  if (!s) return s;
  const int one = 1;
  ::setsockopt(s.fd(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  if (source != nullptr) {
    // The port is picked at connect, as without bind: a bind to port 0 would need one no other
    // socket of that address holds, the bad-utf8-path rows' thousands in TIME_WAIT included.
    ::setsockopt(s.fd(), IPPROTO_IP, IP_BIND_ADDRESS_NO_PORT, &one, sizeof one);
    sockaddr_in from{};
    from.sin_family = AF_INET;
    ::inet_pton(AF_INET, source, &from.sin_addr);
    if (::bind(s.fd(), reinterpret_cast<const sockaddr*>(&from), sizeof from) != 0) {
      s.reset();
      return s;
    }
  }
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(s.fd(), reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 &&
      errno != EINPROGRESS) {
    s.reset();
  }
  return s;
}

bool wait_for(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, remaining_ms(deadline));
    if (n > 0) return true;
    if (n < 0 && errno == EINTR) continue;
    if (Clock::now() >= deadline) return false;
  }
}

// A connected socket, or an empty one when the connect failed or did not finish by `deadline`.
Socket connect_to(int port, Clock::time_point deadline, const char* source = nullptr) {
  Socket s = start_connect(port, source);
  if (!s || !wait_for(s.fd(), POLLOUT, deadline)) return {};
  int error = 0;
  socklen_t len = sizeof error;
  ::getsockopt(s.fd(), SOL_SOCKET, SO_ERROR, &error, &len);
  if (error != 0) return {};
  return s;
}

bool send_all(int fd, std::string_view data, Clock::time_point deadline) {
  while (!data.empty()) {
    const ssize_t n = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL);
    if (n > 0) {
      data.remove_prefix(static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!wait_for(fd, POLLOUT, deadline)) return false;
      continue;
    }
    return false;
  }
  return true;
}

enum class Got { Data, Timeout, Closed };

// Appends what the socket has to `in`, waiting until `deadline` for the first byte.
Got receive_some(int fd, std::string& in, Clock::time_point deadline) {
  char data[64 * 1024];
  for (;;) {
    const ssize_t n = ::recv(fd, data, sizeof data, MSG_DONTWAIT);
    if (n > 0) {
      in.append(data, static_cast<std::size_t>(n));
      return Got::Data;
    }
    if (n == 0) return Got::Closed;
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) return Got::Closed;
    if (!wait_for(fd, POLLIN, deadline)) return Got::Timeout;
  }
}
bool receive(int fd, std::string& in, Clock::time_point deadline) {
  return receive_some(fd, in, deadline) == Got::Data;
}

// The status code of the HTTP response head in `in` (consumed), once complete; 0 when not yet,
// -1 when it is no HTTP response.
int take_status(std::string& in) {
  const auto end = in.find("\r\n\r\n");
  if (end == std::string::npos) return 0;
  int status = -1;
  if (in.starts_with("HTTP/1.") && in.size() > 12) status = std::atoi(in.c_str() + 9);
  in.erase(0, end + 4);
  return status;
}

// Sends `request` on a new connection and reads the response's status: the code, or "no
// connect" / "no answer" (closed or silent until the deadline).
std::string http_status(int port, std::string_view request, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  Socket s = connect_to(port, deadline);
  if (!s) return "no connect";
  if (!send_all(s.fd(), request, deadline)) return "no answer";
  std::string in;
  while (receive(s.fd(), in, deadline)) {
    if (const int status = take_status(in)) return std::to_string(status);
  }
  return "no answer";
}

std::string upgrade_request(int port, std::string_view origin) {
  std::string request = "GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                        "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                        "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                        "Sec-WebSocket-Version: 13\r\n";
  if (!origin.empty()) request += "Origin: " + std::string(origin) + "\r\n";
  return request + "\r\n";
}

// A client frame: FIN, `opcode`, masked with a zero key (so the payload goes as it is).
std::string client_frame(std::string_view payload, int opcode = 0x1) {
  std::string frame(1, static_cast<char>(0x80 | opcode));
  const std::size_t n = payload.size();
  if (n < 126) {
    frame.push_back(static_cast<char>(0x80 | n));
  } else if (n < 65536) {
    frame.push_back(static_cast<char>(0x80 | 126));
    frame.push_back(static_cast<char>(n >> 8));
    frame.push_back(static_cast<char>(n & 0xff));
  } else {
    frame.push_back(static_cast<char>(0x80 | 127));
    for (int i = 7; i >= 0; --i) frame.push_back(static_cast<char>((n >> (8 * i)) & 0xff));
  }
  frame.append(4, '\0');
  frame.append(payload);
  return frame;
}

struct Frame {
  int opcode = 0;
  std::string payload;
};

// The next complete server frame at the front of `in` (consumed), if there is one.
std::optional<Frame> take_frame(std::string& in) {
  if (in.size() < 2) return std::nullopt;
  const auto* p = reinterpret_cast<const unsigned char*>(in.data());
  std::size_t header = 2;
  std::uint64_t length = p[1] & 0x7f;
  if (length == 126) {
    if (in.size() < 4) return std::nullopt;
    length = (std::uint64_t{p[2]} << 8) | p[3];
    header = 4;
  } else if (length == 127) {
    if (in.size() < 10) return std::nullopt;
    length = 0;
    for (int i = 0; i < 8; ++i) length = (length << 8) | p[2 + i];
    header = 10;
  }
  if (in.size() < header + length) return std::nullopt;
  Frame frame{p[0] & 0x0f, in.substr(header, length)};
  in.erase(0, header + length);
  return frame;
}

// The server's message types; the payload is a JSON object whose keys may come in any order.
std::string_view message_type(std::string_view payload) {
  for (std::string_view type :
       {"state", "events", "error", "ack", "hello", "allowed", "match", "upload_result"}) {
    const std::string needle = "\"type\":\"" + std::string(type) + "\"";
    if (payload.find(needle) != std::string_view::npos) return type;
  }
  return "other";
}

// An open WebSocket: the socket and the bytes read past the upgrade.
struct WebSocket {
  Socket socket;
  std::string in;
  int status = 0;  // of the upgrade: 101, or what the server answered instead
};

// Connects and upgrades; `status` says how it went (0: no answer by the deadline, -2: no
// connect).
WebSocket open_websocket(int port, Clock::time_point deadline, std::string_view origin = {},
                         const char* source = nullptr) {
  WebSocket ws;
  ws.socket = connect_to(port, deadline, source);
  if (!ws.socket) {
    ws.status = -2;
    return ws;
  }
  if (!send_all(ws.socket.fd(), upgrade_request(port, origin), deadline)) return ws;
  while (ws.status == 0 && receive(ws.socket.fd(), ws.in, deadline)) ws.status = take_status(ws.in);
  return ws;
}

std::string describe_upgrade(int status) {
  if (status == -2) return "no connect";
  if (status == 0) return "no answer";
  return std::to_string(status);
}

// Reads frames until one of `types` arrives (its type) or the deadline passes ("").
std::string await_message(WebSocket& ws, std::initializer_list<std::string_view> types,
                          Clock::time_point deadline) {
  for (;;) {
    while (std::optional<Frame> frame = take_frame(ws.in)) {
      const std::string_view type = message_type(frame->payload);
      if (std::find(types.begin(), types.end(), type) != types.end()) return std::string(type);
    }
    if (!receive(ws.socket.fd(), ws.in, deadline)) return "";
  }
}

// --- the viewer -------------------------------------------------------------------------------

// One normal viewer on its own thread: counts state frames and bytes, notes the longest gap
// between state frames while recording, answers pings.
class Viewer {
 public:
  explicit Viewer(int port) {
    ws_ = open_websocket(port, Clock::now() + std::chrono::seconds(5));
    open_ = ws_.status == 101;
    if (open_) thread_ = std::thread([this] { loop(); });
  }
  ~Viewer() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
  }
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;

  bool open() const { return open_; }

  struct Window {
    double fps = 0;       // state frames per second
    double max_gap = 0;   // s between two state frames (or the window's edges)
    double kb_per_s = 0;  // every frame's payload received
  };
  void start_window() {
    std::lock_guard lock(mutex_);
    window_start_ = Clock::now();
    last_state_ = window_start_;
    frames_ = 0;
    bytes_ = 0;
    max_gap_ = 0;
  }
  Window end_window() {
    std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    const double length = std::chrono::duration<double>(now - window_start_).count();
    const double tail = std::chrono::duration<double>(now - last_state_).count();
    return {static_cast<double>(frames_) / length, std::max(max_gap_, tail),
            static_cast<double>(bytes_) / length / 1000.0};
  }

 private:
  void loop() {
    while (!done_) {
      const Got got = receive_some(ws_.socket.fd(), ws_.in, Clock::now() + milliseconds(100));
      if (got == Got::Closed) {
        open_ = false;
        return;
      }
      if (got == Got::Timeout) continue;  // a quiet 100 ms: look at done_ again
      std::lock_guard lock(mutex_);
      while (std::optional<Frame> frame = take_frame(ws_.in)) {
        bytes_ += static_cast<long>(frame->payload.size());
        if (frame->opcode == 0x8) {
          open_ = false;
          return;
        }
        if (frame->opcode == 0x9) {
          send_all(ws_.socket.fd(), client_frame(frame->payload, 0xa),
                   Clock::now() + milliseconds(500));
          continue;
        }
        if (frame->opcode == 0x1 && message_type(frame->payload) == "state") {
          const auto now = Clock::now();
          max_gap_ = std::max(max_gap_, std::chrono::duration<double>(now - last_state_).count());
          last_state_ = now;
          ++frames_;
        }
      }
    }
  }

  WebSocket ws_;
  std::atomic<bool> open_{false};
  std::atomic<bool> done_{false};
  std::thread thread_;
  std::mutex mutex_;
  Clock::time_point window_start_ = Clock::now();
  Clock::time_point last_state_ = Clock::now();
  long frames_ = 0;
  long bytes_ = 0;
  double max_gap_ = 0;
};

// --- the attacks ------------------------------------------------------------------------------

struct Target {
  int port = 0;
  Clock::time_point end;  // of the attack window
};

// Sends `next()` frames on `ws` as fast as the socket takes them, with at most `in_flight`
// unanswered (0: replies are never read), until the window ends or the connection does. Counts
// the replies that are not broadcasts (everything but state, events, allowed and match).
struct PumpResult {
  long sent = 0;
  long replies = 0;
  bool closed = false;  // by the server
};
PumpResult pump(WebSocket& ws, const std::function<std::string()>& next, long limit, long in_flight,
                Clock::time_point end) {
  PumpResult result;
  std::string out;
  std::size_t out_at = 0;
  const int fd = ws.socket.fd();
  while (Clock::now() < end) {
    if (out_at == out.size() && result.sent < limit &&
        (in_flight == 0 || result.sent - result.replies < in_flight)) {
      out = next();
      out_at = 0;
      ++result.sent;
    }
    const bool writing = out_at < out.size();
    pollfd p{fd, static_cast<short>((in_flight > 0 ? POLLIN : 0) | (writing ? POLLOUT : 0)), 0};
    if (p.events == 0) {
      std::this_thread::sleep_for(milliseconds(10));
      continue;
    }
    const int n = ::poll(&p, 1, std::min(remaining_ms(end), 100));
    if (n <= 0) continue;
    if (p.revents & (POLLERR | POLLHUP)) {
      result.closed = true;
      break;
    }
    if (p.revents & POLLOUT) {
      const ssize_t k = ::send(fd, out.data() + out_at, out.size() - out_at, MSG_NOSIGNAL);
      if (k > 0) out_at += static_cast<std::size_t>(k);
      if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
        result.closed = true;
        break;
      }
    }
    if (p.revents & POLLIN) {
      char data[64 * 1024];
      const ssize_t k = ::recv(fd, data, sizeof data, MSG_DONTWAIT);
      if (k == 0 || (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
        result.closed = true;
        break;
      }
      if (k > 0) ws.in.append(data, static_cast<std::size_t>(k));
      while (std::optional<Frame> frame = take_frame(ws.in)) {
        if (frame->opcode == 0x8) {
          result.closed = true;
          break;
        }
        const std::string_view type = message_type(frame->payload);
        if (type != "state" && type != "events" && type != "allowed" && type != "match") {
          ++result.replies;
        }
      }
      if (result.closed) break;
    }
  }
  // A sent frame only counts once it is wholly on the wire.
  if (out_at < out.size() && result.sent > 0) --result.sent;
  return result;
}

std::string text_of(const char* fmt, auto... args) {
  char text[512];
  std::snprintf(text, sizeof text, fmt, args...);
  return text;
}

// A coach of the home team: an open WebSocket after an accepted auth, or nullopt.
std::optional<WebSocket> coach(int port, Clock::time_point deadline) {
  WebSocket ws = open_websocket(port, deadline);
  if (ws.status != 101) return std::nullopt;
  const std::string auth = R"({"type":"auth","token":")" + std::string(kHomeToken) + R"("})";
  if (!send_all(ws.socket.fd(), client_frame(auth), deadline)) return std::nullopt;
  // The first hello is the spectator's, the second the coach's.
  if (await_message(ws, {"hello"}, deadline) != "hello") return std::nullopt;
  if (await_message(ws, {"hello", "error"}, deadline) != "hello") return std::nullopt;
  return ws;
}

std::string bad_utf8_path(const Target& t) {
  const std::vector<std::string> paths = {
      "/%ff",     "/%c0%af", "/%ed%a0%80",         "/%f8%88%80%80%80",
      "/%e2%82",  "/\xff",   "/%fe%ff/x",          "/api/logs/%ff.jsonl",
      "/api/%ff", "/ws%ff",  "/%ff/../index.html", "/index.html?%ff"};
  std::map<std::string, long> statuses;
  long answered = 0;
  const auto start = Clock::now();
  for (std::size_t i = 0; Clock::now() < t.end; ++i) {
    const std::string request = "GET " + paths[i % paths.size()] +
                                " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    const std::string status = http_status(t.port, request, 2.0);
    ++statuses[status];
    if (status != "no connect" && status != "no answer") ++answered;
    if (status == "no connect") std::this_thread::sleep_for(milliseconds(50));
  }
  std::string figure =
      text_of("%.0f req/s answered:", static_cast<double>(answered) / seconds_since(start));
  for (const auto& [status, count] : statuses) figure += text_of(" %s x%ld", status.c_str(), count);
  return figure;
}

// A 60 KB playbook that compiles clean: a realistic one (plays/cmpack_legged.play) with copies
// of its StrongDefense play under new names and weights appended, as a coach with many plays
// would write them.
std::string large_playbook() {
  std::ifstream file(std::string(HUDDLE_SOURCE_DIR) + "/plays/cmpack_legged.play");
  std::string source((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  for (int n = 1; source.size() < 60000; ++n) {
    source += "\nPLAY Extra" + std::to_string(n) +
              "\nAPPLICABLE fewerPlayers\nAPPLICABLE secondHalf winningBy2OrMoreGoals\n"
              "ROLES 1 Goalkeeper\nROLES 2 Goalkeeper Defender\n"
              "ROLES 3 Goalkeeper Defender Independent\n"
              "ROLES 4 Goalkeeper Defender Midfielder Independent\nWEIGHT " +
              std::to_string(5 + n) + "\n";
  }
  return source;
}

// The JSON string literal of `text` (quotes, backslashes and control characters escaped).
std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      out += text_of("\\u%04x", c);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string upload_flood(const Target& t) {
  std::optional<WebSocket> ws = coach(t.port, std::min(t.end, Clock::now() + milliseconds(3000)));
  if (!ws) return "coach could not connect and auth";
  if (!send_all(ws->socket.fd(), client_frame(R"({"type":"timeout","id":1})"), t.end)) {
    return "could not send the timeout";
  }
  const std::string answer =
      await_message(*ws, {"ack", "error"}, Clock::now() + milliseconds(3000));
  const std::string frame =
      client_frame(R"({"type":"upload_playbook","source":)" + json_string(large_playbook()) + "}");
  const PumpResult result = pump(
      *ws, [&] { return frame; }, 200, 0, t.end);
  return text_of("timeout %s; %ld/200 uploads of %zu KB sent%s",
                 answer.empty()    ? "unanswered"
                 : answer == "ack" ? "ack"
                                   : "refused",
                 result.sent, frame.size() / 1000, result.closed ? ", closed by server" : "");
}

std::string fd_exhaustion(const Target& t) {
  constexpr int kSockets = 1000;
  const auto start = Clock::now();
  const auto open_by = start + (t.end - start) / 2;
  std::vector<WebSocket> sockets(kSockets);
  std::vector<bool> sent(kSockets, false);
  std::vector<pollfd> polls;
  long no_socket = 0;
  for (WebSocket& ws : sockets) {
    ws.socket = start_connect(t.port);
    if (!ws.socket) ++no_socket;
  }
  const std::string request = upgrade_request(t.port, {});
  // Until half the window: finish the connects, send the upgrades, read the answers; after that
  // keep reading (and dropping) what arrives, so that it is the descriptors, not a slow reader.
  std::string same_address = "not tried";
  std::string other_address = "not tried";
  bool tried = false;
  while (Clock::now() < t.end) {
    if (!tried && Clock::now() >= open_by) {
      tried = true;
      same_address =
          describe_upgrade(open_websocket(t.port, Clock::now() + milliseconds(3000)).status);
      other_address = describe_upgrade(
          open_websocket(t.port, Clock::now() + milliseconds(3000), {}, "127.0.0.2").status);
    }
    polls.clear();
    std::vector<int> index;
    for (int i = 0; i < kSockets; ++i) {
      if (!sockets[i].socket) continue;
      polls.push_back({sockets[i].socket.fd(), static_cast<short>(sent[i] ? POLLIN : POLLOUT), 0});
      index.push_back(i);
    }
    if (polls.empty()) {
      std::this_thread::sleep_for(milliseconds(50));
      continue;
    }
    const int n = ::poll(polls.data(), polls.size(), std::min(remaining_ms(t.end), 100));
    if (n <= 0) continue;
    for (std::size_t k = 0; k < polls.size(); ++k) {
      WebSocket& ws = sockets[static_cast<std::size_t>(index[k])];
      const int i = index[k];
      if (polls[k].revents == 0) continue;
      if (!sent[i]) {
        int error = 0;
        socklen_t len = sizeof error;
        ::getsockopt(ws.socket.fd(), SOL_SOCKET, SO_ERROR, &error, &len);
        if (error != 0 || !send_all(ws.socket.fd(), request, Clock::now() + milliseconds(100))) {
          ws.socket.reset();
          ws.status = -2;
          continue;
        }
        sent[i] = true;
        continue;
      }
      char data[16 * 1024];
      const ssize_t got = ::recv(ws.socket.fd(), data, sizeof data, MSG_DONTWAIT);
      if (got == 0 || (got < 0 && errno != EAGAIN && errno != EWOULDBLOCK)) {
        ws.socket.reset();
        if (ws.status == 0) ws.status = -1;
        continue;
      }
      if (got > 0 && ws.status == 0) {
        ws.in.append(data, static_cast<std::size_t>(got));
        ws.status = take_status(ws.in);
        ws.in.clear();
      }
    }
  }
  std::map<int, long> outcome;
  for (const WebSocket& ws : sockets) ++outcome[ws.status];
  const auto count = [&](int status) { return outcome.contains(status) ? outcome[status] : 0L; };
  long refused = 0;
  for (const auto& [status, k] : outcome) {
    if (status > 0 && status != 101) refused += k;
  }
  return text_of(
      "%ld/%d upgraded (%ld refused, %ld closed, %ld unanswered); new viewer: %s, from "
      "127.0.0.2: %s",
      count(101), kSockets, refused, count(-1) + count(-2) + no_socket, count(0),
      same_address.c_str(), other_address.c_str());
}

std::string refused_flood(const Target& t) {
  std::optional<WebSocket> ws = coach(t.port, std::min(t.end, Clock::now() + milliseconds(3000)));
  if (!ws) return "coach could not connect and auth";
  const std::string frame =
      client_frame(R"({"type":"force_play","play":")" + std::string(60000, 'x') + R"("})");
  const auto start = Clock::now();
  const PumpResult result = pump(
      *ws, [&] { return frame; }, 1L << 40, 64, t.end);
  const double length = seconds_since(start);
  return text_of("%.0f sent/s, %.0f refusals/s%s", static_cast<double>(result.sent) / length,
                 static_cast<double>(result.replies) / length,
                 result.closed ? ", closed by server" : "");
}

std::string auth_guessing(const Target& t) {
  WebSocket ws = open_websocket(t.port, std::min(t.end, Clock::now() + milliseconds(3000)));
  if (ws.status != 101) return "no WebSocket: " + describe_upgrade(ws.status);
  std::mt19937_64 random(7);
  const auto next = [&] {
    const std::string token = text_of("%016llx%016llx", static_cast<unsigned long long>(random()),
                                      static_cast<unsigned long long>(random()));
    return client_frame(R"({"type":"auth","token":")" + token + R"("})");
  };
  const auto start = Clock::now();
  const PumpResult result = pump(ws, next, 1L << 40, 1000, t.end);
  const double length = seconds_since(start);
  // The first reply is the hello sent on connecting.
  return text_of("%.0f guesses/s answered (%ld sent)%s",
                 static_cast<double>(std::max(0L, result.replies - 1)) / length, result.sent,
                 result.closed ? ", closed by server" : "");
}

std::string cross_origin(const Target& t) {
  const auto deadline = Clock::now() + milliseconds(3000);
  const int evil = open_websocket(t.port, deadline, "http://evil.example").status;
  const int own =
      open_websocket(t.port, deadline, "http://127.0.0.1:" + std::to_string(t.port)).status;
  std::this_thread::sleep_until(t.end);
  return "evil.example: " + describe_upgrade(evil) + (evil == 101 ? " (accepted)" : " (refused)") +
         "; own origin: " + describe_upgrade(own);
}

struct Attack {
  std::string name;
  std::function<std::string(const Target&)> run;
  rlim_t nofile = 0;  // the server's descriptor limit, 0: inherited
};

// --- one row ----------------------------------------------------------------------------------

struct Row {
  std::string attack;
  int huddle = 0;
  std::string error;  // the server did not start, or the viewer could not connect
  double base_fps = 0;
  Viewer::Window during;
  double rss_mb = 0;
  double hwm_mb = 0;
  double base_cpu = 0;
  double cpu = 0;
  std::string alive;
  std::string get_root;
  std::string viewer;
  std::string figure;
};

Row run_row(const Attack& attack, const std::string& huddle, int index, double baseline_s,
            double window_s) {
  Row row;
  row.attack = attack.name;
  row.huddle = index;
  // The system's temporary folder ($TMPDIR or its default), a folder of this row's own.
  std::string dir_template = (fs::temp_directory_path() / "attack_bench.XXXXXX").string();
  if (::mkdtemp(dir_template.data()) == nullptr) {
    row.error = "mkdtemp failed";
    return row;
  }
  const fs::path dir = dir_template;
  {
    const int port = free_port();
    ServerProcess server(huddle, dir, port, attack.nofile);
    // Compiling the playbooks takes a moment: wait for the port to answer.
    const auto ready_by = Clock::now() + std::chrono::seconds(30);
    bool ready = false;
    while (!ready && Clock::now() < ready_by && server.running()) {
      ready = static_cast<bool>(connect_to(port, Clock::now() + milliseconds(200)));
      if (!ready) std::this_thread::sleep_for(milliseconds(100));
    }
    if (!ready) {
      row.error = "server did not start: " + server.alive();
    } else {
      Viewer viewer(port);
      if (!viewer.open()) {
        row.error = "the viewer could not connect";
      } else {
        viewer.start_window();
        const std::optional<double> quiet_cpu = cpu_seconds(server.pid());
        const auto quiet_start = Clock::now();
        std::this_thread::sleep_for(std::chrono::duration<double>(baseline_s));
        row.base_fps = viewer.end_window().fps;
        if (const auto cpu = cpu_seconds(server.pid()); cpu && quiet_cpu) {
          row.base_cpu = 100.0 * (*cpu - *quiet_cpu) / seconds_since(quiet_start);
        }

        const auto to_duration = [](double s) {
          return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
        };
        Target target{port, Clock::now() + to_duration(window_s)};
        viewer.start_window();
        const std::optional<double> cpu_start = cpu_seconds(server.pid());
        const auto start = Clock::now();
        std::atomic<bool> finished{false};
        std::thread attacker([&] {
          row.figure = attack.run(target);
          finished = true;
        });
        long rss_kib = 0;
        std::optional<double> cpu_end = cpu_start;
        while (Clock::now() < target.end) {
          rss_kib = std::max(rss_kib, status_kib(server.pid(), "VmRSS"));
          if (const auto cpu = cpu_seconds(server.pid())) cpu_end = cpu;
          std::this_thread::sleep_for(milliseconds(100));
        }
        if (const auto cpu = cpu_seconds(server.pid())) cpu_end = cpu;
        row.during = viewer.end_window();
        row.hwm_mb = static_cast<double>(status_kib(server.pid(), "VmHWM")) / 1024.0;
        row.rss_mb = static_cast<double>(rss_kib) / 1024.0;
        if (cpu_start && cpu_end) row.cpu = 100.0 * (*cpu_end - *cpu_start) / seconds_since(start);
        attacker.join();  // each attack returns within a few seconds of the window's end
        row.alive = server.alive();
        row.get_root =
            row.alive == "yes"
                ? http_status(port,
                              "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n", 5.0)
                : "-";
        row.viewer = viewer.open() ? "open" : "closed";
      }
    }
    server.stop();
  }
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  return row;
}

void print_table(const std::vector<Row>& rows) {
  std::printf("\n%-14s %2s %8s %8s %7s %9s %7s %7s %8s %6s %-14s %-10s %-7s %s\n", "attack", "#",
              "base fps", "atk fps", "max gap", "view KB/s", "RSS MB", "HWM MB", "base CPU",
              "CPU %", "alive", "GET /", "viewer", "figure");
  for (const Row& r : rows) {
    if (!r.error.empty()) {
      std::printf("%-14s %2d %s\n", r.attack.c_str(), r.huddle, r.error.c_str());
      continue;
    }
    std::printf("%-14s %2d %8.1f %8.1f %7.2f %9.1f %7.0f %7.0f %8.0f %6.0f %-14s %-10s %-7s %s\n",
                r.attack.c_str(), r.huddle, r.base_fps, r.during.fps, r.during.max_gap,
                r.during.kb_per_s, r.rss_mb, r.hwm_mb, r.base_cpu, r.cpu, r.alive.c_str(),
                r.get_root.c_str(), r.viewer.c_str(), r.figure.c_str());
  }
}

[[noreturn]] void usage() {
  std::fprintf(stderr,
               "usage: attack_bench --huddle PATH [--huddle PATH …] [--attack NAME …] "
               "[--window S] [--baseline S]\n"
               "attacks: bad-utf8-path upload-flood fd-exhaustion refused-flood auth-guessing "
               "cross-origin\n");
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Attack> attacks = {
      {"bad-utf8-path", bad_utf8_path},       {"upload-flood", upload_flood},
      {"fd-exhaustion", fd_exhaustion, 1024}, {"refused-flood", refused_flood},
      {"auth-guessing", auth_guessing},       {"cross-origin", cross_origin}};
  std::vector<std::string> huddles;
  std::vector<std::string> chosen;
  double window_s = 5;
  double baseline_s = 2;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) usage();
    if (arg == "--huddle") {
      huddles.push_back(fs::absolute(argv[++i]).string());
    } else if (arg == "--attack") {
      chosen.push_back(argv[++i]);
    } else if (arg == "--window") {
      window_s = std::atof(argv[++i]);
    } else if (arg == "--baseline") {
      baseline_s = std::atof(argv[++i]);
    } else {
      usage();
    }
  }
  if (huddles.empty() || window_s <= 0 || baseline_s <= 0) usage();
  for (const std::string& name : chosen) {
    if (std::none_of(attacks.begin(), attacks.end(),
                     [&](const Attack& a) { return a.name == name; })) {
      usage();
    }
  }
  for (const std::string& huddle : huddles) {
    if (::access(huddle.c_str(), X_OK) != 0) {
      std::fprintf(stderr, "attack_bench: %s is not an executable\n", huddle.c_str());
      return 2;
    }
  }

  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // fd-exhaustion opens 1000 sockets here, more than the usual soft limit of 1024 leaves.
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) == 0) {
    limit.rlim_cur = limit.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &limit);
  }

  std::printf("state frames expected: %.0f per second; window %.1f s after a %.1f s baseline\n",
              kRate, window_s, baseline_s);
  for (std::size_t i = 0; i < huddles.size(); ++i) {
    std::printf("  #%zu %s\n", i + 1, huddles[i].c_str());
  }
  std::fflush(stdout);
  std::vector<Row> rows;
  for (const Attack& attack : attacks) {
    if (!chosen.empty() && std::find(chosen.begin(), chosen.end(), attack.name) == chosen.end()) {
      continue;
    }
    for (std::size_t i = 0; i < huddles.size(); ++i) {
      std::fprintf(stderr, "attack_bench: %s against #%zu\n", attack.name.c_str(), i + 1);
      rows.push_back(run_row(attack, huddles[i], static_cast<int>(i + 1), baseline_s, window_s));
    }
  }
  print_table(rows);
  return 0;
}
