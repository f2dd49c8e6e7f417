// The two streams a connection runs on: plain TCP, or TLS over it (--tls-cert). The HTTP and
// WebSocket sessions are templates over them, instantiated for both.
#pragma once

#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/ssl/ssl_stream.hpp>

namespace huddle::server {

using PlainStream = boost::beast::tcp_stream;
using TlsStream = boost::beast::ssl_stream<boost::beast::tcp_stream>;

}  // namespace huddle::server
