#include "server/http_session.h"

#include <algorithm>
#include <boost/asio/dispatch.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <system_error>
#include <vector>

#include "server/protocol.h"
#include "server/websocket_session.h"

namespace huddle::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kBodyLimit = 8 * 1024;
constexpr auto kTimeout = std::chrono::seconds(30);

std::string_view content_type(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json" || ext == ".map") return "application/json";
  if (ext == ".jsonl") return "application/x-ndjson";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".gif") return "image/gif";
  if (ext == ".ico") return "image/x-icon";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".woff2") return "font/woff2";
  if (ext == ".woff") return "font/woff";
  if (ext == ".txt" || ext == ".play" || ext == ".md") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The path of a request target, percent-decoded; nullopt when malformed.
std::optional<std::string> decode_path(std::string_view target) {
  target = target.substr(0, target.find_first_of("?#"));
  std::string path;
  for (std::size_t i = 0; i < target.size(); ++i) {
    if (target[i] != '%') {
      path.push_back(target[i]);
      continue;
    }
    if (i + 2 >= target.size()) return std::nullopt;
    const int hi = hex_digit(target[i + 1]);
    const int lo = hex_digit(target[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    path.push_back(static_cast<char>(hi * 16 + lo));
    i += 2;
  }
  if (path.empty() || path.front() != '/') return std::nullopt;
  return path;
}

// The file under `root` that `path` names, or nullopt when it leaves the root or names no file.
std::optional<fs::path> static_file(const fs::path& root, const std::string& path) {
  if (path.find('\0') != std::string::npos || path.find('\\') != std::string::npos) {
    return std::nullopt;
  }
  fs::path relative;
  std::size_t start = 1;
  while (start <= path.size()) {
    const std::size_t end = std::min(path.find('/', start), path.size());
    const std::string segment = path.substr(start, end - start);
    if (segment == "..") return std::nullopt;
    if (!segment.empty() && segment != ".") relative /= segment;
    start = end + 1;
  }
  std::error_code ec;
  fs::path file = root / relative;
  if (fs::is_directory(file, ec)) file /= "index.html";
  const fs::path canonical = fs::weakly_canonical(file, ec);
  if (ec) return std::nullopt;
  // A symbolic link out of the root is refused too.
  const auto mismatch = std::mismatch(root.begin(), root.end(), canonical.begin(), canonical.end());
  if (mismatch.first != root.end()) return std::nullopt;
  if (!fs::is_regular_file(canonical, ec)) return std::nullopt;
  return canonical;
}

beast::string_view view(std::string_view text) { return {text.data(), text.size()}; }

bool valid_log_name(std::string_view name) {
  if (name.empty() || name.front() == '.' || !name.ends_with(".jsonl")) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
  });
}

}  // namespace

HttpSession::HttpSession(net::ip::tcp::socket&& socket, Context& context, std::size_t lane)
    : stream_(std::move(socket)), context_(context), lane_(lane) {}

void HttpSession::run() {
  net::dispatch(stream_.get_executor(),
                beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
}

void HttpSession::fail(beast::error_code ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == http::error::end_of_stream ||
      ec == beast::error::timeout || ec == net::error::connection_reset || ec == net::error::eof ||
      ec == net::error::broken_pipe) {
    return;
  }
  std::fprintf(stderr, "huddle serve: http %s: %s\n", what, ec.message().c_str());
}

void HttpSession::do_read() {
  parser_.emplace();
  parser_->body_limit(kBodyLimit);
  stream_.expires_after(kTimeout);
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == http::error::end_of_stream) return do_close();
  if (ec) return fail(ec, "read");
  handle(parser_->release());
}

template <class Body>
void HttpSession::send(http::response<Body>&& response) {
  auto message = std::make_shared<http::response<Body>>(std::move(response));
  response_ = message;
  http::async_write(
      stream_, *message,
      beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), message->need_eof()));
}

void HttpSession::on_write(bool close, beast::error_code ec, std::size_t) {
  if (ec) return fail(ec, "write");
  response_.reset();
  if (close) return do_close();
  do_read();
}

void HttpSession::do_close() {
  beast::error_code ec;
  stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
}

