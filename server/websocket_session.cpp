#include "server/websocket_session.h"

#include <boost/beast/ssl.hpp>

#include <cstdio>

#include "server/protocol.h"

namespace huddle::server {

namespace beast = boost::beast;
namespace http = beast::http;
namespace net = boost::asio;
namespace websocket = beast::websocket;

namespace {

// The TCP socket under a WebSocket's next layer, for its options and a hard close.
net::ip::tcp::socket& tcp_socket(websocket::stream<net::ip::tcp::socket>& ws) {
  return ws.next_layer();
}
net::ip::tcp::socket& tcp_socket(websocket::stream<TlsStream>& ws) {
  return beast::get_lowest_layer(ws).socket();
}

}  // namespace

template <class NextLayer>
WebSocketSession<NextLayer>::WebSocketSession(NextLayer&& next_layer, Context& context,
                                   std::size_t lane, std::shared_ptr<void> slot)
    : ws_(std::move(next_layer)), context_(context), lane_(lane), slot_(std::move(slot)) {
  // A modest kernel buffer: a viewer that stops reading fills it within a second or two, and
  // from then on it gets only the newest state instead of seconds of stale frames.
  beast::error_code ignored;
  tcp_socket(ws_).set_option(net::socket_base::send_buffer_size(kSendBufferBytes), ignored);
  // Frames go out as they are written. With Nagle's algorithm a frame written while the previous
  // one is still unacknowledged waits for the viewer's delayed ACK (up to 40 ms on Linux).
  tcp_socket(ws_).set_option(net::ip::tcp::no_delay(true), ignored);
}

template <class NextLayer>
WebSocketSession<NextLayer>::~WebSocketSession() {
  if (joined_) context_.hub.leave(this);
}

template <class NextLayer>
void WebSocketSession<NextLayer>::run(http::request<http::string_body> request) {
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& response) { response.set(http::field::server, "huddle"); }));
  ws_.auto_fragment(false);
  // Messages are read in chunks and limited by this session (with the protocol's close reason);
  // Beast's own limit only stops a frame far past ours.
  ws_.read_message_max(protocol::kMaxMessageBytes * 16);
  ws_.async_accept(request,
                   beast::bind_front_handler(&WebSocketSession::on_accept, this->shared_from_this()));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::fail(beast::error_code ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == websocket::error::closed ||
      ec == net::error::eof || ec == beast::error::timeout || ec == net::error::connection_reset ||
      ec == net::error::broken_pipe) {
    return;
  }
  std::fprintf(stderr, "huddle serve: websocket %s: %s\n", what, ec.message().c_str());
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_accept(beast::error_code ec) {
  if (ec) return fail(ec, "accept");
  context_.hub.join(this->shared_from_this(), lane_);
  joined_ = true;
  const std::vector<std::string> allowed = context_.hub.allowed(-1);
  reply(protocol::hello({-1}, context_.runner.state_rate(), context_.hub.match_info(), allowed));
  if (Frame state = context_.hub.latest_state()) on_send(std::move(state), FrameKind::State);
  do_read();
}

