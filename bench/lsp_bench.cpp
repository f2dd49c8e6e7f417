// How long an editor waits for diagnostics after an edit (release preset):
//   cmake --build --preset release --target huddle lsp_bench
//   build/release/bench/lsp_bench build/release/huddle [EDITS]
// Target: under 50 ms from a keystroke to publishDiagnostics for each playbook in plays/.
//
// Starts the real `huddle lsp` as a child on two pipes, opens each shipped playbook and sends
// EDITS (default 100) full-text changes, each one character away from the last (a comment's
// character toggled, so the file stays valid and every edit is compiled again). The time
// measured is from writing the didChange to reading the publishDiagnostics it causes: what the
// user sees, the server's debounce (lsp/server.h, kDebounce) included. Each change is sent
// alone and answered before the next, so no edit is merged into another by the debounce. For
// comparison, the same text's analysis in this process (compiler::analyze_text) is timed too:
// the compiler's share of the latency.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/compile.h"
#include "lsp/server.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

class Child {
 public:
  explicit Child(const char* huddle) {
    int to_child[2];
    int from_child[2];
    if (pipe(to_child) != 0 || pipe(from_child) != 0) throw std::runtime_error("pipe");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(to_child[0], 0);
      dup2(from_child[1], 1);
      close(to_child[1]);
      close(from_child[0]);
      execl(huddle, huddle, "lsp", static_cast<char*>(nullptr));
      _exit(127);
    }
    close(to_child[0]);
    close(from_child[1]);
    in_ = to_child[1];
    out_ = from_child[0];
  }
  ~Child() {
    close(in_);  // the end of its input ends the server
    int status = 0;
    waitpid(pid_, &status, 0);
  }

  void send(const std::string& content) {
    const std::string frame =
        "Content-Length: " + std::to_string(content.size()) + "\r\n\r\n" + content;
    std::string_view rest = frame;
    while (!rest.empty()) {
      const ssize_t n = write(in_, rest.data(), rest.size());
      if (n <= 0) throw std::runtime_error("the server stopped reading");
      rest.remove_prefix(static_cast<std::size_t>(n));
    }
  }

  // The next message's content (blocking, at most 10 s).
  std::string receive() {
    for (;;) {
      const std::size_t end = buffer_.find("\r\n\r\n");
      if (end != std::string::npos) {
        const std::size_t at = buffer_.find("Content-Length: ");
        const std::size_t length = std::stoul(buffer_.substr(at + 16, end - at - 16));
        if (buffer_.size() >= end + 4 + length) {
          std::string content = buffer_.substr(end + 4, length);
          buffer_.erase(0, end + 4 + length);
          return content;
        }
      }
      pollfd fds{out_, POLLIN, 0};
      if (poll(&fds, 1, 10000) <= 0) throw std::runtime_error("no answer from the server in 10 s");
      char chunk[65536];
      const ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) throw std::runtime_error("the server closed its output");
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  std::string receive_diagnostics() {
    for (;;) {
      std::string message = receive();
      if (message.find("textDocument/publishDiagnostics") != std::string::npos) return message;
    }
  }

 private:
  pid_t pid_ = -1;
  int in_ = -1;
  int out_ = -1;
  std::string buffer_;
};

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

struct Figures {
  double median, p95, max;
};

Figures figures(std::vector<double> samples) {
  std::sort(samples.begin(), samples.end());
  const auto at = [&](double q) {
    return samples[std::min(samples.size() - 1,
                            static_cast<std::size_t>(q * static_cast<double>(samples.size())))];
  };
  return {at(0.5), at(0.95), samples.back()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: lsp_bench HUDDLE [EDITS]\n");
    return 2;
  }
  const int edits = argc > 2 ? std::stoi(argv[2]) : 100;
  signal(SIGPIPE, SIG_IGN);
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(HUDDLE_SOURCE_DIR) / "plays")) {
    if (entry.path().extension() == ".play") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());

  Child server(argv[1]);
  server.send(
      R"({"jsonrpc":"2.0","id":1,"method":"initialize","params":{"processId":null,"rootUri":null,"capabilities":{}}})");
  server.receive();
  server.send(R"({"jsonrpc":"2.0","method":"initialized","params":{}})");

  std::printf(
      "%d edits per playbook; ms from didChange to publishDiagnostics (debounce %lld ms "
      "included), and the analysis alone in-process\n\n",
      edits, static_cast<long long>(huddle::lsp::kDebounce.count()));
  std::printf("%-30s %6s %8s %8s %8s %10s\n", "playbook", "lines", "median", "p95", "max",
              "analysis");
  double worst = 0;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream read;
    read << in.rdbuf();
    const std::string text = read.str() + "\n# edit x\n";
    const std::string uri = "file://" + file.string();
    server.send(
        R"({"jsonrpc":"2.0","method":"textDocument/didOpen","params":{"textDocument":{"uri":)" +
        json_string(uri) + R"(,"languageId":"huddle-playbook","version":0,"text":)" +
        json_string(text) + "}}}");
    server.receive_diagnostics();

    std::vector<double> latency;
    std::vector<double> analysis;
    for (int k = 1; k <= edits; ++k) {
      std::string edited = text;
      edited[edited.size() - 2] = k % 2 == 0 ? 'x' : 'y';  // one keystroke in the last comment
      const std::string change =
          R"({"jsonrpc":"2.0","method":"textDocument/didChange","params":{"textDocument":{"uri":)" +
          json_string(uri) + R"(,"version":)" + std::to_string(k) +
          R"(},"contentChanges":[{"text":)" + json_string(edited) + "}]}}";
      const Clock::time_point sent = Clock::now();
      server.send(change);
      const std::string published = server.receive_diagnostics();
      latency.push_back(ms(Clock::now() - sent));
      if (published.find("\"error\"") != std::string::npos) {
        std::fprintf(stderr, "%s: unexpected error diagnostics\n", file.filename().c_str());
      }
      const Clock::time_point start = Clock::now();
      const auto analysed = huddle::compiler::analyze_text(uri, edited);
      analysis.push_back(ms(Clock::now() - start));
    }
    const Figures l = figures(latency);
    const Figures a = figures(analysis);
    worst = std::max(worst, l.max);
    std::printf("%-30s %6zu %8.2f %8.2f %8.2f %10.2f\n", file.filename().c_str(),
                static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), l.median,
                l.p95, l.max, a.median);
  }
  std::printf("\nworst edit -> diagnostics: %.2f ms (target: under 50 ms)\n", worst);
  return 0;
}
