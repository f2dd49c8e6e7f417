#include "server/routes.h"

#include <algorithm>
#include <boost/beast/websocket/rfc6455.hpp>
#include <cctype>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "server/protocol.h"

namespace huddle::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace fs = std::filesystem;

namespace {

// The viewer loads only its own files and talks only to its own server; nothing may frame it.
// 'self' covers the WebSocket of the same host (CSP 3), data: the page's empty icon.
constexpr std::string_view kContentSecurityPolicy =
    "default-src 'self'; img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

// The longest piece of a request path quoted back in an error (a path can be 8 KiB).
constexpr std::size_t kQuotedPathBytes = 200;

beast::string_view view(std::string_view text) { return {text.data(), text.size()}; }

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

template <class Body>
void set_common_headers(http::response<Body>& response, bool api) {
  response.set(http::field::server, "huddle");
  response.set("X-Content-Type-Options", "nosniff");
  response.set("X-Frame-Options", "DENY");
  response.set("Content-Security-Policy", view(kContentSecurityPolicy));
  response.set("Referrer-Policy", "no-referrer");
  // The API's answers change with every tick and may name a coach's playbook: never stored.
  response.set(http::field::cache_control, api ? "no-store" : "no-cache");
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// The path of a request target, percent-decoded; nullopt when malformed. The bytes may be any:
// every message that quotes them is serialised with U+FFFD for what is not UTF-8 (protocol.cpp).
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

std::string excerpt(std::string_view path) {
  if (path.size() <= kQuotedPathBytes) return std::string(path);
  return std::string(path.substr(0, kQuotedPathBytes)) + "…";
}

// Whether `canonical` lies under `root` (both canonical).
bool inside(const fs::path& root, const fs::path& canonical) {
  const auto mismatch = std::mismatch(root.begin(), root.end(), canonical.begin(), canonical.end());
  return mismatch.first == root.end();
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
  if (!inside(root, canonical)) return std::nullopt;  // a symbolic link out of the root too
  if (!fs::is_regular_file(canonical, ec)) return std::nullopt;
  return canonical;
}

bool valid_log_name(std::string_view name) {
  if (name.empty() || name.front() == '.' || !name.ends_with(".jsonl")) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
  });
}

// A log the server wrote: a regular file in the log folder itself, not a symbolic link (which
// could lead anywhere on the machine).
bool is_log_file(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  return valid_log_name(name) &&
         fs::symlink_status(dir / name, ec).type() == fs::file_type::regular;
}

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Whether a page of `origin` may open the WebSocket of a server reached as `host`: no Origin
// (not a browser), the server's own (same host and port), or one of --allow-origin's. A browser
// always sends Origin on a WebSocket upgrade, so another site's page is refused.
bool origin_allowed(const Context& context, std::string_view origin, std::string_view host) {
  if (origin.empty()) return true;
  const std::string o = lower(origin);
  if (std::find(context.allowed_origins.begin(), context.allowed_origins.end(), o) !=
      context.allowed_origins.end()) {
    return true;
  }
  const std::size_t scheme_end = o.find("://");
  if (scheme_end == std::string::npos) return false;  // "null" and the like
  const std::string scheme = o.substr(0, scheme_end);
  if (scheme != "http" && scheme != "https") return false;
  return !host.empty() && o.substr(scheme_end + 3) == lower(host);
}

}  // namespace

StringResponse error_response(http::status status, std::string_view message, unsigned version,
                              bool keep_alive) {
  StringResponse response{status, version};
  set_common_headers(response, true);
  response.set(http::field::content_type, "application/json");
  response.keep_alive(keep_alive);
  response.body() = protocol::http_error(message);
  response.prepare_payload();
  return response;
}

