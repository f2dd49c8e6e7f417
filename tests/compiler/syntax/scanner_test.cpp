// The hand-written scanner must yield exactly the tokens of the lexer ANTLR generates from
// grammar/Playbook.g4, which stays the definition of the language's tokens.
#include "compiler/syntax/scanner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "PlaybookLexer.h"
#include "compiler/syntax/keywords.h"
#include "compiler/syntax/parse.h"
#include "sim/common/random.h"

namespace huddle::syntax {
namespace {

namespace fs = std::filesystem;

struct TokenView {
  std::size_t type, channel, line, column, start, stop;
  std::string text;
  bool operator==(const TokenView&) const = default;
};

std::ostream& operator<<(std::ostream& out, const TokenView& t) {
  return out << "{type " << t.type << " channel " << t.channel << " at " << t.line << ":"
             << t.column << " [" << t.start << "," << t.stop << "] `" << t.text << "`}";
}

std::vector<TokenView> drain(antlr4::TokenSource& source) {
  std::vector<TokenView> out;
  while (true) {
    std::unique_ptr<antlr4::Token> t = source.nextToken();
    const bool eof = t->getType() == antlr4::Token::EOF;
    out.push_back({t->getType(), t->getChannel(), t->getLine(), t->getCharPositionInLine(),
                   t->getStartIndex(), t->getStopIndex(), eof ? "" : t->getText()});
    if (eof) return out;
  }
}

void expect_same_tokens(const std::string& text, const std::string& what) {
  antlr4::ANTLRInputStream input(text);
  gen::PlaybookLexer generated(&input);
  generated.removeErrorListeners();
  ScannedTokenSource scanned(text);
  const std::vector<TokenView> expected = drain(generated);
  const std::vector<TokenView> actual = drain(scanned);
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(actual[i], expected[i]) << what << ", token " << i;
  }
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ScannerTest, MatchesTheGeneratedLexerOnEveryPlaybookInTheRepository) {
  const fs::path root(HUDDLE_SOURCE_DIR);
  int files = 0;
  for (const fs::path& dir : {root / "plays", root / "compiler/prelude", root / "tests/compiler"}) {
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      if (entry.path().extension() != ".play") continue;
      const std::string text = read_text(entry.path());
      if (find_invalid_utf8(text) != std::string_view::npos) continue;  // neither reads it
      expect_same_tokens(text, entry.path().string());
      ++files;
    }
  }
  EXPECT_GT(files, 50);
}

TEST(ScannerTest, MatchesTheGeneratedLexerOnTrickySpellings) {
  for (const char* text : {"", "   ", "#", "//", "/ /", "a/b", "1.", "1.5.3", ".5", "PLAYS PLAY_",
                           "and andy", "->-->", "<==>=!==!", "a\r\nb\rc", "x\f\ty", "é€😀",
                           "ROLES 1 Göalie", "__9 9__", "# comment\n// another\r\nPLAY"}) {
    expect_same_tokens(text, std::string("`") + text + "`");
  }
}

// Random soups of the language's pieces and of arbitrary code points.
TEST(ScannerTest, MatchesTheGeneratedLexerOnRandomText) {
  const std::vector<std::string> pieces = {
      "PLAY", "ROLES",   "WEIGHT", "and", "or", "not", "true", "x",  "_a1", "42", "0.25", "1.",
      "->",   "-",       ">",      "<=",  "=",  "==",  "!",    "!=", "(",   ")",  ",",    ".",
      "#c\n", "//c\r\n", " ",      "\n",  "\t", "@",   "é",    "€",  "😀",   "/",  "*",    "+"};
  sim::Random random(20261212);
  for (int round = 0; round < 300; ++round) {
    std::string text;
    const auto length = random.below(60);
    for (std::uint64_t i = 0; i < length; ++i) text += pieces[random.below(pieces.size())];
    expect_same_tokens(text, "round " + std::to_string(round));
  }
}

// The keyword lists the formatter and the language server lay out and complete by
// (keywords.h) are the grammar's upper-case keywords, each in one list exactly.
TEST(KeywordsTest, TheListsHoldEveryUpperCaseKeywordOfTheGrammarOnce) {
  antlr4::ANTLRInputStream nothing("");
  gen::PlaybookLexer lexer(&nothing);
  const antlr4::dfa::Vocabulary& vocabulary = lexer.getVocabulary();
  std::multiset<std::string> listed;
  for (std::string_view k : kDeclarationKeywords) listed.emplace(k);
  for (std::string_view k : kPlayDirectiveKeywords) listed.emplace(k);
  for (std::string_view k : kRoleClauseKeywords) listed.emplace(k);
  for (std::string_view k : kOptionKeywords) listed.emplace(k);
  std::multiset<std::string> grammar;
  for (std::size_t type = 1; type <= vocabulary.getMaxTokenType(); ++type) {
    const std::string literal = vocabulary.getLiteralName(type);
    if (literal.size() < 3) continue;
    const std::string text = literal.substr(1, literal.size() - 2);
    const auto upper = [](char c) { return (c >= 'A' && c <= 'Z') || c == '_'; };
    if (std::all_of(text.begin(), text.end(), upper)) {
      grammar.insert(text);
    }
  }
  EXPECT_EQ(listed, grammar);
}

}  // namespace
}  // namespace huddle::syntax
