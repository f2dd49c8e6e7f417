#include "server/listener.h"

#include <boost/asio/post.hpp>
#include <cstdio>

#include "server/http_session.h"

namespace huddle::server {

namespace net = boost::asio;

Listener::Listener(std::vector<net::io_context*> lanes, const net::ip::tcp::endpoint& endpoint,
                   Context& context)
    : lanes_(std::move(lanes)),
      acceptor_(*lanes_.front()),
      backoff_(*lanes_.front()),
      context_(context) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(net::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(net::socket_base::max_listen_connections);
  port_ = acceptor_.local_endpoint().port();
}

void Listener::run() { do_accept(); }

void Listener::close() {
  net::post(acceptor_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ignored;
    self->acceptor_.close(ignored);
    self->backoff_.cancel();
  });
}

void Listener::do_accept() {
  acceptor_.async_accept(
      *lanes_[next_lane_],
      [self = shared_from_this()](boost::system::error_code ec, net::ip::tcp::socket socket) {
        self->on_accept(ec, std::move(socket));
      });
}

void Listener::on_accept(boost::system::error_code ec, net::ip::tcp::socket socket) {
  if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) return pause(ec);
  if (failed_accepts_ > 0) {
    std::fprintf(stderr, "huddle serve: accepting again after %llu failed accepts\n",
                 static_cast<unsigned long long>(failed_accepts_));
    failed_accepts_ = 0;
  }
  boost::system::error_code endpoint_ec;
  const auto peer = socket.remote_endpoint(endpoint_ec);
  // A peer gone before we looked has no address; its session fails at its first read.
  std::shared_ptr<void> slot =
      endpoint_ec ? nullptr : context_.limits.admit(peer.address().to_string());
  if (context_.tls != nullptr) {
    std::make_shared<HttpSession<TlsStream>>(TlsStream(std::move(socket), *context_.tls), context_,
                                             next_lane_, std::move(slot))
        ->run();
  } else {
    std::make_shared<HttpSession<PlainStream>>(PlainStream(std::move(socket)), context_, next_lane_,
                                               std::move(slot))
        ->run();
  }
  next_lane_ = (next_lane_ + 1) % lanes_.size();
  do_accept();
}

void Listener::pause(const boost::system::error_code& ec) {
  if (failed_accepts_++ == 0) {
    std::fprintf(stderr, "huddle serve: accept: %s; pausing new connections for %lld ms\n",
                 ec.message().c_str(), static_cast<long long>(kBackoff.count()));
  }
  backoff_.expires_after(kBackoff);
  backoff_.async_wait([self = shared_from_this()](boost::system::error_code wait_ec) {
    if (wait_ec || !self->acceptor_.is_open()) return;
    self->do_accept();
  });
}

}  // namespace huddle::server
