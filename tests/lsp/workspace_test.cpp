// The language server's answers without a client (lsp/workspace.h): diagnostics as `huddle
// check` has them, hover, definitions into the prelude, references and rename.
#include "lsp/workspace.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace huddle::lsp {
namespace {

constexpr const char* kUri = "file:///p.play";
constexpr const char* kPrelude = "untitled:prelude.play";  // a name only: nothing is read

template <class T>
const T& ok(const Answer<T>& answer) {
  if (const Failure* failure = std::get_if<Failure>(&answer)) {
    ADD_FAILURE() << failure->message;
    static const T kEmpty{};
    return kEmpty;
  }
  return std::get<T>(answer);
}

TEST(WorkspaceTest, DiagnosticsAreChecksWithUtf16Ranges) {
  Workspace ws(kPrelude);
  // `𝄞` is one code point but two UTF-16 units: the name after it is at character 11.
  ws.open(kUri, "PLAY P\nROLES 1 𝄞 Goalkeeper\nROLES 2 Goalkeeper Nobody\n");
  const std::vector<Diagnostic> list = ws.diagnostics(kUri);
  const auto with_code = [&](std::string_view code) {
    return std::find_if(list.begin(), list.end(),
                        [&](const Diagnostic& d) { return d.code == code; });
  };
  const auto unexpected = with_code("PB102");
  ASSERT_NE(unexpected, list.end());
  EXPECT_EQ(unexpected->range.start.line, 1u);
  EXPECT_EQ(unexpected->range.start.character, 8u);
  EXPECT_EQ(unexpected->range.end.character, 10u);
  const auto unknown = with_code("PB202");
  ASSERT_NE(unknown, list.end());
  EXPECT_EQ(unknown->range.start.line, 2u);
  EXPECT_EQ(unknown->range.start.character, 19u);
  EXPECT_EQ(unknown->range.end.character, 25u);

  const auto hover = ok(ws.hover(kUri, {1, 11}));
  ASSERT_TRUE(hover);
  EXPECT_NE(hover->markdown.find("ROLE Goalkeeper"), std::string::npos);
  EXPECT_EQ(hover->range.start.character, 11u);
  EXPECT_EQ(hover->range.end.character, 21u);
}

TEST(WorkspaceTest, DefinitionOfAPreludeNameIsInThePrelude) {
  Workspace ws(kPrelude);
  ws.open(kUri, "PLAY P\nAPPLICABLE fewerPlayers\nROLES 1 Goalkeeper\n");
  const std::vector<Location> found = ok(ws.definition(kUri, {1, 12}));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].uri, kPrelude);
  // And from inside the prelude, its own names resolve too.
  const std::vector<Location> again = ok(ws.definition(kPrelude, found[0].range.start));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].range.start.line, found[0].range.start.line);
  EXPECT_TRUE(ws.diagnostics(kPrelude).empty());
}

TEST(WorkspaceTest, HoverTellsAPlaysWeightApplicabilityAndRoles) {
  Workspace ws(kPrelude);
  ws.open(kUri,
          "PLAY P\nAPPLICABLE fewerPlayers !winning\nAPPLICABLE tied\nROLES 1 Goalkeeper\nWEIGHT "
          "2.5\n");
  const auto hover = ok(ws.hover(kUri, {0, 5}));
  ASSERT_TRUE(hover);
  EXPECT_NE(hover->markdown.find("weight 2.5"), std::string::npos) << hover->markdown;
  EXPECT_NE(hover->markdown.find("`fewerPlayers and not winning`, or `tied`"), std::string::npos);
  EXPECT_NE(hover->markdown.find("- 1: Goalkeeper"), std::string::npos);
}

TEST(WorkspaceTest, ReferencesAndRenameCoverEveryUse) {
  Workspace ws(kPrelude);
  ws.open(kUri, "ROLE Mine BEHAVIOR roam\nPLAY P\nROLES 1 Mine\nPLAY Q\nROLES 1 Mine\n");
  EXPECT_EQ(ok(ws.references(kUri, {2, 9}, true)).size(), 3u);
  EXPECT_EQ(ok(ws.references(kUri, {2, 9}, false)).size(), 2u);
  const std::vector<TextEdit> edits = ok(ws.rename(kUri, {0, 6}, "Theirs"));
  ASSERT_EQ(edits.size(), 3u);
  EXPECT_EQ(edits[0].new_text, "Theirs");
  EXPECT_EQ(edits[2].range.start.line, 4u);
}

TEST(WorkspaceTest, RenameRefusesThePreludeKeywordsAndTakenNames) {
  Workspace ws(kPrelude);
  ws.open(kUri, "ROLE Mine BEHAVIOR roam\nPLAY P\nROLES 2 Mine Goalkeeper\n");
  const auto code = [&](Position at, const char* name) {
    const auto answer = ws.rename(kUri, at, name);
    return std::holds_alternative<Failure>(answer) ? std::get<Failure>(answer).code
                                                   : static_cast<ErrorCode>(0);
  };
  EXPECT_EQ(code({2, 14}, "Keeper"), ErrorCode::RequestFailed);  // the prelude's Goalkeeper
  EXPECT_EQ(code({0, 6}, "ROLES"), ErrorCode::InvalidParams);
  EXPECT_EQ(code({0, 6}, "two words"), ErrorCode::InvalidParams);
  EXPECT_EQ(code({0, 6}, "Defender"), ErrorCode::RequestFailed);  // already a role
}

TEST(WorkspaceTest, OutOfRangeLinesAndUnknownDocumentsAreInvalidParams) {
  Workspace ws(kPrelude);
  ws.open(kUri, "PLAY P\n");
  EXPECT_TRUE(std::holds_alternative<Failure>(ws.hover(kUri, {99, 0})));
  EXPECT_TRUE(std::holds_alternative<Failure>(ws.hover("file:///other.play", {0, 0})));
  // A character past the line's end is the line's end, as the protocol says.
  EXPECT_TRUE(ok(ws.hover(kUri, {0, 999})).has_value());
}

TEST(WorkspaceTest, SymbolsAreThePlaybooksDeclarationsInOrder) {
  Workspace ws(kPrelude);
  ws.open(
      kUri,
      "PREDICATE far = ball.x > 1 HYSTERESIS 0.2\nROLE Mine BEHAVIOR roam\nPLAY P\nROLES 1 Mine\n");
  const std::vector<DocumentSymbol> symbols = ok(ws.symbols(kUri));
  ASSERT_EQ(symbols.size(), 3u);
  EXPECT_EQ(symbols[0].name, "far");
  EXPECT_EQ(symbols[1].name, "Mine");
  EXPECT_EQ(symbols[2].name, "P");
  EXPECT_EQ(symbols[2].kind, 5);
}

}  // namespace
}  // namespace huddle::lsp
