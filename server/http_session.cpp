#include "server/http_session.h"

#include <boost/asio/dispatch.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "server/websocket_session.h"

namespace huddle::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;

namespace {

// Inactivity, not length: renewed before every read and every piece of a response written.
constexpr auto kIdleTimeout = std::chrono::seconds(30);
// A connection over its address's limit gets this long to send the request it is refused.
constexpr auto kRefusalTimeout = std::chrono::seconds(5);

// What the parser's refusal of a request is answered with; nullopt: nothing (the peer went).
std::optional<std::pair<http::status, std::string>> parse_refusal(beast::error_code ec) {
  if (ec == http::error::header_limit) {
    return std::pair{http::status::request_header_fields_too_large,
                     "the request's headers exceed " + std::to_string(kHeaderLimit) + " bytes"};
  }
  if (ec == http::error::body_limit) {
    return std::pair{http::status::payload_too_large,
                     "the request's body exceeds " + std::to_string(kBodyLimit) + " bytes"};
  }
  if (ec.category() == beast::error_code(http::error::bad_target).category() &&
      ec != http::error::end_of_stream &&
      ec != http::error::partial_message) {
    return std::pair{http::status::bad_request, "malformed request: " + ec.message()};
  }
  return std::nullopt;
}

}  // namespace

HttpSession::HttpSession(net::ip::tcp::socket&& socket, Context& context, std::size_t lane,
                         std::shared_ptr<void> slot)
    : stream_(std::move(socket)), context_(context), lane_(lane), slot_(std::move(slot)) {}

void HttpSession::run() {
  net::dispatch(stream_.get_executor(),
                beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
}

void HttpSession::fail(beast::error_code ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == http::error::end_of_stream ||
      ec == beast::error::timeout || ec == net::error::connection_reset || ec == net::error::eof ||
      ec == net::error::broken_pipe || ec == http::error::partial_message) {
    return;
  }
  std::fprintf(stderr, "huddle serve: http %s: %s\n", what, ec.message().c_str());
}

void HttpSession::do_read() {
  parser_.emplace();
  parser_->header_limit(kHeaderLimit);
  parser_->body_limit(kBodyLimit);
  stream_.expires_after(slot_ ? kIdleTimeout : kRefusalTimeout);
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == http::error::end_of_stream) return do_close();
  if (ec) {
    if (const auto refusal = parse_refusal(ec)) {
      return send(error_response(refusal->first, refusal->second, 11, false));
    }
    return fail(ec, "read");
  }
  HttpRequest request = parser_->release();
  if (!slot_) {
    return send(error_response(http::status::service_unavailable,
                               "too many connections from your address (at most " +
                                   std::to_string(context_.limits.per_address()) + ")",
                               request.version(), false));
  }
  try {
    answer(std::move(request));
  } catch (const std::exception& e) {
    // Our bug, not the client's: this connection gets a 500 and closes; nothing else is touched.
    std::fprintf(stderr, "huddle serve: http: internal error: %s\n", e.what());
    send(error_response(http::status::internal_server_error, "internal error", 11, false));
  }
}

void HttpSession::answer(HttpRequest&& request) {
  Routed routed = route(context_, request);
  if (std::holds_alternative<UpgradeToWebSocket>(routed)) {
    std::make_shared<WebSocketSession>(stream_.release_socket(), context_, lane_, std::move(slot_))
        ->run(std::move(request));
    return;
  }
  if (auto* file = std::get_if<FileResponse>(&routed)) return send(std::move(*file));
  send(std::move(std::get<StringResponse>(routed)));
}

template <class Body>
void HttpSession::send(http::response<Body>&& response) {
  auto message = std::make_shared<http::response<Body>>(std::move(response));
  auto serializer = std::make_shared<http::serializer<false, Body>>(*message);
  const bool close = message->need_eof();
  response_ = message;
  write_some(std::move(serializer), close);
}

// A piece at a time, the timer renewed before each: a large log to a slow but steady reader is
// never cut, a reader that stops is dropped after kIdleTimeout.
template <class Body>
void HttpSession::write_some(std::shared_ptr<http::serializer<false, Body>> serializer,
                             bool close) {
  stream_.expires_after(kIdleTimeout);
  http::serializer<false, Body>& sr = *serializer;
  http::async_write_some(
      stream_, sr,
      [self = shared_from_this(), serializer = std::move(serializer), close](
          beast::error_code ec, std::size_t) mutable {
        if (!ec && !serializer->is_done()) return self->write_some(std::move(serializer), close);
        self->on_write(close, ec);
      });
}

void HttpSession::on_write(bool close, beast::error_code ec) {
  if (ec) return fail(ec, "write");
  response_.reset();
  if (close) return do_close();
  do_read();
}

void HttpSession::do_close() {
  beast::error_code ec;
  stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
}

}  // namespace huddle::server