Routed route(const Context& context, const HttpRequest& request) {
  const unsigned version = request.version();
  const bool keep_alive = request.keep_alive();
  const bool head = request.method() == http::verb::head;
  const bool get = request.method() == http::verb::get || head;

  // HEAD: GET's headers, Content-Length included, and no body.
  const auto finish = [&](StringResponse response) -> Routed {
    response.keep_alive(keep_alive);
    response.prepare_payload();
    if (head) response.body().clear();  // the length stays GET's
    return response;
  };
  const auto error = [&](http::status status, std::string_view message) {
    return finish(error_response(status, message, version, keep_alive));
  };
  const auto json = [&](std::string body) {
    StringResponse response{http::status::ok, version};
    set_common_headers(response, true);
    response.set(http::field::content_type, "application/json");
    response.body() = std::move(body);
    return finish(std::move(response));
  };
  const auto file = [&](const fs::path& path, std::string_view type, bool api) -> Routed {
    http::file_body::value_type body;
    beast::error_code ec;
    body.open(path.c_str(), beast::file_mode::scan, ec);
    if (ec) return error(http::status::not_found, "no such file");
    const auto size = body.size();
    if (head) {
      StringResponse response{http::status::ok, version};
      set_common_headers(response, api);
      response.set(http::field::content_type, view(type));
      response.keep_alive(keep_alive);
      response.content_length(size);
      return response;
    }
    FileResponse response{std::piecewise_construct, std::make_tuple(std::move(body)),
                          std::make_tuple(http::status::ok, version)};
    set_common_headers(response, api);
    response.set(http::field::content_type, view(type));
    response.content_length(size);
    response.keep_alive(keep_alive);
    return response;
  };

  const std::optional<std::string> decoded =
      decode_path(std::string_view(request.target().data(), request.target().size()));
  if (!decoded) return error(http::status::bad_request, "malformed request target");
  const std::string& path = *decoded;

  if (path == "/ws") {
    if (!get) return error(http::status::method_not_allowed, "/ws takes GET with an upgrade");
    if (!beast::websocket::is_upgrade(request)) {
      return error(http::status::not_found, "/ws is the WebSocket: GET it with Upgrade: websocket");
    }
    const std::string_view origin(request[http::field::origin].data(),
                                  request[http::field::origin].size());
    const std::string_view host(request[http::field::host].data(),
                                request[http::field::host].size());
    if (!origin_allowed(context, origin, host)) {
      return error(http::status::forbidden,
                   "a page of " + excerpt(origin) +
                       " may not open this server's WebSocket (start huddle serve with "
                       "--allow-origin " +
                       excerpt(origin) + " to allow it)");
    }
    const std::size_t viewers = context.limits.viewers();
    if (viewers > 0 && context.hub.size() >= viewers) {
      return error(
          http::status::service_unavailable,
          "the server has its most viewers (" + std::to_string(viewers) + "); try again later");
    }
    return UpgradeToWebSocket{};
  }
  if (path.starts_with("/api/")) {
    const std::string_view api = std::string_view(path).substr(5);
    const bool known = api == "match" || api == "playbooks/home" || api == "playbooks/away" ||
                       api == "logs" || (api.starts_with("logs/") && api.size() > 5);
    if (!known) return error(http::status::not_found, "no such API: " + excerpt(path));
    if (!get) return error(http::status::method_not_allowed, excerpt(path) + " takes GET only");
    if (api == "match") return json(context.board.match_info());
    if (api.starts_with("playbooks/")) {
      const int team = api == "playbooks/home" ? 0 : 1;
      const auto [source, name] = context.board.playbook(team);
      return json(protocol::playbook_json(team, source, name));
    }
    if (api == "logs") {
      std::vector<protocol::LogFile> logs;
      std::error_code ec;
      for (const auto& entry : fs::directory_iterator(context.log_dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (!is_log_file(context.log_dir, name)) continue;
        std::error_code size_ec;
        const auto bytes = entry.file_size(size_ec);
        if (size_ec) continue;
        logs.push_back({name, static_cast<std::uint64_t>(bytes)});
      }
      std::sort(logs.begin(), logs.end(),
                [](const auto& a, const auto& b) { return a.name < b.name; });
      return json(protocol::logs_json(logs));
    }
    const std::string name(api.substr(5));
    if (!is_log_file(context.log_dir, name)) {
      return error(http::status::not_found, "no log " + excerpt(name));
    }
    return file(context.log_dir / name, "application/x-ndjson", true);
  }
  const std::optional<fs::path> found = static_file(context.web_root, path);
  if (!found) return error(http::status::not_found, "not found: " + excerpt(path));
  if (!get) return error(http::status::method_not_allowed, excerpt(path) + " takes GET only");
  return file(*found, content_type(*found), false);
}

}  // namespace huddle::server