template <class NextLayer>
void WebSocketSession<NextLayer>::do_read() {
  ws_.async_read_some(net::buffer(chunk_),
                      beast::bind_front_handler(&WebSocketSession::on_read, this->shared_from_this()));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_read(beast::error_code ec, std::size_t bytes) {
  if (ec) return fail(ec, "read");
  if (closing_) return;
  message_.append(chunk_.data(), bytes);
  if (message_.size() > protocol::kMaxMessageBytes) {
    message_.clear();
    message_.shrink_to_fit();
    return do_close({websocket::close_code::too_big, std::string(protocol::kTooBigReason)});
  }
  if (ws_.is_message_done()) {
    if (ws_.got_binary()) {
      reply(protocol::error(std::nullopt, {"binary_frame", "only text frames are read"}));
    } else {
      handle(message_);
    }
    message_.clear();
    if (message_.capacity() > 2 * chunk_.size()) message_.shrink_to_fit();
  }
  do_read();
}

template <class NextLayer>
void WebSocketSession<NextLayer>::handle(const std::string& text) {
  protocol::ParseResult parsed = protocol::parse_command(text);
  if (!parsed.command) return reply(protocol::error(parsed.id, parsed.error));
  protocol::Command& command = *parsed.command;
  if (const auto* auth = std::get_if<protocol::Auth>(&command.body)) {
    const std::optional<int> team = context_.tokens.team_of(auth->token);
    if (!team) {
      return reply(protocol::error(command.id, {"bad_token", "the token is no team's"}));
    }
    team_.store(*team, std::memory_order_relaxed);
    const std::vector<std::string> allowed = context_.hub.allowed(*team);
    return reply(
        protocol::hello({*team}, context_.runner.state_rate(), context_.hub.match_info(), allowed));
  }
  const int team = team_.load(std::memory_order_relaxed);
  if (team < 0) {
    return reply(protocol::error(
        command.id, {"not_authorised", "`" + std::string(protocol::command_name(command.body)) +
                                           "` is a coach command: send `auth` with your "
                                           "team's token first"}));
  }
  context_.runner.submit(team, std::move(command), this->weak_from_this());
}

template <class NextLayer>
void WebSocketSession<NextLayer>::reply(std::string frame) {
  on_send(std::make_shared<const std::string>(std::move(frame)), FrameKind::Message);
}

template <class NextLayer>
void WebSocketSession<NextLayer>::send(Frame frame, FrameKind kind) {
  net::post(ws_.get_executor(), [self = this->shared_from_this(), frame = std::move(frame), kind] {
    self->on_send(frame, kind);
  });
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_send(Frame frame, FrameKind kind) {
  if (closing_) return;
  if (kind == FrameKind::State) {
    // Replace a waiting state frame (not the one being written) by the newer one.
    for (std::size_t i = writing_ ? 1 : 0; i < queue_.size(); ++i) {
      if (queue_[i].kind == FrameKind::State) {
        queue_[i].frame = std::move(frame);
        context_.hub.count_replaced_state();
        return;
      }
    }
  } else {
    if (queued_messages_ >= kMaxQueuedMessages) {
      return do_close(
          {websocket::close_code::policy_error, "too slow: more than 256 messages waiting"});
    }
    ++queued_messages_;
  }
  queue_.push_back({std::move(frame), kind});
  if (!writing_) do_write();
}

template <class NextLayer>
void WebSocketSession<NextLayer>::do_write() {
  writing_ = true;
  ws_.text(true);
  ws_.async_write(net::buffer(*queue_.front().frame),
                  beast::bind_front_handler(&WebSocketSession::on_write, this->shared_from_this()));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_write(beast::error_code ec, std::size_t) {
  writing_ = false;
  if (ec) return fail(ec, "write");
  if (!queue_.empty()) {
    if (queue_.front().kind == FrameKind::Message) --queued_messages_;
    queue_.pop_front();
  }
  if (closing_) {
    if (!close_sent_) do_close(pending_close_);
    return;
  }
  if (!queue_.empty()) do_write();
}

template <class NextLayer>
void WebSocketSession<NextLayer>::do_close(websocket::close_reason reason) {
  if (close_sent_) return;
  const bool was_closing = closing_;
  closing_ = true;
  pending_close_ = reason;
  // Only the frame being written stays; the rest is never sent.
  while (queue_.size() > (writing_ ? 1u : 0u)) queue_.pop_back();
  if (writing_) {
    // A write that never completes (a peer that stopped reading) would keep the close waiting
    // for ever: when already closing, or too slow, drop the connection instead.
    if (was_closing || reason.code == websocket::close_code::policy_error) {
      beast::error_code ignored;
      tcp_socket(ws_).shutdown(net::ip::tcp::socket::shutdown_both, ignored);
      tcp_socket(ws_).close(ignored);
    }
    return;  // on_write closes
  }
  close_sent_ = true;
  ws_.async_close(reason,
                  beast::bind_front_handler(&WebSocketSession::on_close, this->shared_from_this()));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_close(beast::error_code ec) {
  if (ec) fail(ec, "close");
}

template <class NextLayer>
void WebSocketSession<NextLayer>::drop() {
  net::post(ws_.get_executor(), [self = this->shared_from_this()] {
    self->closing_ = true;
    beast::error_code ignored;
    tcp_socket(self->ws_).shutdown(net::ip::tcp::socket::shutdown_both, ignored);
    tcp_socket(self->ws_).close(ignored);
  });
}

template <class NextLayer>
void WebSocketSession<NextLayer>::shut_down() {
  net::post(ws_.get_executor(), [self = this->shared_from_this()] {
    self->do_close({websocket::close_code::going_away, "the server is shutting down"});
  });
}

template class WebSocketSession<net::ip::tcp::socket>;
template class WebSocketSession<TlsStream>;

void start_websocket(PlainStream&& stream, Context& context, std::size_t lane,
                     std::shared_ptr<void> slot, http::request<http::string_body>&& request) {
  std::make_shared<WebSocketSession<net::ip::tcp::socket>>(stream.release_socket(), context, lane,
                                                           std::move(slot))
      ->run(std::move(request));
}

void start_websocket(TlsStream&& stream, Context& context, std::size_t lane,
                     std::shared_ptr<void> slot, http::request<http::string_body>&& request) {
  std::make_shared<WebSocketSession<TlsStream>>(std::move(stream), context, lane, std::move(slot))
      ->run(std::move(request));
}

}  // namespace huddle::server
