#include "experiment/toml_subset.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>

namespace huddle::experiment::toml {

namespace {

// Arrays nested deeper than this are an error: the experiment files need two levels.
constexpr int kMaxNesting = 8;

bool is_bare_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

// A cursor over the file's bytes that knows its line and column (columns in code points, as
// SourceRange counts them).
class Scanner {
 public:
  Scanner(diag::FileId file, std::string_view text, std::vector<diag::Diagnostic>& problems)
      : file_(file), text_(text), problems_(problems) {}

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  void advance() {
    if (at_end()) return;
    const char c = text_[pos_++];
    if (c == '\n') {
      ++line_;
      column_ = 1;
    } else if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) {
      ++column_;  // a continuation byte belongs to the code point before it
    }
  }
  // Spaces and tabs.
  void skip_blanks() {
    while (peek() == ' ' || peek() == '\t') advance();
  }
  // Blanks, comments and line breaks (inside an array).
  void skip_blanks_and_lines() {
    for (;;) {
      skip_blanks();
      if (peek() == '#') skip_comment();
      if (peek() == '\n' || peek() == '\r') {
        advance();
        continue;
      }
      return;
    }
  }
  void skip_comment() {
    while (!at_end() && peek() != '\n') advance();
  }
  // To the start of the next line: after an error, or after a line's content.
  void skip_line() {
    while (!at_end() && peek() != '\n') advance();
    advance();
  }

  diag::SourceRange here() const { return {file_, line_, column_, line_, column_ + 1}; }
  diag::SourceRange from(const diag::SourceRange& start) const {
    return {file_, start.line, start.column, line_, column_};
  }

  void error(const diag::SourceRange& range, std::string message) {
    problems_.push_back(problem("EX101", range, std::move(message)));
  }

  // What is at the cursor, for a message: "`x`", "the end of the line", "the end of the file".
  std::string describe_here() const {
    if (at_end()) return "the end of the file";
    if (peek() == '\n' || peek() == '\r') return "the end of the line";
    if (peek() == '#') return "a comment";
    std::size_t end = pos_ + 1;
    while (end < text_.size() && (static_cast<unsigned char>(text_[end]) & 0xC0) == 0x80) ++end;
    return "`" + std::string(text_.substr(pos_, end - pos_)) + "`";
  }

  std::string_view rest_of_token() const {
    std::size_t end = pos_;
    while (end < text_.size() &&
           std::string_view(" \t\r\n,]#").find(text_[end]) == std::string_view::npos) {
      ++end;
    }
    return text_.substr(pos_, end - pos_);
  }

  // A key: bare or quoted. nullopt (with the error reported) when there is none.
  std::optional<std::string> key() {
    if (peek() == '"') {
      const auto text = quoted_string();
      if (text && text->empty()) error(here(), "a key cannot be empty");
      return text;
    }
    const std::size_t start = pos_;
    while (is_bare_key_char(peek())) advance();
    if (pos_ == start) {
      error(here(), "expected a key, found " + describe_here());
      return std::nullopt;
    }
    return std::string(text_.substr(start, pos_ - start));
  }

  // A "string" at the cursor, decoded.
  std::optional<std::string> quoted_string() {
    const diag::SourceRange start = here();
    advance();  // the opening quote
    std::string out;
    for (;;) {
      if (at_end() || peek() == '\n') {
        error(start, "this string has no closing `\"` on its line");
        return std::nullopt;
      }
      const char c = peek();
      advance();
      if (c == '"') return out;
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      const char e = peek();
      const diag::SourceRange escape = here();
      advance();
      switch (e) {
        case '"':
          out.push_back('"');
          break;
        case '\\':
          out.push_back('\\');
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'u': {
          std::uint32_t code = 0;
          for (int i = 0; i < 4; ++i) {
            const char h = peek();
            const int digit = h >= '0' && h <= '9'   ? h - '0'
                              : h >= 'a' && h <= 'f' ? h - 'a' + 10
                              : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                     : -1;
            if (digit < 0) {
              error(escape, "`\\u` needs four hexadecimal digits");
              return std::nullopt;
            }
            code = code * 16 + static_cast<std::uint32_t>(digit);
            advance();
          }
          append_utf8(out, code);
          break;
        }
        default:
          error(escape, "unknown escape `\\" + std::string(1, e) +
                            "` (a string knows \\\" \\\\ \\n \\t \\uXXXX)");
          return std::nullopt;
      }
    }
  }

