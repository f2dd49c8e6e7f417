#include "compiler/syntax/format.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "compiler/syntax/keywords.h"
#include "compiler/syntax/parse.h"

namespace huddle::syntax {
namespace {

// The layout's figures (docs/language.md, "Layout").
constexpr std::size_t kMaxWidth = 100;          // columns a line may take before it wraps
constexpr std::size_t kClauseIndent = 2;        // a ROLE's clauses
constexpr std::size_t kContinuationIndent = 4;  // a wrapped line, beyond its statement's indent
constexpr std::size_t kCommentGap = 2;          // spaces before the trailing comments of a run

// What a token does to the line it is on: every declaration and directive starts a line of
// its own (the grammar delimits them by their keyword, so this is always safe).
enum class Starts : std::uint8_t { No, Declaration, PlayDirective, RoleClause };

Starts starts_line(const Token& token) {
  if (token.kind != Token::Kind::Keyword) return Starts::No;
  const auto in = [&](const auto& words) {
    return std::find(words.begin(), words.end(), token.text) != words.end();
  };
  if (in(kDeclarationKeywords)) return Starts::Declaration;
  if (in(kPlayDirectiveKeywords)) return Starts::PlayDirective;
  if (in(kRoleClauseKeywords)) return Starts::RoleClause;
  return Starts::No;  // HYSTERESIS, HOLD and the expression words stay on their line
}

// PLAY and ROLE span several lines: a blank line sets them apart from their neighbours.
bool is_block(std::string_view keyword) { return keyword == "PLAY" || keyword == "ROLE"; }

std::string_view trim_end(std::string_view text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\f')) {
    text.remove_suffix(1);
  }
  return text;
}

struct Line {
  std::size_t indent = 0;
  std::string code;                // empty on a blank line and on an own-line comment
  std::string comment;             // the own-line comment, or the code's trailing one
  bool continues = false;          // goes on with the statement of the line before
  std::size_t comment_column = 0;  // where a trailing comment starts (set by the alignment)
};

// A line to fill with code, or an own-line comment.
Line line_of(std::size_t indent, std::string comment, bool continues) {
  Line line;
  line.indent = indent;
  line.comment = std::move(comment);
  line.continues = continues;
  return line;
}

class Layout {
 public:
  void add(const Token& token) {
    const std::uint32_t line = token.range.line;
    const bool gap = last_line_ != 0 && line > last_line_ + 1;  // a blank line in between
    if (token.kind == Token::Kind::Comment) {
      if (open_ && line == last_line_) {
        current_.comment = trim_end(token.text);  // trailing: stays on its line, which it ends
        close_line();
      } else {
        pending_.push_back({std::string(trim_end(token.text)), gap});
      }
      last_line_ = line;
      return;
    }
    const Starts starts = starts_line(token);
    if (starts != Starts::No) {
      close_line();
      const std::size_t indent = starts == Starts::RoleClause ? kClauseIndent : 0;
      bool set_apart = false;
      if (starts == Starts::Declaration) {
        set_apart =
            !last_declaration_.empty() && (is_block(token.text) || is_block(last_declaration_));
        last_declaration_ = token.text;
      }
      flush_comments(indent, gap, set_apart, false);
      open_line(indent, token, false);
      statement_indent_ = indent;
      statement_ = token.text;
    } else if (!open_ || !pending_.empty()) {
      // After a trailing comment, or an own-line comment inside the statement: a continuation.
      close_line();
      const std::size_t indent = statement_indent_ + kContinuationIndent;
      flush_comments(indent, gap, false, true);
      open_line(indent, token, true);
    } else if (!needs_space(token)) {
      append(token, "");
    } else if (current_.indent + current_.code.size() + 1 + token.text.size() > kMaxWidth &&
               tokens_on_line_ > 1) {
      close_line();
      open_line(statement_indent_ + kContinuationIndent, token, true);
    } else {
      append(token, " ");
    }
    last_line_ = line;
  }

  std::string finish() {
    close_line();
    flush_comments(0, false, false, false);
    align_predicates();
    align_trailing_comments();
    std::string out;
    for (const Line& line : lines_) {
      if (!line.code.empty() || !line.comment.empty()) out.append(line.indent, ' ');
      out += line.code;
      if (!line.code.empty() && !line.comment.empty()) out.append(comment_pad(line), ' ');
      out += line.comment;
      out += '\n';
    }
    return out;
  }

 private:
  struct Pending {
    std::string text;
    bool blank_before = false;
  };

  // `(`, `.`, `!` and a unary minus bind to what follows; `,`, `)` and `.` to what precedes;
  // a call's `(` to its name. One space everywhere else, binary operators included.
  bool needs_space(const Token& token) const {
    const std::string_view text = token.text;
    if (text == "," || text == ")" || text == ".") return false;
    if (previous_ == "(" || previous_ == "!" || previous_ == "." || previous_unary_minus_) {
      return false;
    }
    return !(text == "(" && previous_kind_ == Token::Kind::Name);
  }

