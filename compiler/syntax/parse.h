// The syntax phase: text -> AST. The only code that includes ANTLR (in parse.cpp); its parse
// tree never leaves that file.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/syntax/ast.h"

namespace huddle::syntax {

// Limits that keep every input cheap to reject: beyond them the file gets a clear error.
// 4 MiB: twice the 10 000-play benchmark playbook, far beyond any real one; parse trees of
// pathological inputs grow to hundreds of bytes per input byte, so the cap bounds memory too.
inline constexpr std::size_t kMaxFileBytes = 4u << 20;
inline constexpr int kMaxNesting = 128;    // parentheses and prefix operators, nested
inline constexpr int kMaxExprDepth = 256;  // operators in one expression's deepest path
inline constexpr int kMaxSyntaxErrors = 100;

// Parses one file of `sources`. Never throws and never stops at the first error: every syntax
// error is reported, each saying what was expected, and the declarations that could be
// recovered are returned.
ast::Playbook parse(const diag::SourceManager& sources, diag::FileId file,
                    diag::Diagnostics& diagnostics);

// One token as the parser sees it, for tools that need the words before a position (the language
// server's completion) without a second lexer.
struct Token {
  enum class Kind : std::uint8_t {
    Keyword,  // PLAY, ROLES… and the expression words and, or, not, true, false
    Name,
    Number,
    Symbol,   // an operator or punctuation: `->`, `=`, `!`, `.`, `(`…
    Comment,  // `# …` or `// …` to the end of its line; only from tokenize(…, Comments::Keep)
  };
  Kind kind = Kind::Symbol;
  std::string text;
  diag::SourceRange range;  // in file 0; columns in code points, as every range
};

enum class Comments : std::uint8_t { Skip, Keep };

// The tokens of `text` in order, unexpected characters left out, comments too unless `comments`
// is Keep (the formatter's case). Empty when the text is not valid UTF-8 or larger than
// kMaxFileBytes (the scanner reads neither).
std::vector<Token> tokenize(std::string_view text, Comments comments = Comments::Skip);

// The byte offset of the first invalid UTF-8 sequence in `text`, or npos when it is valid.
std::size_t find_invalid_utf8(std::string_view text);

}  // namespace huddle::syntax
