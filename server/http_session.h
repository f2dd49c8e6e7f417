// One HTTP connection: the viewer's static files from the web root, the JSON API of
// docs/protocol.md, and the upgrade of `GET /ws` to a WebSocketSession. Requests are read one
// at a time (keep-alive); bodies are refused beyond a few kilobytes, as every request is a GET.
#pragma once

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <memory>
#include <optional>

#include "server/context.h"

namespace huddle::server {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  // `socket`'s executor is the lane `lane` (hub.h), which an upgraded session stays on.
  HttpSession(boost::asio::ip::tcp::socket&& socket, Context& context, std::size_t lane);
  void run();

 private:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;

  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void handle(Request&& request);
  template <class Body>
  void send(boost::beast::http::response<Body>&& response);
  void on_write(bool close, boost::beast::error_code ec, std::size_t bytes);
  void do_close();
  void fail(boost::beast::error_code ec, const char* what);

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  Context& context_;
  std::size_t lane_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> parser_;
  std::shared_ptr<void> response_;  // the response being written
};

}  // namespace huddle::server
