// Accepts TCP connections and hands each to a new HttpSession, on the lanes (hub.h) in turn.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/system/error_code.hpp>
#include <memory>
#include <vector>

#include "server/context.h"

namespace huddle::server {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Binds and listens; throws boost::system::system_error when it cannot. `lanes` are the I/O
  // threads' contexts, one thread each; the first also runs the acceptor.
  Listener(std::vector<boost::asio::io_context*> lanes,
           const boost::asio::ip::tcp::endpoint& endpoint, Context& context);
  void run();
  // Stops accepting (from any thread).
  void close();
  unsigned short port() const { return port_; }

 private:
  void do_accept();
  void on_accept(boost::system::error_code ec, boost::asio::ip::tcp::socket socket);

  std::vector<boost::asio::io_context*> lanes_;
  std::size_t next_lane_ = 0;  // the acceptor's thread only
  boost::asio::ip::tcp::acceptor acceptor_;
  Context& context_;
  unsigned short port_ = 0;
};

}  // namespace huddle::server
