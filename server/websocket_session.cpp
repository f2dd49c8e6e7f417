#include "server/websocket_session.h"

#include <algorithm>
#include <boost/beast/ssl.hpp>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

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
    : ws_(std::move(next_layer)),
      slow_close_(ws_.get_executor()),
      context_(context),
      lane_(lane),
      slot_(std::move(slot)) {
  // A modest kernel buffer: a viewer that stops reading fills it within a second or two, and
  // from then on it gets only the newest state instead of seconds of stale frames.
  beast::error_code ignored;
  tcp_socket(ws_).set_option(net::socket_base::send_buffer_size(kSendBufferBytes), ignored);
  // Frames go out as they are written. With Nagle's algorithm a frame written while the previous
  // one is still unacknowledged waits for the viewer's delayed ACK (up to 40 ms on Linux).
  tcp_socket(ws_).set_option(net::ip::tcp::no_delay(true), ignored);
  const net::ip::tcp::endpoint peer = tcp_socket(ws_).remote_endpoint(ignored);
  address_ = peer.address().to_string();
  peer_ = address_ + ":" + std::to_string(peer.port());
}

template <class NextLayer>
WebSocketSession<NextLayer>::~WebSocketSession() {
  summarise_refusals();  // the last line: nothing else holds the session now
  if (joined_) context_.hub.leave(this);
}

template <class NextLayer>
void WebSocketSession<NextLayer>::run(http::request<http::string_body> request) {
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& response) { response.set(http::field::server, "huddle"); }));
  ws_.auto_fragment(false);
  // Messages are read in chunks and limited by this session, with the protocol's close reason:
  // Beast's own limit (0: none) would refuse a frame by its declared length, without one.
  ws_.read_message_max(0);
  // Called within the read, before Beast answers a close frame (`this` lives as long as it).
  ws_.control_callback([this](websocket::frame_type kind, beast::string_view) {
    if (kind == websocket::frame_type::close) on_close_frame();
  });
  ws_.async_accept(
      request, beast::bind_front_handler(&WebSocketSession::on_accept, this->shared_from_this()));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::fail(beast::error_code ec, const char* what) {
  if (ec == net::error::operation_aborted || ec == websocket::error::closed ||
      ec == net::error::eof || ec == beast::error::timeout || ec == net::error::connection_reset ||
      ec == net::error::broken_pipe) {
    return;
  }
  std::fprintf(stderr, "huddle serve: websocket %s: %s: %s\n", peer_.c_str(), what,
               ec.message().c_str());
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_accept(beast::error_code ec) {
  if (ec) return fail(ec, "accept");
  context_.hub.join(this->shared_from_this(), lane_);
  joined_ = true;
  const std::vector<std::string> allowed = context_.board.allowed(-1);
  reply(protocol::hello({-1}, context_.runner.state_rate(), context_.board.match_info(), allowed));
  if (Frame state = context_.board.latest_state()) on_send(std::move(state), FrameKind::State);
  do_read();
}

template <class NextLayer>
void WebSocketSession<NextLayer>::do_read() {
  ws_.async_read_some(net::buffer(chunk_), beast::bind_front_handler(&WebSocketSession::on_read,
                                                                     this->shared_from_this()));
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
    if (!take_token()) {
      drop_message();
    } else if (ws_.got_binary()) {
      refuse(std::nullopt, {"binary_frame", "only text frames are read"});
    } else {
      try {
        handle(message_);
      } catch (const std::exception& e) {
        // Our bug, not the client's: this connection closes with 1011, nothing else is touched.
        std::fprintf(stderr, "huddle serve: websocket %s: internal error: %s\n", peer_.c_str(),
                     e.what());
        message_.clear();
        return do_close({websocket::close_code::internal_error, "internal error"});
      }
    }
    message_.clear();
    if (message_.capacity() > 2 * chunk_.size()) message_.shrink_to_fit();
  }
  if (closing_) return;  // the message closed the connection (too many failed logins)
  do_read();
}

