#include "compiler/syntax/scanner.h"

#include <array>
#include <string>
#include <unordered_map>

#include "PlaybookLexer.h"

namespace huddle::syntax {
namespace {

using gen::PlaybookLexer;

// The grammar's literal tokens ('PLAY', 'and', '->', '('…) by their text, read once from the
// generated vocabulary so that a keyword added to the grammar needs no change here.
struct Literals {
  std::unordered_map<std::string, std::size_t> words;      // keywords: NAME-shaped literals
  std::unordered_map<std::string, std::size_t> operators;  // the rest, one or two characters

  Literals() {
    // The vocabulary is static in the generated lexer, reached through an instance.
    antlr4::ANTLRInputStream nothing("");
    PlaybookLexer lexer(&nothing);
    const antlr4::dfa::Vocabulary& vocabulary = lexer.getVocabulary();
    for (std::size_t type = 1; type <= vocabulary.getMaxTokenType(); ++type) {
      const std::string literal = vocabulary.getLiteralName(type);
      if (literal.size() < 3) continue;  // not a literal token (NAME, NUMBER…)
      const std::string text = literal.substr(1, literal.size() - 2);
      const bool word = is_name_start(text[0]);
      (word ? words : operators).emplace(text, type);
    }
  }

  static bool is_name_start(char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
  }
};

const Literals& literals() {
  static const Literals table;
  return table;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_name_char(char c) { return Literals::is_name_start(c) || is_digit(c); }

// The length in bytes of the UTF-8 sequence that starts with `lead` (the text is valid).
std::size_t sequence_length(unsigned char lead) {
  if (lead < 0x80) return 1;
  if ((lead & 0xE0) == 0xC0) return 2;
  if ((lead & 0xF0) == 0xE0) return 3;
  return 4;
}

class Scanner {
 public:
  Scanner(std::string_view text, antlr4::TokenSource* source, bool keep_comments)
      : text_(text), source_(source), keep_comments_(keep_comments) {}

  std::size_t line() const { return line_; }
  std::size_t column() const { return column_; }
  std::size_t index() const { return index_; }

  std::vector<std::unique_ptr<antlr4::Token>> run() {
    while (at_ < text_.size()) {
      const char c = text_[at_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f') {
        advance(1);  // WHITESPACE : [ \t\r\n\f]+ -> skip
      } else if (c == '#' || (c == '/' && peek(1) == '/')) {
        comment();  // COMMENT : ('#' | '//') ~[\r\n]* -> skip
      } else if (is_digit(c)) {
        number();
      } else if (Literals::is_name_start(c)) {
        name();
      } else {
        punctuation();
      }
    }
    return std::move(tokens_);
  }

 private:
  char peek(std::size_t ahead) const {
    return at_ + ahead < text_.size() ? text_[at_ + ahead] : '\0';
  }

  // Moves over `bytes` bytes of ASCII (or one whole UTF-8 sequence), keeping lines and code
  // point positions as ANTLR counts them: a new line after each '\n'.
  void advance(std::size_t bytes) {
    for (std::size_t i = 0; i < bytes; ++i) {
      const auto byte = static_cast<unsigned char>(text_[at_ + i]);
      if ((byte & 0xC0) == 0x80) continue;  // continuation: same code point
      ++index_;
      if (byte == '\n') {
        ++line_;
        column_ = 0;
      } else {
        ++column_;
      }
    }
    at_ += bytes;
  }

  void emit(std::size_t type, std::size_t bytes,
            std::size_t channel = antlr4::Token::DEFAULT_CHANNEL) {
    const std::size_t start = index_;
    const std::size_t line = line_;
    const std::size_t column = column_;
    std::string text(text_.substr(at_, bytes));
    advance(bytes);
    auto token = std::make_unique<antlr4::CommonToken>(
        std::pair<antlr4::TokenSource*, antlr4::CharStream*>{source_, nullptr}, type, channel,
        start, index_ - 1);
    token->setText(std::move(text));
    token->setLine(line);
    token->setCharPositionInLine(column);
    tokens_.push_back(std::move(token));
  }

  // Skipped for the parser; kept, off its channel, for the formatter.
  void comment() {
    std::size_t end = at_;
    while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
    if (keep_comments_) {
      emit(PlaybookLexer::COMMENT, end - at_, antlr4::Token::HIDDEN_CHANNEL);
    } else {
      advance(end - at_);
    }
  }

  // NUMBER : [0-9]+ ('.' [0-9]+)?
  void number() {
    std::size_t end = at_;
    while (end < text_.size() && is_digit(text_[end])) ++end;
    if (end + 1 < text_.size() && text_[end] == '.' && is_digit(text_[end + 1])) {
      ++end;
      while (end < text_.size() && is_digit(text_[end])) ++end;
    }
    emit(PlaybookLexer::NUMBER, end - at_);
  }

  // NAME : [A-Za-z_] [A-Za-z0-9_]* — unless the whole word is a keyword, which the grammar
  // lists first and so wins a match of equal length.
  void name() {
    std::size_t end = at_ + 1;
    while (end < text_.size() && is_name_char(text_[end])) ++end;
    const std::string word(text_.substr(at_, end - at_));
    const auto keyword = literals().words.find(word);
    const std::size_t type = keyword == literals().words.end()
                                 ? static_cast<std::size_t>(PlaybookLexer::NAME)
                                 : keyword->second;
    emit(type, end - at_);
  }

  // The operators, longest match first; anything else is one UNEXPECTED_CHAR code point.
  void punctuation() {
    const auto& operators = literals().operators;
    if (at_ + 1 < text_.size()) {
      const auto two = operators.find(std::string(text_.substr(at_, 2)));
      if (two != operators.end()) return emit(two->second, 2);
    }
    const auto one = operators.find(std::string(1, text_[at_]));
    if (one != operators.end()) return emit(one->second, 1);
    emit(PlaybookLexer::UNEXPECTED_CHAR, sequence_length(static_cast<unsigned char>(text_[at_])),
         antlr4::Token::HIDDEN_CHANNEL);
  }

  std::string_view text_;
  antlr4::TokenSource* source_;
  bool keep_comments_;
  std::size_t at_ = 0;     // byte offset
  std::size_t index_ = 0;  // code point offset
  std::size_t line_ = 1;
  std::size_t column_ = 0;  // code points since the line's start
  std::vector<std::unique_ptr<antlr4::Token>> tokens_;
};

}  // namespace

ScannedTokenSource::ScannedTokenSource(std::string_view text, bool keep_comments) {
  Scanner scanner(text, this, keep_comments);
  tokens_ = scanner.run();
  line_ = scanner.line();
  column_ = scanner.column();
  end_index_ = scanner.index();
}

std::unique_ptr<antlr4::Token> ScannedTokenSource::nextToken() {
  if (next_ < tokens_.size()) return std::move(tokens_[next_++]);
  // EOF, where the text ends, as ANTLR's lexer makes it.
  auto eof = std::make_unique<antlr4::CommonToken>(
      std::pair<antlr4::TokenSource*, antlr4::CharStream*>{this, nullptr}, antlr4::Token::EOF,
      antlr4::Token::DEFAULT_CHANNEL, end_index_, end_index_ - 1);
  eof->setLine(line_);
  eof->setCharPositionInLine(column_);
  return eof;
}

}  // namespace huddle::syntax
