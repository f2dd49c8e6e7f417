// The Language Server Protocol's JSON: requests and notifications in, typed calls on the
// Workspace, results and errors out. The only file of the server that includes nlohmann-json.
#include <nlohmann/json.hpp>

#include "compiler/prelude.h"
#include "lsp/server.h"

namespace huddle::lsp {

using Json = nlohmann::ordered_json;

namespace {

// Texts from the client may hold anything; what we write never makes the library throw.
std::string dump(const Json& json) {
  return json.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json to_json(Position p) { return {{"line", p.line}, {"character", p.character}}; }
Json to_json(const Range& r) { return {{"start", to_json(r.start)}, {"end", to_json(r.end)}}; }
Json to_json(const Location& l) { return {{"uri", l.uri}, {"range", to_json(l.range)}}; }

Json to_json(const std::vector<Location>& locations) {
  Json out = Json::array();
  for (const Location& l : locations) out.push_back(to_json(l));
  return out;
}

Json to_json(const Diagnostic& d) {
  Json out = {{"range", to_json(d.range)},
              {"severity", d.severity},
              {"code", d.code},
              {"source", "huddle"},
              {"message", d.message}};
  if (!d.related.empty()) {
    Json related = Json::array();
    for (const RelatedInformation& r : d.related) {
      related.push_back({{"location", to_json(r.location)}, {"message", r.message}});
    }
    out["relatedInformation"] = std::move(related);
  }
  return out;
}

// The protocol's CompletionItemKind.
int completion_kind(CompletionItem::Kind kind) {
  switch (kind) {
    case CompletionItem::Kind::Keyword:
      return 14;
    case CompletionItem::Kind::Predicate:
      return 12;  // Function: it has a value
    case CompletionItem::Kind::Role:
      return 8;  // Interface
    case CompletionItem::Kind::Play:
      return 7;  // Class
    case CompletionItem::Kind::Behavior:
      return 20;  // EnumMember
    case CompletionItem::Kind::Scheme:
      return 20;
    case CompletionItem::Kind::Feature:
      return 10;  // Property
    case CompletionItem::Kind::Function:
      return 3;
    case CompletionItem::Kind::Constant:
      return 21;
  }
  return 1;
}

Json to_json(const CompletionItem& item) {
  Json out = {{"label", item.label}, {"kind", completion_kind(item.kind)}};
  if (!item.detail.empty()) out["detail"] = item.detail;
  return out;
}

Json to_json(const DocumentSymbol& s) {
  return {{"name", s.name},
          {"detail", s.detail},
          {"kind", s.kind},
          {"range", to_json(s.range)},
          {"selectionRange", to_json(s.selection)}};
}

Json to_json(const std::optional<Hover>& hover) {
  if (!hover) return nullptr;
  return {{"contents", {{"kind", "markdown"}, {"value", hover->markdown}}},
          {"range", to_json(hover->range)}};
}

Json to_json(const std::optional<RenameTarget>& target) {
  if (!target) return nullptr;
  return {{"range", to_json(target->range)}, {"placeholder", target->placeholder}};
}

Json to_json(const TextEdit& edit) {
  return {{"range", to_json(edit.range)}, {"newText", edit.new_text}};
}

template <class T>
Json to_json(const std::vector<T>& list) {
  Json out = Json::array();
  for (const T& item : list) out.push_back(to_json(item));
  return out;
}

Json error_reply(const Json& id, ErrorCode code, std::string_view message) {
  return {{"jsonrpc", "2.0"},
          {"id", id},
          {"error", {{"code", static_cast<int>(code)}, {"message", message}}}};
}

Json result_reply(const Json& id, Json result) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}};
}

Json capabilities(const std::string& prelude_uri) {
  return {{"capabilities",
           {{"positionEncoding", "utf-16"},
            {"textDocumentSync", {{"openClose", true}, {"change", 1}}},  // 1: the whole text
            {"hoverProvider", true},
            {"definitionProvider", true},
            {"referencesProvider", true},
            {"completionProvider", {{"triggerCharacters", {"."}}}},
            {"documentSymbolProvider", true},
            {"renameProvider", {{"prepareProvider", true}}},
            {"documentFormattingProvider", true},  // huddle fmt's layout
            {"experimental", {{"preludeUri", prelude_uri}}}}},
          {"serverInfo", {{"name", "huddle"}, {"version", "0.1.0"}}}};
}

// A parameter of the wrong shape is the client's mistake: `at` and `get` throw
// nlohmann's exceptions, which the dispatcher answers with InvalidParams.
const std::string& uri_of(const Json& params) {
  return params.at("textDocument").at("uri").get_ref<const std::string&>();
}

Position position_of(const Json& params) {
  const Json& p = params.at("position");
  const auto coordinate = [&](const char* key) {
    const Json& value = p.at(key);
    if (!value.is_number_unsigned())
      throw std::invalid_argument(std::string(key) + " must be a whole number");
    return value.get<std::uint32_t>();
  };
  return Position{coordinate("line"), coordinate("character")};
}

template <class T>
Json answer(const Json& id, const Answer<T>& a) {
  if (const Failure* failure = std::get_if<Failure>(&a)) {
    return error_reply(id, failure->code, failure->message);
  }
  return result_reply(id, to_json(std::get<T>(a)));
}

}  // namespace