template <class NextLayer>
void WebSocketSession<NextLayer>::handle(const std::string& text) {
  protocol::ParseResult parsed = protocol::parse_command(text);
  if (!parsed.command) return refuse(parsed.id, parsed.error);
  protocol::Command& command = *parsed.command;
  if (const auto* auth = std::get_if<protocol::Auth>(&command.body)) {
    return login(command.id, auth->token);
  }
  const int team = team_.load(std::memory_order_relaxed);
  if (team < 0) {
    return refuse(command.id,
                  {"not_authorised", "`" + std::string(protocol::command_name(command.body)) +
                                         "` is a coach command: send `auth` with your team's "
                                         "token first"});
  }
  const std::optional<double> id = command.id;
  if (auto error = context_.runner.submit(team, std::move(command), this->weak_from_this())) {
    refuse(id, *error);
  }
}

template <class NextLayer>
void WebSocketSession<NextLayer>::login(std::optional<double> id, const std::string& token) {
  if (const std::optional<double> wait = context_.logins.wait(address_)) {
    const double tenths = std::ceil(*wait * 10) / 10;  // never says "wait 0.0 s"
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", tenths);
    refuse(id, {"rate_limited",
                std::string("too many failed logins from your address: wait ") + seconds +
                    " s before the next",
                tenths});
    return failed_login();
  }
  const std::optional<int> team = context_.tokens.team_of(token);
  if (!team) {
    const int failures = context_.logins.failed(address_);
    std::fprintf(stderr,
                 "huddle serve: websocket %s: failed login (%d in a row from %s; the next is "
                 "checked in %.1f s)\n",
                 peer_.c_str(), failures, address_.c_str(), LoginGuard::backoff_seconds(failures));
    refuse(id, {"bad_token", "the token is no team's"});
    return failed_login();
  }
  context_.logins.succeeded(address_);
  const int before = team_.exchange(*team, std::memory_order_relaxed);
  const std::vector<std::string> allowed = context_.board.allowed(*team);
  reply(
      protocol::hello({*team}, context_.runner.state_rate(), context_.board.match_info(), allowed));
  if (before == *team) return;
  // Every coach connection of a team coaches it; the others are told that one more does.
  const std::vector<std::shared_ptr<Subscriber>> coaches = context_.hub.coaches(*team);
  const Frame joined =
      std::make_shared<const std::string>(protocol::coach_joined(*team, coaches.size()));
  for (const auto& coach : coaches) {
    if (coach.get() != this) coach->send(joined, FrameKind::Message);
  }
}

template <class NextLayer>
void WebSocketSession<NextLayer>::failed_login() {
  if (++failed_logins_ >= kMaxFailedLogins) {
    do_close({websocket::close_code::policy_error, "too many failed logins"});
  }
}

template <class NextLayer>
bool WebSocketSession<NextLayer>::take_token() {
  const Clock::time_point now = Clock::now();
  tokens_ =
      std::min(kMessageBurst, tokens_ + std::chrono::duration<double>(now - refilled_).count() *
                                            kMessagesPerSecond);
  refilled_ = now;
  if (tokens_ < 1) return false;
  tokens_ -= 1;
  return true;
}