  std::optional<Value> value(int depth) {
    Value v;
    const diag::SourceRange start = here();
    const char c = peek();
    if (c == '"') {
      auto text = quoted_string();
      if (!text) return std::nullopt;
      v.kind = Value::Kind::String;
      v.text = std::move(*text);
    } else if (c == '[') {
      if (depth >= kMaxNesting) {
        error(start, "arrays are nested too deeply (more than " + std::to_string(kMaxNesting) +
                         " levels)");
        return std::nullopt;
      }
      advance();
      v.kind = Value::Kind::Array;
      for (;;) {
        skip_blanks_and_lines();
        if (peek() == ']') {
          advance();
          break;
        }
        auto item = value(depth + 1);
        if (!item) return std::nullopt;
        v.items.push_back(std::move(*item));
        skip_blanks_and_lines();
        if (peek() == ',') {
          advance();
          continue;
        }
        if (peek() == ']') {
          advance();
          break;
        }
        error(here(), "expected `,` or `]` in this array, found " + describe_here());
        return std::nullopt;
      }
    } else {
      const std::string_view token = rest_of_token();
      if (token.empty()) {
        error(start, "expected a value, found " + describe_here());
        return std::nullopt;
      }
      if (token == "true" || token == "false") {
        v.kind = Value::Kind::Boolean;
        v.boolean = token == "true";
      } else {
        const char* first = token.data() + (token.front() == '+' ? 1 : 0);
        double number = 0;
        const auto result = std::from_chars(first, token.data() + token.size(), number);
        if (result.ec != std::errc() || result.ptr != token.data() + token.size() ||
            !std::isfinite(number)) {
          for (std::size_t i = 0; i < token.size(); ++i) advance();
          error(from(start),
                "expected a value (a \"string\", a number, true, false or an "
                "[array]), found `" +
                    std::string(token) + "`");
          return std::nullopt;
        }
        v.kind = Value::Kind::Number;
        v.number = number;
        v.text = std::string(token);
      }
      for (std::size_t i = 0; i < token.size(); ++i) advance();
    }
    v.range = from(start);
    return v;
  }

  // The end of a line's content: blanks, a comment, then the line break.
  bool end_of_line() {
    skip_blanks();
    if (peek() == '#') skip_comment();
    if (peek() == '\r') advance();
    if (at_end() || peek() == '\n') {
      advance();
      return true;
    }
    error(here(), "expected the end of the line, found " + describe_here());
    skip_line();
    return false;
  }

 private:
  static void append_utf8(std::string& out, std::uint32_t code) {
    if (code < 0x80) {
      out.push_back(static_cast<char>(code));
    } else if (code < 0x800) {
      out.push_back(static_cast<char>(0xC0 | (code >> 6)));
      out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
    } else {
      out.push_back(static_cast<char>(0xE0 | (code >> 12)));
      out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
      out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
    }
  }

  diag::FileId file_;
  std::string_view text_;
  std::vector<diag::Diagnostic>& problems_;
  std::size_t pos_ = 0;
  std::uint32_t line_ = 1;
  std::uint32_t column_ = 1;
};

std::string joined(const std::vector<std::string>& path) {
  std::string out;
  for (const std::string& part : path) out += (out.empty() ? "" : ".") + part;
  return out;
}

}  // namespace

std::string_view kind_name(Value::Kind kind) {
  switch (kind) {
    case Value::Kind::String:
      return "a string";
    case Value::Kind::Number:
      return "a number";
    case Value::Kind::Boolean:
      return "true or false";
    case Value::Kind::Array:
      return "an array";
  }
  return "a value";
}

diag::Diagnostic problem(std::string_view code, const diag::SourceRange& range,
                         std::string message) {
  diag::Diagnostic d;
  d.severity = diag::Severity::Error;
  d.code = std::string(code);
  d.message = std::move(message);
  d.range = range;
  return d;
}

std::vector<Table> parse(const diag::SourceManager& sources, diag::FileId file,
                         std::vector<diag::Diagnostic>& problems) {
  const std::string_view text = sources.file(file).text;
  std::vector<Table> tables(1);
  Scanner s(file, text, problems);
  while (!s.at_end()) {
    s.skip_blanks();
    const char c = s.peek();
    if (c == '#' || c == '\n' || c == '\r') {
      s.end_of_line();
      continue;
    }
    if (c == '[') {
      const diag::SourceRange start = s.here();
      s.advance();
      std::vector<std::string> path;
      bool ok = true;
      for (;;) {
        s.skip_blanks();
        auto part = s.key();
        if (!part) {
          ok = false;
          break;
        }
        path.push_back(std::move(*part));
        s.skip_blanks();
        if (s.peek() == '.') {
          s.advance();
          continue;
        }
        if (s.peek() == ']') {
          s.advance();
          break;
        }
        s.error(s.here(), "expected `.` or `]` in this table header, found " + s.describe_here());
        ok = false;
        break;
      }
      if (!ok) {
        s.skip_line();
        continue;
      }
      Table table;
      table.path = std::move(path);
      table.range = s.from(start);
      for (const Table& other : tables) {
        if (other.path == table.path) {
          problems.push_back(
              problem("EX102", table.range, "table `[" + joined(table.path) + "]` is given twice"));
        }
      }
      tables.push_back(std::move(table));
      s.end_of_line();
      continue;
    }
    const diag::SourceRange key_start = s.here();
    auto key = s.key();
    if (!key) {
      s.skip_line();
      continue;
    }
    const diag::SourceRange key_range = s.from(key_start);
    s.skip_blanks();
    if (s.peek() != '=') {
      s.error(s.here(), "expected `=` after the key `" + *key + "`, found " + s.describe_here());
      s.skip_line();
      continue;
    }
    s.advance();
    s.skip_blanks();
    auto value = s.value(0);
    if (!value) {
      s.skip_line();
      continue;
    }
    Table& table = tables.back();
    for (const Entry& entry : table.entries) {
      if (entry.key == *key) {
        problems.push_back(problem("EX102", key_range, "key `" + *key + "` is given twice"));
      }
    }
    table.entries.push_back({std::move(*key), key_range, std::move(*value)});
    s.end_of_line();
  }
  return tables;
}

}  // namespace huddle::experiment::toml
