// The driver (compiler/compile.*): prelude + file -> diagnostics in position order, and the IR
// exactly when there is no error.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "tests/compiler/sema/sema_test_util.h"

namespace huddle {
namespace {

namespace fs = std::filesystem;
using testing_util::compile;
using testing_util::Compiled;

// McMillen & Veloso, Fig. 2, verbatim, as a file of its own.
constexpr const char* kFig2 =
    "PLAY StrongDefense\n"
    "APPLICABLE fewerPlayers\n"
    "APPLICABLE secondHalf winningBy2OrMoreGoals\n"
    "ROLES 1 Goalkeeper\n"
    "ROLES 2 Goalkeeper Defender\n"
    "ROLES 3 Goalkeeper Defender Independent\n"
    "ROLES 4 Goalkeeper Defender Midfielder Independent\n"
    "WEIGHT 3\n";

TEST(CompileTest, Fig2CompilesVerbatimWithOnlyTheImplicitDefaultNote) {
  const Compiled c = compile(kFig2, "fig2.play");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  ASSERT_EQ(c.diagnostics().size(), 1u) << c.dump();
  const diag::Diagnostic& note = c.diagnostics().front();
  EXPECT_EQ(note.code, "PB902");
  EXPECT_EQ(note.severity, diag::Severity::Note);
  EXPECT_EQ(note.message,
            "no `DEFAULT` is given; the first play `StrongDefense` is the default play");
  EXPECT_EQ(note.range.line, 1u);
  EXPECT_EQ(note.range.column, 6u);
  // StrongDefense is the default, so it is not "unselectable" (no PB501).
  const ir::Playbook& ir = c.ir();
  EXPECT_EQ(ir.default_play, 0);
  ASSERT_EQ(ir.plays.size(), 1u);
  const ir::Play& play = ir.plays[0];
  EXPECT_EQ(play.name, "StrongDefense");
  EXPECT_EQ(play.weight, 3.0);
  ASSERT_EQ(play.applicable.size(), 2u);
  EXPECT_EQ(play.applicable[0].size(), 1u);
  ASSERT_EQ(play.applicable[1].size(), 2u);
  EXPECT_EQ(ir.predicates[static_cast<std::size_t>(play.applicable[1][0].predicate)].name,
            "secondHalf");
  EXPECT_EQ(ir.predicates[static_cast<std::size_t>(play.applicable[1][1].predicate)].name,
            "winningBy2OrMoreGoals");
  ASSERT_EQ(play.roles_for_count.size(), 4u);
  std::vector<std::string> four;
  for (const std::int32_t role : play.roles_for_count[3]) {
    four.push_back(ir.roles[static_cast<std::size_t>(role)].name);
  }
  EXPECT_EQ(four,
            (std::vector<std::string>{"Goalkeeper", "Defender", "Midfielder", "Independent"}));
}

TEST(CompileTest, ExamplePlaybooksCompileWithoutErrorsOrWarnings) {
  for (const auto& entry : fs::directory_iterator(testing_util::source_dir() / "plays")) {
    if (entry.path().extension() != ".play") continue;
    const Compiled c = compile(testing_util::read_file(entry.path()), entry.path().string());
    EXPECT_TRUE(c.output.playbook) << entry.path();
    EXPECT_EQ(c.output.diagnostics.warning_count(), 0u) << entry.path() << "\n" << c.dump();
    for (const diag::Diagnostic& d : c.diagnostics()) {
      EXPECT_EQ(d.code, "PB902") << entry.path() << "\n" << c.dump();
    }
  }
}

TEST(CompileTest, ReportsEveryErrorInPositionOrderAndNoIr) {
  const Compiled c = compile(
      "PLAY A\n"
      "ROLES 1 Golie\n"          // PB202
      "APPLICABLE firstHalff\n"  // PB201
      "PLAY B\n"
      "ROLES 2 Defender\n"  // PB301
      "DEFAULT C\n");       // PB204
  EXPECT_FALSE(c.output.playbook);
  std::vector<std::string> codes;
  std::uint32_t last_line = 0;
  for (const diag::Diagnostic& d : c.diagnostics()) {
    codes.push_back(d.code);
    EXPECT_GE(d.range.line, last_line) << c.dump();
    last_line = d.range.line;
  }
  for (const char* code : {"PB202", "PB201", "PB301", "PB204", "PB304"}) {
    EXPECT_NE(std::find(codes.begin(), codes.end(), code), codes.end()) << code << "\n" << c.dump();
  }
}

TEST(CompileTest, WarningsAloneStillGiveIr) {
  const Compiled c = compile(
      "PREDICATE ballAhead = ball.x > 0\n"
      "DEFAULT Solo\nTEAM 1 PLAY Solo ROLES 1 Independent\n"
      "PLAY Ahead APPLICABLE ballAhead ROLES 1 Striker WEIGHT 2\n");
  ASSERT_EQ(c.with_code("PB503").size(), 1u) << c.dump();
  EXPECT_TRUE(c.output.playbook);
}

TEST(CompileTest, SyntaxErrorsDoNotAlsoReportAMissingPlay) {
  const Compiled c = compile("PLAY\n");
  EXPECT_FALSE(c.output.playbook);
  EXPECT_FALSE(c.with_code("PB103").empty()) << c.dump();
  EXPECT_TRUE(c.with_code("PB210").empty()) << c.dump();
  const Compiled empty = compile("# nothing but a comment\n");
  ASSERT_EQ(empty.with_code("PB210").size(), 1u) << empty.dump();
  EXPECT_FALSE(empty.with_code("PB210")[0]->range.valid());
}

TEST(CompileTest, DeepExpressionsDoNotExhaustTheStack) {
  // The parser bounds parentheses (128 deep) and a chain's left spine (256 long), but a chain
  // under each `not (…)` still makes a tree tens of thousands of nodes deep: every phase after
  // the parser must walk it without recursion.
  constexpr int kLevels = 100;
  constexpr int kChain = 40;
  std::string expr = "half == 2";
  for (int level = 0; level < kLevels; ++level) {
    std::string chain = "not (" + expr + ")";
    for (int i = 0; i < kChain; ++i) chain += " and tied";
    expr = std::move(chain);
  }
  const Compiled c = compile("PREDICATE deep = " + expr +
                             "\nDEFAULT Solo\nTEAM 1 PLAY Solo ROLES 1 Independent\n"
                             "PLAY Deep APPLICABLE deep firstHalf ROLES 1 Striker WEIGHT 2\n");
  ASSERT_TRUE(c.output.playbook) << c.dump();
  const ir::Playbook& ir = c.ir();
  const auto deep = std::find_if(ir.predicates.begin(), ir.predicates.end(),
                                 [](const ir::Predicate& p) { return p.name == "deep"; });
  ASSERT_NE(deep, ir.predicates.end());
  // half, 2, ==; then per level a `not` and, per link of the chain, `tied` and `and`.
  EXPECT_EQ(deep->expr.nodes.size(), 3u + kLevels * (1u + 2u * kChain));
}

TEST(CompileTest, SeveralCompilationsShareOneSourceManager) {
  diag::SourceManager sources;
  const compiler::CompileOutput first = compiler::compile_text(sources, "a.play", kFig2);
  const compiler::CompileOutput second =
      compiler::compile_text(sources, "b.play", "PLAY X ROLES 1 Nobody");
  EXPECT_TRUE(first.playbook);
  EXPECT_FALSE(second.playbook);
  ASSERT_FALSE(second.diagnostics.all().empty());
  EXPECT_EQ(sources.file(second.diagnostics.all().front().range.file).path, "b.play");
}

}  // namespace
}  // namespace huddle
