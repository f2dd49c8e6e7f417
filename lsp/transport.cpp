// `huddle lsp`'s I/O: the protocol's framing (`Content-Length: N` headers, then N bytes) on two
// file descriptors, one thread, and the debounce of diagnostics with poll(2): after a change,
// diagnostics go out once no message has come for kDebounce (or kMaxDelay after the first
// pending change, so that a client that never pauses still gets them).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "compiler/prelude.h"
#include "lsp/server.h"

namespace huddle::lsp {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::chrono::milliseconds kMaxDelay{50};
// A message larger than this is read and dropped: four times the compiler's largest file,
// room for JSON's escapes.
constexpr std::size_t kMaxContent = 16u << 20;
constexpr std::size_t kMaxHeader = 8u << 10;

bool write_all(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

bool send(int fd, const std::string& content) {
  return write_all(fd, "Content-Length: " + std::to_string(content.size()) + "\r\n\r\n" + content);
}

// What the next frame of `buffer` is, once it is there whole.
struct Frame {
  enum class Kind { Incomplete, Message, Unreadable } kind = Kind::Incomplete;
  std::string content;  // Message: the content; Unreadable: why
};

// Takes one frame off the front of `buffer`. `skip` counts the bytes of an oversized message
// still to drop.
Frame next_frame(std::string& buffer, std::size_t& skip) {
  if (skip > 0) {
    const std::size_t n = std::min(skip, buffer.size());
    buffer.erase(0, n);
    skip -= n;
    if (skip > 0) return {};
  }
  const std::size_t end = buffer.find("\r\n\r\n");
  if (end == std::string::npos) {
    if (buffer.size() <= kMaxHeader) return {};
    buffer.clear();
    return {Frame::Kind::Unreadable, "a header longer than 8 KiB: dropped"};
  }
  std::optional<std::size_t> length;
  std::istringstream header(buffer.substr(0, end));
  for (std::string line; std::getline(header, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name != "content-length") continue;
    const std::string value = line.substr(colon + 1);
    const std::size_t digits = value.find_first_of("0123456789");
    if (digits == std::string::npos ||
        value.find_first_not_of(" \t0123456789") != std::string::npos ||
        value.size() - digits > 12) {
      break;
    }
    length = std::stoull(value.substr(digits));
  }
  if (!length) {
    buffer.erase(0, end + 4);
    return {Frame::Kind::Unreadable, "a header without a valid Content-Length: dropped"};
  }
  if (*length > kMaxContent) {
    buffer.erase(0, end + 4);
    skip = *length;
    return {Frame::Kind::Unreadable, "a message larger than 16 MiB: dropped"};
  }
  if (buffer.size() < end + 4 + *length) return {};
  Frame frame{Frame::Kind::Message, buffer.substr(end + 4, *length)};
  buffer.erase(0, end + 4 + *length);
  return frame;
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

// Writes the prelude, read-only, to a folder named after its content (so that two versions of
// huddle never overwrite each other's) and returns the file's path. The editor opens it there.
std::string write_prelude(const std::string& dir) {
  const std::string_view text = compiler::prelude_text();
  char name[64];
  std::snprintf(name, sizeof name, "/huddle-%u-prelude-%016llx", static_cast<unsigned>(::getuid()),
                static_cast<unsigned long long>(fnv1a(text)));
  const std::string folder = dir + name;
  const std::string path = folder + "/prelude.play";
  ::mkdir(folder.c_str(), 0755);
  std::ifstream existing(path, std::ios::binary);
  std::ostringstream have;
  have << existing.rdbuf();
  if (existing && have.str() == text) return path;
  const std::string temporary = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
  }
  ::chmod(temporary.c_str(), 0444);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::fprintf(stderr, "huddle lsp: cannot write the prelude to %s\n", path.c_str());
    std::remove(temporary.c_str());
  }
  return path;
}

}  // namespace

int run_stdio(int in, int out, const std::string& prelude_dir,
              const diag::WarningPolicy& warnings) {
  ::signal(SIGPIPE, SIG_IGN);  // a client gone away is an error from write, not a signal
  Server server(file_uri(write_prelude(prelude_dir)), warnings);
  std::string buffer;
  std::size_t skip = 0;
  std::optional<Clock::time_point> pending_since;
  char chunk[64 * 1024];
  for (;;) {
    for (Frame frame = next_frame(buffer, skip); frame.kind != Frame::Kind::Incomplete;
         frame = next_frame(buffer, skip)) {
      std::vector<std::string> replies;
      if (frame.kind == Frame::Kind::Unreadable) {
        replies.push_back(server.unreadable_frame(frame.content));
      } else {
        replies = server.receive(frame.content);
      }
      for (const std::string& reply : replies) {
        if (!send(out, reply)) return 1;
      }
      if (server.exited()) return server.exit_code();
    }
    if (server.has_pending() && !pending_since) pending_since = Clock::now();

    int timeout = -1;  // nothing to publish: wait for the client
    if (pending_since) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          kMaxDelay - (Clock::now() - *pending_since));
      timeout = static_cast<int>(std::clamp(left, std::chrono::milliseconds(0), kDebounce).count());
    }
    pollfd fds{in, POLLIN, 0};
    const int ready = timeout == 0 ? 0 : ::poll(&fds, 1, timeout);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) {  // quiet for the debounce (or pending for too long): publish
      for (const std::string& message : server.publish_pending()) {
        if (!send(out, message)) return 1;
      }
      pending_since.reset();
      continue;
    }
    const ssize_t n = ::read(in, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return server.exit_code();  // the client closed our input
    buffer.append(chunk, static_cast<std::size_t>(n));
  }
}

}  // namespace huddle::lsp
