// `huddle fmt`'s layout (compiler/syntax/format.h): the rules on small inputs, then every
// playbook of the repository: formatting is idempotent and never changes the IR.
#include "compiler/syntax/format.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/compile.h"
#include "compiler/syntax/parse.h"
#include "ir/ir_json.h"

namespace huddle::syntax {
namespace {

namespace fs = std::filesystem;

std::optional<std::string> fmt(const std::string& text) {
  diag::SourceManager sources;
  diag::Diagnostics diagnostics;
  return format(sources, sources.add("test.play", text), diagnostics);
}

TEST(FormatTest, PutsEachDirectiveOnItsLineAndIndentsRoleClauses) {
  EXPECT_EQ(fmt("TEAM 2 DEFAULT A PLAY A   ROLES 1 X\n    WEIGHT 1\n"
                "ROLE X BEHAVIOR roam REGION -1 -1 1 1 UTILITY -timeToBall\n"),
            "TEAM 2\nDEFAULT A\n\nPLAY A\nROLES 1 X\nWEIGHT 1\n\n"
            "ROLE X\n  BEHAVIOR roam\n  REGION -1 -1 1 1\n  UTILITY -timeToBall\n");
}

// SELECTION, ADAPT and OUTCOME are declarations at column 0, RATE and BOUNDS stay on ADAPT's
// line, DURATION is a play directive like WEIGHT, and an OUTCOME's reward keeps its sign.
TEST(FormatTest, LaysOutSelectionAdaptationAndDuration) {
  EXPECT_EQ(fmt("SELECTION weighted ADAPT exp3   RATE 0.2\n  BOUNDS 0.05 20 OUTCOME goalFor 1\n"
                "  OUTCOME goalAgainst - 1 PLAY A ROLES 1 X WEIGHT 2   DURATION 30\n"),
            "SELECTION weighted\nADAPT exp3 RATE 0.2 BOUNDS 0.05 20\nOUTCOME goalFor 1\n"
            "OUTCOME goalAgainst -1\n\nPLAY A\nROLES 1 X\nWEIGHT 2\nDURATION 30\n");
}

TEST(FormatTest, SpacesBinaryOperatorsAndBindsSignsCallsAndMembers) {
  EXPECT_EQ(fmt("PREDICATE p=ball.x>-field . length/6 and not(a)or distance( self ,ball )<1-2 "
                "HOLD 1\n"),
            "PREDICATE p = ball.x > -field.length / 6 and not (a) or distance(self, ball) < 1 - 2 "
            "HOLD 1\n");
  EXPECT_EQ(fmt("PLAY A APPLICABLE ! winning   ! losing WEIGHT -2\nFORBID A->A\n"),
            "PLAY A\nAPPLICABLE !winning !losing\nWEIGHT -2\n\nFORBID A -> A\n");
}

TEST(FormatTest, KeepsEveryCommentWhereItBelongs) {
  const std::string in =
      "# header\n"
      "\n"
      "TEAM 4 # four a side\n"
      "  # the keeper\n"
      "FIXED 1 Goalkeeper\n"
      "ROLE R\n"
      "# how it behaves\n"
      "BEHAVIOR roam    // trailing\n"
      "REGION -1 -1 1 1 UTILITY 1\n"
      "# the end\n";
  EXPECT_EQ(fmt(in),
            "# header\n"
            "\n"
            "TEAM 4  # four a side\n"
            "# the keeper\n"
            "FIXED 1 Goalkeeper\n"
            "\n"
            "ROLE R\n"
            "  # how it behaves\n"
            "  BEHAVIOR roam  // trailing\n"
            "  REGION -1 -1 1 1\n"
            "  UTILITY 1\n"
            "# the end\n");
}

TEST(FormatTest, ACommentInsideAnExpressionKeepsItsPlaceBetweenTheTokens) {
  EXPECT_EQ(fmt("PREDICATE p = a and # why\n b\nPREDICATE q = a or\n# because\nb\n"),
            "PREDICATE p = a and  # why\n    b\nPREDICATE q = a or\n    # because\n    b\n");
}

TEST(FormatTest, CollapsesBlankLinesAndAlignsTrailingCommentsAndPredicates) {
  EXPECT_EQ(fmt("\n\n\nTEAM 4 # a\nCOMM_TIMEOUT 1 # b\n\n\n\n"
                "PREDICATE a = x > 1 HOLD 1\nPREDICATE long_name = y\n\n\n"),
            "TEAM 4          # a\nCOMM_TIMEOUT 1  # b\n\n"
            "PREDICATE a         = x > 1 HOLD 1\nPREDICATE long_name = y\n");
}

TEST(FormatTest, WrapsALongRolesLineAtOneHundredColumns) {
  std::string in = "PLAY A ROLES 9";
  for (int i = 0; i < 9; ++i) in += " RoleWithALongName" + std::to_string(i);
  const std::optional<std::string> out = fmt(in + "\n");
  ASSERT_TRUE(out.has_value());
  EXPECT_EQ(*out,
            "PLAY A\n"
            "ROLES 9 RoleWithALongName0 RoleWithALongName1 RoleWithALongName2 RoleWithALongName3\n"
            "    RoleWithALongName4 RoleWithALongName5 RoleWithALongName6 RoleWithALongName7 "
            "RoleWithALongName8\n");
  EXPECT_EQ(fmt(*out), *out);
}

TEST(FormatTest, RefusesAFileWithASyntaxError) {
  diag::SourceManager sources;
  diag::Diagnostics diagnostics;
  EXPECT_FALSE(format(sources, sources.add("bad.play", "PLAY A WEIGHT heavy\n"), diagnostics));
  EXPECT_TRUE(diagnostics.has_errors());
  EXPECT_FALSE(fmt("TEAM 4 @\n"));
  EXPECT_FALSE(fmt("TEAM \xff\n"));
}

TEST(FormatTest, AnEmptyFileStaysEmpty) {
  EXPECT_EQ(fmt(""), "");
  EXPECT_EQ(fmt("\n\n  \n"), "");
}

// --- Every playbook of the repository ----------------------------------------------------------

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<fs::path> every_playbook() {
  std::vector<fs::path> files;
  for (const char* folder : {"plays", "tests"}) {
    for (const auto& entry :
         fs::recursive_directory_iterator(fs::path(HUDDLE_SOURCE_DIR) / folder)) {
      if (entry.path().extension() == ".play") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// What the compiler makes of `text`: the IR, or the codes of its diagnostics when there is none.
std::string compiled(const std::string& text) {
  diag::SourceManager sources;
  const compiler::CompileOutput output = compiler::compile(sources, sources.add("x.play", text));
  std::string out;
  for (const diag::Diagnostic& d : output.diagnostics.all()) out += d.code + " ";
  if (output.playbook) out += ir::to_json_text(*output.playbook);
  return out;
}

// Each token's kind and text; trailing spaces of comments are the one thing fmt removes.
std::vector<std::string> tokens_of(const std::string& text) {
  std::vector<std::string> out;
  for (const Token& token : tokenize(text, Comments::Keep)) {
    std::string word = token.text;
    while (!word.empty() && (word.back() == ' ' || word.back() == '\t')) word.pop_back();
    out.push_back(std::to_string(static_cast<int>(token.kind)) + word);
  }
  return out;
}

TEST(FormatTest, EveryPlaybookKeepsItsTokensAndIrAndFormatsToAFixedPoint) {
  int formatted = 0;
  for (const fs::path& path : every_playbook()) {
    SCOPED_TRACE(path.string());
    const std::string text = read_text(path);
    const std::optional<std::string> once = fmt(text);
    if (!once) continue;  // syntax errors: not formatted
    ++formatted;
    EXPECT_EQ(fmt(*once), once);
    EXPECT_EQ(tokens_of(*once), tokens_of(text));
    EXPECT_EQ(compiled(*once), compiled(text));
  }
  EXPECT_GT(formatted, 40);  // the corpus was read: the plays and most of the testdata
}

TEST(FormatTest, TheShippedPlaybooksAreFormatted) {
  for (const auto& entry : fs::directory_iterator(fs::path(HUDDLE_SOURCE_DIR) / "plays")) {
    const std::string text = read_text(entry.path());
    EXPECT_EQ(fmt(text), text) << entry.path() << ": run huddle fmt on it";
  }
}

}  // namespace
}  // namespace huddle::syntax
