// The language server's documents and answers, in the protocol's terms (URIs, UTF-16 positions)
// but free of JSON: server_json.cpp turns requests into calls here and the results into JSON.
// Every answer comes from the compiler's analysis of the document (compiler/compile.h): the
// same diagnostics as `huddle check`, the scope and references of the semantic model.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "compiler/compile.h"
#include "lsp/completion.h"
#include "lsp/position.h"
#include "lsp/symbols.h"

namespace huddle::lsp {

// JSON-RPC and LSP error codes the answers use.
enum class ErrorCode : int {
  ParseError = -32700,
  InvalidRequest = -32600,
  MethodNotFound = -32601,
  InvalidParams = -32602,
  ServerNotInitialized = -32002,
  RequestFailed = -32803,
};

// A refused request: the error reply's code and message.
struct Failure {
  ErrorCode code = ErrorCode::InvalidParams;
  std::string message;
};

template <class T>
using Answer = std::variant<T, Failure>;

struct Location {
  std::string uri;
  Range range;
};

struct RelatedInformation {
  Location location;
  std::string message;
};

struct Diagnostic {
  Range range;
  int severity = 1;  // the protocol's: 1 error, 2 warning, 3 information (a note of its own)
  std::string code;  // PB…
  std::string message;
  std::vector<RelatedInformation> related;  // the compiler's notes
};

struct Hover {
  std::string markdown;
  Range range;  // the name hovered
};

struct DocumentSymbol {
  std::string name;
  std::string detail;
  int kind = 0;  // the protocol's SymbolKind: 5 class (a play), 11 interface (a role), 12 function
  Range range;   // the whole declaration
  Range selection;  // its name
};

struct TextEdit {
  Range range;
  std::string new_text;
};

struct RenameTarget {
  Range range;
  std::string placeholder;
};

// file:// URI of an absolute path, with the bytes a URI may not hold percent-encoded.
std::string file_uri(std::string_view path);

class Workspace {
 public:
  // `prelude_uri` is where the server put the prelude's text for the editor to open, read-only;
  // `warnings` is `huddle check`'s -Wno-/-Werror, for the documents' diagnostics.
  explicit Workspace(std::string prelude_uri, diag::WarningPolicy warnings = {});

  const std::string& prelude_uri() const { return prelude_uri_; }
  bool is_prelude(std::string_view uri) const;

  void open(const std::string& uri, std::string text);
  // Replaces an open document's whole text (the server asks for full synchronisation).
  void change(const std::string& uri, std::string text);
  void close(const std::string& uri);
  bool is_open(const std::string& uri) const { return documents_.contains(uri); }

  // The document's diagnostics, `huddle check`'s; none for the prelude, which has no errors.
  std::vector<Diagnostic> diagnostics(const std::string& uri);

  Answer<std::optional<Hover>> hover(const std::string& uri, Position position);
  Answer<std::vector<Location>> definition(const std::string& uri, Position position);
  Answer<std::vector<Location>> references(const std::string& uri, Position position,
                                           bool include_declaration);
  Answer<std::vector<CompletionItem>> completion(const std::string& uri, Position position);
  Answer<std::vector<DocumentSymbol>> symbols(const std::string& uri);
  Answer<std::optional<RenameTarget>> prepare_rename(const std::string& uri, Position position);
  // The edits of the one document that declares the name: a playbook's own names only.
  Answer<std::vector<TextEdit>> rename(const std::string& uri, Position position,
                                       const std::string& new_name);
  // `huddle fmt`'s layout of the document: one edit over the whole text, or none when it is
  // already formatted. A document with syntax errors is refused (its diagnostics say why).
  Answer<std::vector<TextEdit>> formatting(const std::string& uri);

 private:
  struct Document {
    std::string text;
    std::unique_ptr<const compiler::Analysis> analysis;  // null until asked, after each change
  };
  // Where a request points: the analysis that holds the document, and the document's file in it.
  struct Target {
    const compiler::Analysis* analysis = nullptr;
    diag::FileId file = 0;
    std::string_view text;
  };
  struct Pointed {
    Target target;
    Place place;
  };

  Answer<Target> target(const std::string& uri);
  Answer<Pointed> pointed(const std::string& uri, Position position);
  std::string uri_of(const compiler::Analysis& analysis, diag::FileId file,
                     const std::string& document_uri) const;
  Location location(const Target& target, const std::string& uri,
                    const diag::SourceRange& range) const;
  std::string hover_text(const compiler::Analysis& analysis, Symbol symbol) const;
  Answer<Symbol> renamable(const Pointed& at, const std::string& uri, Occurrence& occurrence);

  std::string prelude_uri_;
  diag::WarningPolicy warnings_;
  std::map<std::string, Document, std::less<>> documents_;
  // The prelude analysed on its own (with an empty playbook), for requests inside the prelude.
  std::unique_ptr<const compiler::Analysis> prelude_analysis_;
};

}  // namespace huddle::lsp
