// One HTTP connection, plain or TLS: reads requests one at a time (keep-alive), answers each
// through route() (routes.h), and hands a WebSocket upgrade to a WebSocketSession on the same
// lane and the same stream (a TLS connection stays TLS).
//
// Limits: headers up to 8 KiB (else 431), bodies up to 8 KiB (else 413; every request is a
// GET), and the idle timeout (30 s by default), read or write: inactivity, not length, so a log
// download to a slow client goes on as long as it moves. A request the parser refuses gets 400;
// an exception in a handler, 500; either way the connection then closes and the server carries
// on. A connection over its address's limit (ConnectionLimits) reads its first request only to
// answer 503 and close. A TLS handshake must finish within the idle timeout.
#pragma once

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <memory>
#include <optional>

#include "server/context.h"
#include "server/routes.h"
#include "server/streams.h"

namespace huddle::server {

// The parser's limits for one request, in bytes (431 and 413 beyond them); http_fuzz parses
// with the same.
inline constexpr std::size_t kHeaderLimit = 8 * 1024;
inline constexpr std::size_t kBodyLimit = 8 * 1024;

// Stream: PlainStream or TlsStream (both instantiated in http_session.cpp).
template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  // `stream`'s executor is the lane `lane` (hub.h), which an upgraded session stays on. `slot`
  // is the connection's place in ConnectionLimits; null: over the limit, refused with 503.
  HttpSession(Stream&& stream, Context& context, std::size_t lane, std::shared_ptr<void> slot);
  void run();

 private:
  void on_handshake(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void answer(HttpRequest&& request);
  template <class Body>
  void send(boost::beast::http::response<Body>&& response);
  template <class Body>
  void write_some(std::shared_ptr<boost::beast::http::serializer<false, Body>> serializer,
                  bool close);
  void on_write(bool close, boost::beast::error_code ec);
  void do_close();
  void fail(boost::beast::error_code ec, const char* what);

  Stream stream_;
  boost::beast::flat_buffer buffer_;
  Context& context_;
  std::size_t lane_;
  std::shared_ptr<void> slot_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::shared_ptr<void> response_;  // the response being written
};

extern template class HttpSession<PlainStream>;
extern template class HttpSession<TlsStream>;

}  // namespace huddle::server
