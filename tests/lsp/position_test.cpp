// LSP positions (UTF-16 code units) against the compiler's (code points): lsp/position.h.
#include "lsp/position.h"

#include <gtest/gtest.h>

namespace huddle::lsp {
namespace {

// `é` is one code point, two UTF-8 bytes, one UTF-16 unit; `𝄞` is one code point, four bytes,
// two UTF-16 units (a surrogate pair).
constexpr std::string_view kLine = "# é𝄞 Goalkeeper";

TEST(PositionTest, AsciiColumnsAreOffsetsMinusOne) {
  EXPECT_EQ(utf16_offset("ROLES 1 Goalkeeper", 9), 8u);
  EXPECT_EQ(column_at("ROLES 1 Goalkeeper", 8), 9u);
}

TEST(PositionTest, NonAsciiTextBeforeANameShiftsTheUtf16Offset) {
  // Columns: # 1, space 2, é 3, 𝄞 4, space 5, G 6.
  EXPECT_EQ(utf16_offset(kLine, 3), 2u);
  EXPECT_EQ(utf16_offset(kLine, 4), 3u);
  EXPECT_EQ(utf16_offset(kLine, 5), 5u);  // the pair counts twice
  EXPECT_EQ(utf16_offset(kLine, 6), 6u);
  EXPECT_EQ(column_at(kLine, 6), 6u);
  EXPECT_EQ(column_at(kLine, 5), 5u);
}

TEST(PositionTest, AnOffsetInsideASurrogatePairIsThePairsColumn) {
  EXPECT_EQ(column_at(kLine, 4), 4u);
}

TEST(PositionTest, PastTheEndClampsToTheLineEnd) {
  EXPECT_EQ(column_at("abc", 99), 4u);
  EXPECT_EQ(utf16_offset("abc", 99), 3u);
}

TEST(PositionTest, RangesConvertBothWaysAndLinesPastTheEndAreRefused) {
  diag::SourceManager sources;
  const diag::FileId file = sources.add("p.play", "# é𝄞\nROLES 1 Goalkeeper\n");
  const Range range = to_lsp(sources, diag::SourceRange{file, 1, 3, 1, 5});
  EXPECT_EQ(range.start.line, 0u);
  EXPECT_EQ(range.start.character, 2u);
  EXPECT_EQ(range.end.character, 5u);
  const std::optional<Place> place = from_lsp(sources, file, {1, 8});
  ASSERT_TRUE(place);
  EXPECT_EQ(place->line, 2u);
  EXPECT_EQ(place->column, 9u);
  EXPECT_TRUE(from_lsp(sources, file, {2, 0}));  // the empty line after the last line break
  EXPECT_FALSE(from_lsp(sources, file, {3, 0}));
  EXPECT_EQ(to_lsp(sources, diag::SourceRange{file}).end.character, 0u);  // a whole-file range
}

}  // namespace
}  // namespace huddle::lsp
