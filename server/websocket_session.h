// One viewer's WebSocket (`/ws`, docs/protocol.md). It reads text frames into commands and
// writes the frames the hub and the runner hand it, one write at a time.
//
// Outgoing queue (the slow-client policy): at most one state frame waits (a newer one replaces
// it: a slow viewer gets only the newest state), and at most kMaxQueuedMessages other frames
// (events, replies). A viewer that lets that many pile up is too slow to follow the match: the
// connection is closed (1008, "too slow: …"; if its socket does not even take the frame being
// written, it is dropped). The socket's kernel send buffer is set to 64 KiB, so a stalled
// viewer reaches the newest-state-only regime within a second or two. Frames are shared, never
// copied, so a queue costs pointers, and the kernel's socket buffer bounds the rest.
//
// Incoming: text frames up to protocol::kMaxMessageBytes; a larger message closes the connection
// with 1009 and the reason (read in chunks, so a huge frame never sits in memory), a binary
// message gets a `binary_frame` error. Dead peers time out through Beast's suggested server
// timeouts (keep-alive pings, idle timeout). So the stream sits on the bare TCP socket, not on
// beast::tcp_stream: its per-operation timer and rate policy would only add work to each of the
// thousand writes of a broadcast.
#pragma once

#include <array>
#include <atomic>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <memory>
#include <string>

#include "server/context.h"
#include "server/streams.h"
#include "server/hub.h"

namespace huddle::server {

// NextLayer: a plain tcp::socket or a TlsStream (both instantiated in websocket_session.cpp).
template <class NextLayer>
class WebSocketSession : public Subscriber,
                         public std::enable_shared_from_this<WebSocketSession<NextLayer>> {
 public:
  static constexpr std::size_t kMaxQueuedMessages = 256;
  static constexpr int kSendBufferBytes = 64 * 1024;

  // `socket`'s executor is the lane `lane` (hub.h): one thread, so no strand is needed. `slot`:
  // the connection's place in ConnectionLimits, held for the session's life.
  WebSocketSession(NextLayer&& next_layer, Context& context, std::size_t lane,
                   std::shared_ptr<void> slot);
  ~WebSocketSession() override;

  // Accepts the upgrade request `request` (read by the HTTP session) and starts.
  void run(boost::beast::http::request<boost::beast::http::string_body> request);

  void send(Frame frame, FrameKind kind) override;
  void deliver(Frame frame, FrameKind kind) override { on_send(std::move(frame), kind); }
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
  void reply(std::string frame);
  void on_send(Frame frame, FrameKind kind);
  void do_write();
  void on_write(boost::beast::error_code ec, std::size_t bytes);
  void do_close(boost::beast::websocket::close_reason reason);
  void on_close(boost::beast::error_code ec);
  void fail(boost::beast::error_code ec, const char* what);

  boost::beast::websocket::stream<NextLayer> ws_;
  Context& context_;
  std::size_t lane_;
  std::shared_ptr<void> slot_;
  std::atomic<int> team_{-1};
  bool joined_ = false;
  std::array<char, 8192> chunk_{};
  std::string message_;       // the text message being read
  std::deque<Queued> queue_;  // front: being written while writing_
  std::size_t queued_messages_ = 0;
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
