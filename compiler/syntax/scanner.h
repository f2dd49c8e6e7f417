// The playbook scanner: text -> ANTLR tokens, for the generated parser.
//
// grammar/Playbook.g4 stays the definition of the tokens: this scanner reads every keyword and
// operator from the generated vocabulary and implements only the four rule shapes of the
// grammar's lexer part (whitespace, comments, NUMBER, NAME) plus UNEXPECTED_CHAR. It exists for
// speed: ANTLR's interpreted lexer took over half of a large playbook's compile time. A test
// checks that it yields exactly the generated lexer's tokens on every test input.
//
// Internal to compiler/syntax/ (it hands out ANTLR types).
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "antlr4-runtime.h"

namespace huddle::syntax {

// The tokens of valid UTF-8 `text`, scanned at construction, handed to a token stream one by
// one and then EOF. Positions follow ANTLR's conventions: lines from 1, columns and start/stop
// indices in code points from 0. Skipped text yields no token; an unexpected character yields
// an UNEXPECTED_CHAR token on the hidden channel, and so does a comment when `keep_comments`
// (the grammar skips them: the parser never asks for that). The tokens point back at this source
// (error recovery asks a token for its source), so it must outlive them.
class ScannedTokenSource : public antlr4::TokenSource {
 public:
  explicit ScannedTokenSource(std::string_view text, bool keep_comments = false);

  std::unique_ptr<antlr4::Token> nextToken() override;
  size_t getLine() const override { return line_; }
  size_t getCharPositionInLine() override { return column_; }
  antlr4::CharStream* getInputStream() override { return nullptr; }
  std::string getSourceName() override { return "playbook"; }
  antlr4::TokenFactory<antlr4::CommonToken>* getTokenFactory() override { return factory_; }

 private:
  std::vector<std::unique_ptr<antlr4::Token>> tokens_;
  std::size_t next_ = 0;
  std::size_t line_ = 1;  // where the text ends: the EOF token's position
  std::size_t column_ = 0;
  std::size_t end_index_ = 0;
  antlr4::TokenFactory<antlr4::CommonToken>* factory_ = antlr4::CommonTokenFactory::DEFAULT.get();
};

}  // namespace huddle::syntax