  // Whether a `-` after the previous token is a sign rather than a subtraction.
  bool minus_is_unary() const {
    // Signed numbers only.
    if (statement_ == "REGION" || statement_ == "WEIGHT" || statement_ == "OUTCOME") return true;
    if (previous_kind_ == Token::Kind::Name || previous_kind_ == Token::Kind::Number) return false;
    return previous_ != ")" && previous_ != "true" && previous_ != "false";
  }

  void open_line(std::size_t indent, const Token& token, bool continues) {
    current_ = line_of(indent, "", continues);
    open_ = true;
    tokens_on_line_ = 0;
    append(token, "");
  }

  void append(const Token& token, std::string_view space) {
    const bool unary = token.text == "-" && minus_is_unary();
    current_.code += space;
    current_.code += token.text;
    ++tokens_on_line_;
    previous_ = token.text;
    previous_kind_ = token.kind;
    previous_unary_minus_ = unary;
  }

  void close_line() {
    if (!open_) return;
    lines_.push_back(std::move(current_));
    open_ = false;
  }

  // At most one blank line in a row, none at the start.
  void blank_line() {
    if (!lines_.empty() && (!lines_.back().code.empty() || !lines_.back().comment.empty())) {
      lines_.push_back({});
    }
  }

  // The own-line comments waiting for the line that follows them, at that line's indent, with
  // the blank lines the input had among them (and one before them if `set_apart`).
  void flush_comments(std::size_t indent, bool gap_before_token, bool set_apart, bool continues) {
    if (set_apart) blank_line();
    for (const Pending& comment : pending_) {
      if (comment.blank_before) blank_line();
      lines_.push_back(line_of(indent, comment.text, continues));
    }
    if (gap_before_token) blank_line();
    pending_.clear();
  }

  // A run of one-line PREDICATEs, with nothing between them, aligns its `=` (as the prelude).
  void align_predicates() {
    const auto single_predicate = [&](std::size_t i) {
      return lines_[i].code.starts_with("PREDICATE ") &&
             (i + 1 == lines_.size() || !lines_[i + 1].continues);
    };
    for (std::size_t begin = 0; begin < lines_.size();) {
      std::size_t end = begin;
      std::size_t width = 0;
      while (end < lines_.size() && single_predicate(end)) {
        width = std::max(width, name_end(lines_[end]));
        ++end;
      }
      for (std::size_t i = begin; i < end; ++i) {
        lines_[i].code.insert(name_end(lines_[i]), width - name_end(lines_[i]), ' ');
      }
      begin = std::max(end, begin + 1);
    }
  }

  // Where a PREDICATE line's name ends (its `=` follows one space later).
  static std::size_t name_end(const Line& line) {
    return line.code.find(' ', std::string_view("PREDICATE ").size());
  }

  // A run of lines that each end with a comment starts those comments in one column.
  void align_trailing_comments() {
    const auto trailing = [&](std::size_t i) {
      return !lines_[i].code.empty() && !lines_[i].comment.empty();
    };
    for (std::size_t begin = 0; begin < lines_.size();) {
      std::size_t end = begin;
      std::size_t column = 0;
      while (end < lines_.size() && trailing(end)) {
        column = std::max(column, lines_[end].indent + lines_[end].code.size() + kCommentGap);
        ++end;
      }
      for (std::size_t i = begin; i < end; ++i) lines_[i].comment_column = column;
      begin = std::max(end, begin + 1);
    }
  }

  static std::size_t comment_pad(const Line& line) {
    return line.comment_column - line.indent - line.code.size();
  }

  std::vector<Line> lines_;
  Line current_;
  bool open_ = false;  // current_ holds a line of code not yet closed
  std::size_t tokens_on_line_ = 0;
  std::size_t statement_indent_ = 0;  // of the line that started the current statement
  std::string statement_;             // its keyword
  std::string last_declaration_;      // the keyword of the last declaration
  std::string previous_;              // the last code token's text, and its kind
  Token::Kind previous_kind_ = Token::Kind::Symbol;
  bool previous_unary_minus_ = false;
  std::uint32_t last_line_ = 0;  // the input line of the last token, comments included
  std::vector<Pending> pending_;
};

}  // namespace

std::optional<std::string> format(const diag::SourceManager& sources, diag::FileId file,
                                  diag::Diagnostics& diagnostics) {
  diag::Diagnostics syntax;
  parse(sources, file, syntax);
  if (syntax.has_errors()) {
    diagnostics.append(syntax);
    return std::nullopt;
  }
  Layout layout;
  for (const Token& token : tokenize(sources.file(file).text, Comments::Keep)) layout.add(token);
  return layout.finish();
}

}  // namespace huddle::syntax
