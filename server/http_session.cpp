#include "server/http_session.h"

#include <algorithm>
#include <boost/asio/dispatch.hpp>
#include <boost/beast/ssl.hpp>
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

constexpr int kSendBufferBytes = 256 * 1024;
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
      ec != http::error::end_of_stream && ec != http::error::partial_message) {
    return std::pair{http::status::bad_request, "malformed request: " + ec.message()};
  }
  return std::nullopt;
}

template <class Stream>
constexpr bool kTls = std::is_same_v<Stream, TlsStream>;

}  // namespace

template <class Stream>
HttpSession<Stream>::HttpSession(Stream&& stream, Context& context, std::size_t lane,
                                 std::shared_ptr<void> slot)
    : stream_(std::move(stream)), context_(context), lane_(lane), slot_(std::move(slot)) {
  // Linux wakes a writer only when half of what is queued has drained: with an autotuned 4 MB
  // buffer a slow log reader would sit seconds between wake-ups, past the idle timeout. A fixed
  // buffer keeps the wake-ups close together for every reader fast enough to be served.
  beast::error_code ignored;
  beast::get_lowest_layer(stream_).socket().set_option(
      net::socket_base::send_buffer_size(kSendBufferBytes), ignored);
}

template <class Stream>
void HttpSession<Stream>::run() {
  if constexpr (kTls<Stream>) {
    net::dispatch(stream_.get_executor(), [self = this->shared_from_this()] {
      beast::get_lowest_layer(self->stream_).expires_after(self->context_.http_idle_timeout);
      self->stream_.async_handshake(net::ssl::stream_base::server,
                                    beast::bind_front_handler(&HttpSession::on_handshake, self));
    });
  } else {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::do_read, this->shared_from_this()));
  }
}

template <class Stream>
void HttpSession<Stream>::on_handshake(beast::error_code ec) {
  if (ec) return;  // not TLS, a bad certificate check, a scanner: nothing to answer
  do_read();
}

template <class Stream>
void HttpSession<Stream>::fail(beast::error_code ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == http::error::end_of_stream ||
      ec == beast::error::timeout || ec == net::error::connection_reset || ec == net::error::eof ||
      ec == net::error::broken_pipe || ec == http::error::partial_message) {
    return;
  }
  std::fprintf(stderr, "huddle serve: http %s: %s\n", what, ec.message().c_str());
}

template <class Stream>
void HttpSession<Stream>::do_read() {
  parser_.emplace();
  parser_->header_limit(kHeaderLimit);
  parser_->body_limit(kBodyLimit);
  beast::get_lowest_layer(stream_).expires_after(
      slot_ ? context_.http_idle_timeout
            : std::min<std::chrono::milliseconds>(context_.http_idle_timeout, kRefusalTimeout));
  http::async_read(stream_, buffer_, *parser_,
                   beast::bind_front_handler(&HttpSession::on_read, this->shared_from_this()));
}

template <class Stream>
void HttpSession<Stream>::on_read(beast::error_code ec, std::size_t) {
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

template <class Stream>
void HttpSession<Stream>::answer(HttpRequest&& request) {
  Routed routed = route(context_, request);
  if (std::holds_alternative<UpgradeToWebSocket>(routed)) {
    beast::get_lowest_layer(stream_).expires_never();  // the WebSocket keeps its own timeouts
    start_websocket(std::move(stream_), context_, lane_, std::move(slot_), std::move(request));
    return;
  }
  if (auto* file = std::get_if<FileResponse>(&routed)) return send(std::move(*file));
  send(std::move(std::get<StringResponse>(routed)));
}

template <class Stream>
template <class Body>
void HttpSession<Stream>::send(http::response<Body>&& response) {
  auto message = std::make_shared<http::response<Body>>(std::move(response));
  auto serializer = std::make_shared<http::serializer<false, Body>>(*message);
  const bool close = message->need_eof();
  response_ = message;
  write_some(std::move(serializer), close);
}

// A piece at a time, the timer renewed before each (inactivity, not length): a large log to a
// slow but steady reader is never cut, a reader that stops is dropped after the idle timeout.
template <class Stream>
template <class Body>
void HttpSession<Stream>::write_some(std::shared_ptr<http::serializer<false, Body>> serializer,
                                     bool close) {
  beast::get_lowest_layer(stream_).expires_after(context_.http_idle_timeout);
  http::serializer<false, Body>& sr = *serializer;
  http::async_write_some(stream_, sr,
                         [self = this->shared_from_this(), serializer = std::move(serializer),
                          close](beast::error_code ec, std::size_t) mutable {
                           if (!ec && !serializer->is_done())
                             return self->write_some(std::move(serializer), close);
                           self->on_write(close, ec);
                         });
}

template <class Stream>
void HttpSession<Stream>::on_write(bool close, beast::error_code ec) {
  if (ec) return fail(ec, "write");
  response_.reset();
  if (close) return do_close();
  do_read();
}

template <class Stream>
void HttpSession<Stream>::do_close() {
  if constexpr (kTls<Stream>) {
    beast::get_lowest_layer(stream_).expires_after(std::chrono::seconds(5));
    stream_.async_shutdown([self = this->shared_from_this()](beast::error_code) {});
  } else {
    beast::error_code ec;
    stream_.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
  }
}

template class HttpSession<PlainStream>;
template class HttpSession<TlsStream>;

}  // namespace huddle::server