void HttpSession::handle(Request&& request) {
  const unsigned version = request.version();
  const bool keep_alive = request.keep_alive();
  const auto text = [&](http::status status, std::string body, std::string_view type) {
    http::response<http::string_body> response{status, version};
    response.set(http::field::server, "huddle");
    response.set(http::field::content_type, view(type));
    response.set(http::field::cache_control, "no-cache");
    response.keep_alive(keep_alive);
    response.body() = std::move(body);
    response.prepare_payload();
    send(std::move(response));
  };
  const auto json = [&](std::string body) {
    text(http::status::ok, std::move(body), "application/json");
  };
  const auto error = [&](http::status status, std::string_view message) {
    text(status, protocol::http_error(message), "application/json");
  };
  const auto file = [&](const fs::path& path, std::string_view type) {
    http::file_body::value_type body;
    beast::error_code ec;
    body.open(path.c_str(), beast::file_mode::scan, ec);
    if (ec) return error(http::status::not_found, "no such file");
    const auto size = body.size();
    http::response<http::file_body> response{std::piecewise_construct,
                                             std::make_tuple(std::move(body)),
                                             std::make_tuple(http::status::ok, version)};
    response.set(http::field::server, "huddle");
    response.set(http::field::content_type, view(type));
    response.set(http::field::cache_control, "no-cache");
    response.content_length(size);
    response.keep_alive(keep_alive);
    if (request.method() == http::verb::head) {
      http::response<http::empty_body> head{http::status::ok, version};
      head.base() = response.base();
      head.content_length(size);
      return send(std::move(head));
    }
    send(std::move(response));
  };

  const std::optional<std::string> decoded =
      decode_path(std::string_view(request.target().data(), request.target().size()));
  if (!decoded) return error(http::status::bad_request, "malformed request target");
  const std::string& path = *decoded;
  const bool get = request.method() == http::verb::get || request.method() == http::verb::head;

  if (path == "/ws") {
    if (!get) return error(http::status::method_not_allowed, "/ws takes GET with an upgrade");
    if (!beast::websocket::is_upgrade(request)) {
      return error(http::status::not_found, "/ws is the WebSocket: GET it with Upgrade: websocket");
    }
    std::make_shared<WebSocketSession>(stream_.release_socket(), context_, lane_)
        ->run(std::move(request));
    return;
  }
  if (path.starts_with("/api/")) {
    const std::string_view api = std::string_view(path).substr(5);
    const bool known = api == "match" || api == "playbooks/home" || api == "playbooks/away" ||
                       api == "logs" || (api.starts_with("logs/") && api.size() > 5);
    if (!known) return error(http::status::not_found, "no such API: " + path);
    if (!get) return error(http::status::method_not_allowed, path + " takes GET only");
    if (api == "match") return json(context_.hub.match_info());
    if (api.starts_with("playbooks/")) {
      const int team = api == "playbooks/home" ? 0 : 1;
      const auto [source, name] = context_.hub.playbook(team);
      return json(protocol::playbook_json(team, source, name));
    }
    if (api == "logs") {
      std::vector<protocol::LogFile> logs;
      std::error_code ec;
      for (const auto& entry : fs::directory_iterator(context_.log_dir, ec)) {
        const std::string name = entry.path().filename().string();
        std::error_code size_ec;
        if (!valid_log_name(name) || !entry.is_regular_file(size_ec)) continue;
        const auto bytes = entry.file_size(size_ec);
        if (size_ec) continue;
        logs.push_back({name, static_cast<std::uint64_t>(bytes)});
      }
      std::sort(logs.begin(), logs.end(),
                [](const auto& a, const auto& b) { return a.name < b.name; });
      return json(protocol::logs_json(logs));
    }
    const std::string name(api.substr(5));
    std::error_code ec;
    if (!valid_log_name(name) || !fs::is_regular_file(context_.log_dir / name, ec)) {
      return error(http::status::not_found, "no log " + name);
    }
    return file(context_.log_dir / name, "application/x-ndjson");
  }
  const std::optional<fs::path> found = static_file(context_.web_root, path);
  if (!found) return error(http::status::not_found, "not found: " + path);
  if (!get) return error(http::status::method_not_allowed, path + " takes GET only");
  file(*found, content_type(*found));
}

}  // namespace huddle::server