// Every method of the protocol the server knows, on the Server's state.
class Dispatch {
 public:
  static Json request(Server& server, const Json& id, const std::string& method,
                      const Json& params) {
    Workspace& ws = server.workspace_;
    if (method == "initialize") {
      server.initialized_ = true;
      return result_reply(id, capabilities(ws.prelude_uri()));
    }
    if (!server.initialized_) {
      return error_reply(id, ErrorCode::ServerNotInitialized, "initialize first");
    }
    if (server.shut_down_) {
      return error_reply(id, ErrorCode::InvalidRequest, "the server is shutting down");
    }
    if (method == "shutdown") {
      server.shut_down_ = true;
      return result_reply(id, nullptr);
    }
    if (method == "textDocument/hover") {
      return answer(id, ws.hover(uri_of(params), position_of(params)));
    }
    if (method == "textDocument/definition") {
      return answer(id, ws.definition(uri_of(params), position_of(params)));
    }
    if (method == "textDocument/references") {
      const bool declaration =
          params.contains("context") && params["context"].value("includeDeclaration", false);
      return answer(id, ws.references(uri_of(params), position_of(params), declaration));
    }
    if (method == "textDocument/completion") {
      return answer(id, ws.completion(uri_of(params), position_of(params)));
    }
    if (method == "textDocument/documentSymbol") return answer(id, ws.symbols(uri_of(params)));
    if (method == "textDocument/prepareRename") {
      return answer(id, ws.prepare_rename(uri_of(params), position_of(params)));
    }
    if (method == "textDocument/rename") {
      const std::string& uri = uri_of(params);
      const Answer<std::vector<TextEdit>> edits =
          ws.rename(uri, position_of(params), params.at("newName").get<std::string>());
      if (const Failure* failure = std::get_if<Failure>(&edits)) {
        return error_reply(id, failure->code, failure->message);
      }
      return result_reply(id,
                          {{"changes", {{uri, to_json(std::get<std::vector<TextEdit>>(edits))}}}});
    }
    if (method == "textDocument/formatting") return answer(id, ws.formatting(uri_of(params)));
    return error_reply(id, ErrorCode::MethodNotFound, "unknown method `" + method + "`");
  }

  static void notification(Server& server, const std::string& method, const Json& params) {
    if (method == "exit") {
      server.exited_ = true;
      return;
    }
    if (!server.initialized_) return;  // the protocol drops notifications before initialize
    Workspace& ws = server.workspace_;
    if (method == "textDocument/didOpen") {
      const Json& document = params.at("textDocument");
      const std::string& uri = document.at("uri").get_ref<const std::string&>();
      ws.open(uri, document.at("text").get<std::string>());
      server.pending_.insert(uri);
    } else if (method == "textDocument/didChange") {
      const std::string& uri = uri_of(params);
      const Json& changes = params.at("contentChanges");
      // Full synchronisation: each change holds the whole text, the last one counts.
      if (!ws.is_open(uri) || !changes.is_array() || changes.empty()) return;
      ws.change(uri, changes.back().at("text").get<std::string>());
      server.pending_.insert(uri);
    } else if (method == "textDocument/didClose") {
      const std::string& uri = uri_of(params);
      ws.close(uri);
      server.pending_.insert(uri);  // publishes an empty list: the editor clears its marks
    }
    // Anything else ($/cancelRequest, $/setTrace, workspace notifications) needs no answer.
  }

  static std::string message(Server& server, std::string_view text) {
    // RFC 8259 wants UTF-8; nlohmann rejects anything else (raw bytes, lone surrogates) as a
    // parse error, which is this reply too.
    const Json message = Json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (message.is_discarded()) {
      return dump(
          error_reply(nullptr, ErrorCode::ParseError, "the message is not valid JSON (UTF-8)"));
    }
    const Json no_id;
    const Json& id = message.is_object() && message.contains("id") ? message["id"] : no_id;
    if (!message.is_object() || !message.contains("method") || !message["method"].is_string() ||
        !(id.is_null() || id.is_number_integer() || id.is_string())) {
      if (message.is_object() && !message.contains("method") && message.contains("id")) {
        return {};  // a response to a request of ours: the server sends none
      }
      return dump(error_reply(id.is_number_integer() || id.is_string() ? id : Json(nullptr),
                              ErrorCode::InvalidRequest, "not a JSON-RPC request or notification"));
    }
    const std::string& method = message["method"].get_ref<const std::string&>();
    static const Json kNoParams = Json::object();
    const Json& params = message.contains("params") ? message["params"] : kNoParams;
    const bool is_request = message.contains("id") && !id.is_null();
    try {
      if (!is_request) {
        notification(server, method, params);
        return {};
      }
      return dump(request(server, id, method, params));
    } catch (const std::exception& error) {
      // A parameter of the wrong shape: answered for a request, dropped for a notification.
      if (!is_request) return {};
      return dump(error_reply(id, ErrorCode::InvalidParams, error.what()));
    }
  }
};

Server::Server(std::string prelude_uri, diag::WarningPolicy warnings)
    : workspace_(std::move(prelude_uri), std::move(warnings)) {}

std::vector<std::string> Server::receive(std::string_view message) {
  std::string reply = Dispatch::message(*this, message);
  if (reply.empty()) return {};
  return {std::move(reply)};
}

std::string Server::unreadable_frame(std::string_view why) const {
  return dump(error_reply(nullptr, ErrorCode::ParseError, why));
}

std::vector<std::string> Server::publish_pending() {
  std::vector<std::string> out;
  for (const std::string& uri : pending_) {
    Json list =
        to_json(workspace_.is_open(uri) ? workspace_.diagnostics(uri) : std::vector<Diagnostic>{});
    out.push_back(dump({{"jsonrpc", "2.0"},
                        {"method", "textDocument/publishDiagnostics"},
                        {"params", {{"uri", uri}, {"diagnostics", std::move(list)}}}}));
  }
  pending_.clear();
  return out;
}

}  // namespace huddle::lsp
