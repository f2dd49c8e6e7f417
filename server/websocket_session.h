// One viewer's WebSocket (`/ws`, docs/protocol.md). It reads text frames into commands and
// writes the frames the hub and the runner hand it, one write at a time.
//
// Outgoing queue (the slow-client policy): at most one state frame waits (a newer one replaces
// it: a slow viewer gets only the newest state), and at most kMaxQueuedMessages other frames
// (events, replies) of at most kMaxQueuedBytes in all. A viewer that lets more pile up is too
// slow to follow the match: the connection is closed (1008, "too slow: …") once the frame being
// written has gone; if its socket does not take that frame within kSlowCloseGrace, it is dropped.
// The socket's kernel send buffer is set to 64 KiB, so a stalled viewer reaches the
// newest-state-only regime within a second or two. Frames are shared, never copied, so a queue
// costs pointers, and the kernel's socket buffer bounds the rest.
//
// Incoming: text frames up to protocol::kMaxMessageBytes; a larger message closes the connection
// with 1009 and the reason, whatever length its frame declares (read in chunks, so a huge frame
// never sits in memory), a binary message gets a `binary_frame` error. Messages beyond a token
// bucket (kMessagesPerSecond, bursts of kMessageBurst) are dropped, counted and answered with at
// most one `rate_limited` error a second. A close frame with a code RFC 6455 leaves undefined
// (5000 and up, which Beast 1.74 would echo) fails the connection with 1002.
//
// Logins: a failed `auth` is logged with the peer's address and backs off through the server's
// LoginGuard (by address); kMaxFailedLogins refused ones close the connection with 1008. Several
// connections may coach one team; each other one is told (`coach_joined`). Refusals are counted
// by code and summarised on stderr: one line at the first, then at most one every
// kSummaryPeriod while they go on, and one at close.
//
// Dead peers time out through Beast's suggested server
// timeouts (keep-alive pings, idle timeout). So the stream sits on the bare TCP socket, not on
// beast::tcp_stream: its per-operation timer and rate policy would only add work to each of the
// thousand writes of a broadcast.
#pragma once

#include <array>
#include <atomic>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "server/context.h"
#include "server/hub.h"
#include "server/protocol.h"
#include "server/streams.h"

namespace huddle::server {

// NextLayer: a plain tcp::socket or a TlsStream (both instantiated in websocket_session.cpp).
template <class NextLayer>
class WebSocketSession : public Subscriber,
                         public std::enable_shared_from_this<WebSocketSession<NextLayer>> {
 public:
  static constexpr std::size_t kMaxQueuedMessages = 256;
  static constexpr std::size_t kMaxQueuedBytes = 4 << 20;  // of messages waiting, not states
  static constexpr int kSendBufferBytes = 64 * 1024;
  static constexpr double kMessagesPerSecond = 20;  // sustained, from one client
  static constexpr double kMessageBurst = 40;
  static constexpr int kMaxFailedLogins = 10;  // per connection, checked or refused unchecked
  static constexpr std::chrono::seconds kSummaryPeriod{10};
  // How long a too-slow viewer's socket has to take the frame being written before the close
  // frame with the reason can follow it; past that it is dropped.
  static constexpr std::chrono::seconds kSlowCloseGrace{2};

  // `socket`'s executor is the lane `lane` (hub.h): one thread, so no strand is needed.
  // `slot`: the connection's place in ConnectionLimits, held for the session's life.
  WebSocketSession(NextLayer&& next_layer, Context& context, std::size_t lane,
                   std::shared_ptr<void> slot);
  ~WebSocketSession() override;

  // Accepts the upgrade request `request` (read by the HTTP session) and starts.
  void run(boost::beast::http::request<boost::beast::http::string_body> request);

  void send(Frame frame, FrameKind kind) override;
  void deliver(Frame frame, FrameKind kind) override { on_send(std::move(frame), kind); }
  void answer(Frame frame, std::string refusal) override;
  int team() const override { return team_.load(std::memory_order_relaxed); }
  void shut_down() override;
  void drop() override;

 private:
  struct Queued {
    Frame frame;
    FrameKind kind;
  };

  void on_accept(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void handle(const std::string& text);
  void login(std::optional<double> id, const std::string& token);
  void failed_login();
  // Whether the rate limit lets one more message through (takes a token).
  bool take_token();
  void drop_message();
  void on_close_frame();
  void reply(std::string frame);
  void refuse(std::optional<double> id, const protocol::Error& error);
  void count_refusal(const std::string& code);
  void summarise_refusals();
  void on_send(Frame frame, FrameKind kind);
  void do_write();
  void on_write(boost::beast::error_code ec, std::size_t bytes);
  // `too_slow`: the peer does not read, so a write in progress is not waited for.
  void do_close(boost::beast::websocket::close_reason reason, bool too_slow = false);
  void on_close(boost::beast::error_code ec);
  // Closes the socket at once, without a close handshake.
  void drop_socket();
  void fail(boost::beast::error_code ec, const char* what);

  using Clock = std::chrono::steady_clock;

  boost::beast::websocket::stream<NextLayer> ws_;
  boost::asio::steady_timer slow_close_;  // kSlowCloseGrace, for a too-slow viewer
  Context& context_;
  std::size_t lane_;
  std::shared_ptr<void> slot_;
  std::string address_;  // the peer's IP address (the login guard's key)
  std::string peer_;     // address:port, for stderr
  std::atomic<int> team_{-1};
  bool joined_ = false;
  std::array<char, 8192> chunk_{};
  std::string message_;       // the text message being read
  std::deque<Queued> queue_;  // front: being written while writing_
  std::size_t queued_messages_ = 0;
  std::size_t queued_bytes_ = 0;  // of the queued messages
  // The rate limit: a token bucket, refilled as time passes.
  double tokens_ = kMessageBurst;
  Clock::time_point refilled_ = Clock::now();
  std::uint64_t dropped_ = 0;                  // messages dropped by it, on this connection
  std::optional<Clock::time_point> notified_;  // the last `rate_limited` error
  int failed_logins_ = 0;
  // Refusals since the last summary line, by code.
  std::map<std::string, std::uint64_t> refusals_;
  std::uint64_t refused_ = 0;
  std::optional<Clock::time_point> summarised_;
  bool writing_ = false;
  bool closing_ = false;  // no more writes but the close frame
  bool close_sent_ = false;
  boost::beast::websocket::close_reason pending_close_;
};

extern template class WebSocketSession<boost::asio::ip::tcp::socket>;
extern template class WebSocketSession<TlsStream>;

// Starts the WebSocket of an upgrade request that an HTTP session read from `stream`, which goes
// on as the WebSocket's next layer (so a TLS connection stays TLS).
void start_websocket(PlainStream&& stream, Context& context, std::size_t lane,
                     std::shared_ptr<void> slot,
                     boost::beast::http::request<boost::beast::http::string_body>&& request);
void start_websocket(TlsStream&& stream, Context& context, std::size_t lane,
                     std::shared_ptr<void> slot,
                     boost::beast::http::request<boost::beast::http::string_body>&& request);

}  // namespace huddle::server