template <class NextLayer>
void WebSocketSession<NextLayer>::drop_message() {
  ++dropped_;
  count_refusal("rate_limited");
  const Clock::time_point now = Clock::now();
  if (notified_ && now - *notified_ < std::chrono::seconds(1)) return;
  notified_ = now;
  reply(protocol::error(
      std::nullopt, {"rate_limited", "too many messages: at most " +
                                         std::to_string(static_cast<int>(kMessagesPerSecond)) +
                                         " a second; " + std::to_string(dropped_) + " dropped"}));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_close_frame() {
  // Beast 1.74 refuses the reserved codes below 3000 itself (1002) but takes any from 3000 up
  // and would echo it; RFC 6455 defines none from 5000.
  const std::uint16_t code = ws_.reason().code;
  if (code < 5000 || close_sent_) return;
  closing_ = true;
  close_sent_ = true;
  while (queue_.size() > (writing_ ? 1u : 0u)) queue_.pop_back();
  // Started before the read answers the frame: Beast then sends this close frame, not an echo.
  ws_.async_close({websocket::close_code::protocol_error,
                   "close code " + std::to_string(code) + " is not valid"},
                  beast::bind_front_handler(&WebSocketSession::on_close, this->shared_from_this()));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::refuse(std::optional<double> id, const protocol::Error& error) {
  count_refusal(error.code);
  reply(protocol::error(id, error));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::count_refusal(const std::string& code) {
  ++refusals_[code];
  ++refused_;
  const Clock::time_point now = Clock::now();
  if (summarised_ && now - *summarised_ < kSummaryPeriod) return;
  summarised_ = now;
  summarise_refusals();
}

// "huddle serve: websocket 127.0.0.1:5555: 1234 commands refused (not_allowed 1200, …)": the
// refusals since the previous line, the most frequent code first.
template <class NextLayer>
void WebSocketSession<NextLayer>::summarise_refusals() {
  if (refused_ == 0) return;
  std::vector<std::pair<std::string, std::uint64_t>> codes(refusals_.begin(), refusals_.end());
  std::stable_sort(codes.begin(), codes.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string line =
      std::to_string(refused_) + (refused_ == 1 ? " command" : " commands") + " refused (";
  for (std::size_t i = 0; i < codes.size(); ++i) {
    if (i > 0) line += ", ";
    line += codes[i].first + " " + std::to_string(codes[i].second);
  }
  std::fprintf(stderr, "huddle serve: websocket %s: %s)\n", peer_.c_str(), line.c_str());
  refusals_.clear();
  refused_ = 0;
}

template <class NextLayer>
void WebSocketSession<NextLayer>::reply(std::string frame) {
  on_send(std::make_shared<const std::string>(std::move(frame)), FrameKind::Message);
}

template <class NextLayer>
void WebSocketSession<NextLayer>::answer(Frame frame, std::string refusal) {
  net::post(ws_.get_executor(), [self = this->shared_from_this(), frame = std::move(frame),
                                 refusal = std::move(refusal)] {
    if (!refusal.empty()) self->count_refusal(refusal);
    self->on_send(frame, FrameKind::Message);
  });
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
          {websocket::close_code::policy_error,
           "too slow: more than " + std::to_string(kMaxQueuedMessages) + " messages waiting"},
          true);
    }
    if (queued_bytes_ + frame->size() > kMaxQueuedBytes) {
      return do_close({websocket::close_code::policy_error,
                       "too slow: more than " + std::to_string(kMaxQueuedBytes >> 20) +
                           " MiB of messages waiting"},
                      true);
    }
    ++queued_messages_;
    queued_bytes_ += frame->size();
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
    if (queue_.front().kind == FrameKind::Message) {
      --queued_messages_;
      queued_bytes_ -= queue_.front().frame->size();
    }
    queue_.pop_front();
  }
  if (closing_) {
    if (!close_sent_) do_close(pending_close_);
    return;
  }
  if (!queue_.empty()) do_write();
}

template <class NextLayer>
void WebSocketSession<NextLayer>::do_close(websocket::close_reason reason, bool too_slow) {
  if (close_sent_) return;
  const bool was_closing = closing_;
  closing_ = true;
  pending_close_ = reason;
  // Only the frame being written stays; the rest is never sent.
  while (queue_.size() > (writing_ ? 1u : 0u)) queue_.pop_back();
  if (writing_) {
    // A write that never completes (a peer that stopped reading) would keep the close waiting
    // for ever: when already closing, drop the connection; when too slow, give the peer
    // kSlowCloseGrace to take the frame, so that it reads why it is closed.
    if (was_closing) {
      drop_socket();
    } else if (too_slow) {
      slow_close_.expires_after(kSlowCloseGrace);
      slow_close_.async_wait([self = this->shared_from_this()](beast::error_code ec) {
        if (!ec && !self->close_sent_) self->drop_socket();
      });
    }
    return;  // on_write closes
  }
  close_sent_ = true;
  ws_.async_close(reason,
                  beast::bind_front_handler(&WebSocketSession::on_close, this->shared_from_this()));
}

template <class NextLayer>
void WebSocketSession<NextLayer>::drop_socket() {
  closing_ = true;
  beast::error_code ignored;
  tcp_socket(ws_).shutdown(net::ip::tcp::socket::shutdown_both, ignored);
  tcp_socket(ws_).close(ignored);
}

template <class NextLayer>
void WebSocketSession<NextLayer>::on_close(beast::error_code ec) {
  if (ec) fail(ec, "close");
}

template <class NextLayer>
void WebSocketSession<NextLayer>::drop() {
  net::post(ws_.get_executor(), [self = this->shared_from_this()] { self->drop_socket(); });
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
