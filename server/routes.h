// The HTTP routes of docs/protocol.md as one free function, in the style of Beast's examples:
// a request in, the response to send out (or the verdict that it is the WebSocket's upgrade).
// No socket, no session: the HTTP session calls it, and so does the HTTP fuzz target.
//
// Every response carries the same security headers (nosniff, a Content-Security-Policy that
// allows only the viewer's own origin, no framing); the JSON API is never cached; HEAD gets
// GET's headers without a body.
#pragma once

#include <boost/beast/http.hpp>
#include <string_view>
#include <variant>

#include "server/context.h"

namespace huddle::server {

using HttpRequest = boost::beast::http::request<boost::beast::http::string_body>;
using StringResponse = boost::beast::http::response<boost::beast::http::string_body>;
using FileResponse = boost::beast::http::response<boost::beast::http::file_body>;

// `GET /ws` with a WebSocket upgrade from an allowed origin, while the server has room: the
// caller hands its socket to a WebSocketSession.
struct UpgradeToWebSocket {};

using Routed = std::variant<StringResponse, FileResponse, UpgradeToWebSocket>;

Routed route(const Context& context, const HttpRequest& request);

// A JSON error response `{"error": message}` with the security headers, for the answers the
// session gives itself (431, 413, 400, 500, 503).
StringResponse error_response(boost::beast::http::status status, std::string_view message,
                              unsigned version, bool keep_alive);

}  // namespace huddle::server
