// Accepts TCP connections and hands each to a new HttpSession, on the lanes (hub.h) in turn,
// with its place in ConnectionLimits (none when its address has its most: the session answers
// 503). Out of descriptors (EMFILE and the like), it pauses accepting for kBackoff instead of
// retrying at once (which spun a core and logged megabytes a second), and says so once per
// episode.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/system/error_code.hpp>
#include <chrono>
#include <memory>
#include <vector>

#include "server/context.h"

namespace huddle::server {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  static constexpr std::chrono::milliseconds kBackoff{100};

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
  // After an accept error: waits kBackoff, then accepts again.
  void pause(const boost::system::error_code& ec);

  std::vector<boost::asio::io_context*> lanes_;
  std::size_t next_lane_ = 0;  // the acceptor's thread only
  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer backoff_;
  std::uint64_t failed_accepts_ = 0;  // in the current episode of accept errors
  Context& context_;
  unsigned short port_ = 0;
};

}  // namespace huddle::server
