// The syntax phase: text -> AST. The only code that includes ANTLR (in parse.cpp); its parse
// tree never leaves that file.
#pragma once

#include "compiler/diag/diagnostic.h"
#include "compiler/syntax/ast.h"

namespace huddle::syntax {

// Limits that keep every input cheap to reject: beyond them the file gets a clear error.
// 4 MiB: twice the 10 000-play benchmark playbook, far beyond any real one; parse trees of
// pathological inputs grow to hundreds of bytes per input byte, so the cap bounds memory too.
inline constexpr std::size_t kMaxFileBytes = 4u << 20;
inline constexpr int kMaxNesting = 128;     // parentheses and prefix operators, nested
inline constexpr int kMaxExprDepth = 256;   // operators in one expression's deepest path
inline constexpr int kMaxSyntaxErrors = 100;

// Parses one file of `sources`. Never throws and never stops at the first error: every syntax
// error is reported, each saying what was expected, and the declarations that could be
// recovered are returned.
ast::Playbook parse(const diag::SourceManager& sources, diag::FileId file,
                    diag::Diagnostics& diagnostics);

// The byte offset of the first invalid UTF-8 sequence in `text`, or npos when it is valid.
std::size_t find_invalid_utf8(std::string_view text);

}  // namespace huddle::syntax
