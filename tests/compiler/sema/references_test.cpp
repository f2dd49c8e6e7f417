// The semantic model's cross-reference (compiler/sema/references.h) and the front end's
// Analysis (compiler/compile.h), which the language server answers from.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "compiler/compile.h"
#include "ir/names.h"

namespace huddle {
namespace {

using sema::SymbolKind;

constexpr const char* kPlaybook =
    "PREDICATE far = ball.x > 1 HYSTERESIS 0.2\n"  // 1
    "ROLE Keeper BEHAVIOR keep_goal\n"             // 2
    "PLAY Hold\n"                                  // 3
    "APPLICABLE far !winning\n"                    // 4
    "ROLES 2 Keeper Defender\n"                    // 5
    "PLAY Other\n"                                 // 6
    "ROLES 2 Keeper Nobody\n"                      // 7: Nobody is unknown
    "FORBID Hold -> Other\n"                       // 8
    "DEFAULT Hold\n";                              // 9

// "kind name line:column" of each reference in the playbook's file, in order.
std::vector<std::string> playbook_references(const compiler::Analysis& a) {
  std::vector<std::string> out;
  for (const sema::Reference& r : a.model.references) {
    if (r.range.file != a.file) continue;
    std::string name;
    switch (r.kind) {
      case SymbolKind::Predicate:
        name = "predicate " + a.model.scope.predicates[r.index]->name.text;
        break;
      case SymbolKind::Role:
        name = "role " + a.model.scope.roles[r.index]->name.text;
        break;
      case SymbolKind::Play:
        name = "play " + a.model.scope.plays[r.index]->name.text;
        break;
      case SymbolKind::Feature:
        name = "feature " + std::string(ir::name(static_cast<ir::Feature>(r.index)));
        break;
      case SymbolKind::Behavior:
        name = "behavior " + std::string(ir::name(static_cast<ir::Behavior>(r.index)));
        break;
    }
    out.push_back(name + " " + std::to_string(r.range.line) + ":" + std::to_string(r.range.column) +
                  "-" + std::to_string(r.range.end_column));
  }
  return out;
}

TEST(ReferencesTest, EveryResolvedNameOfThePlaybookInPositionOrder) {
  const auto analysis = compiler::analyze_text("refs.play", kPlaybook);
  EXPECT_EQ(playbook_references(*analysis),
            (std::vector<std::string>{
                "feature ball.x 1:17-23",
                "behavior keep_goal 2:22-31",
                "predicate far 4:12-15",
                "predicate winning 4:17-24",
                "role Keeper 5:9-15",
                "role Defender 5:16-24",
                "role Keeper 7:9-15",  // Nobody is reported (PB202), not a reference
                "play Hold 8:8-12",
                "play Other 8:16-21",
                "play Hold 9:9-13",
            }));
}

// An OUTCOME that names a predicate refers to it (so that rename and references follow it); a
// built-in outcome word does not, even where a predicate has the same name.
TEST(ReferencesTest, AnOutcomeNamingAPredicateIsAReference) {
  const auto analysis = compiler::analyze_text(
      "refs.play",
      "PREDICATE goalFor = ourScore > 2\nSELECTION weighted\nOUTCOME far 0.5\n"
      "OUTCOME goalFor 1\nOUTCOME winning 0.2\nPREDICATE far = ball.x > 1 HYSTERESIS 0.2\n"
      "TEAM 1\nPLAY Solo\nROLES 1 Independent\n");
  EXPECT_EQ(playbook_references(*analysis), (std::vector<std::string>{
                                                "feature ourScore 1:21-29",
                                                "predicate far 3:9-12",
                                                "predicate winning 5:9-16",
                                                "feature ball.x 6:17-23",
                                                "role Independent 9:9-20",
                                            }));
}

TEST(ReferencesTest, ThePreludesOwnUsesAreReferencesToo) {
  const auto analysis = compiler::analyze_text("refs.play", kPlaybook);
  int behaviors_in_prelude = 0;
  for (const sema::Reference& r : analysis->model.references) {
    behaviors_in_prelude +=
        r.range.file == analysis->prelude_file && r.kind == SymbolKind::Behavior;
  }
  EXPECT_EQ(behaviors_in_prelude, static_cast<int>(analysis->prelude.roles.size()));
}

TEST(ReferencesTest, AnalysisHasExactlyTheDiagnosticsOfCompile) {
  const auto analysis = compiler::analyze_text("refs.play", kPlaybook);
  diag::SourceManager sources;
  const compiler::CompileOutput compiled = compiler::compile_text(sources, "refs.play", kPlaybook);
  ASSERT_EQ(analysis->diagnostics.all().size(), compiled.diagnostics.all().size());
  for (std::size_t i = 0; i < compiled.diagnostics.all().size(); ++i) {
    const diag::Diagnostic& a = analysis->diagnostics.all()[i];
    const diag::Diagnostic& b = compiled.diagnostics.all()[i];
    EXPECT_EQ(a.code, b.code);
    EXPECT_EQ(a.message, b.message);
    EXPECT_EQ(a.range.line, b.range.line);
    EXPECT_EQ(a.range.column, b.range.column);
    EXPECT_EQ(a.notes.size(), b.notes.size());
  }
  EXPECT_TRUE(std::any_of(analysis->diagnostics.all().begin(), analysis->diagnostics.all().end(),
                          [](const diag::Diagnostic& d) { return d.code == "PB202"; }));  // Nobody
}

}  // namespace
}  // namespace huddle
