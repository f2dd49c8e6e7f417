// Every playbook in plays/ is a real one a user starts from: it must compile clean, and its IR
// must survive the loader the simulator and server use.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "ir/ir_json.h"
#include "ir/ir_loader.h"

namespace huddle {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> playbooks() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(fs::path(HUDDLE_SOURCE_DIR) / "plays")) {
    if (entry.path().extension() == ".play") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

compiler::CompileOutput compile_file(const fs::path& path, diag::SourceManager& sources) {
  compiler::FileCompileOutput compiled = compiler::compile_file(sources, path.string());
  EXPECT_FALSE(compiled.read_error) << compiled.read_error.value_or("");
  return std::move(compiled.output);
}

class PlaysTest : public testing::TestWithParam<fs::path> {};

// No error, no warning. The one note allowed is PB902 in a file that deliberately has no
// DEFAULT (Fig. 2 of McMillen & Veloso, verbatim).
TEST_P(PlaysTest, CompilesWithoutDiagnostics) {
  diag::SourceManager sources;
  const compiler::CompileOutput output = compile_file(GetParam(), sources);
  for (const diag::Diagnostic& d : output.diagnostics.all()) {
    EXPECT_EQ(d.code, "PB902") << diag::render_console(d, sources);
  }
  EXPECT_TRUE(output.playbook.has_value());
}

TEST_P(PlaysTest, IrRoundTripsThroughTheLoader) {
  diag::SourceManager sources;
  const compiler::CompileOutput output = compile_file(GetParam(), sources);
  ASSERT_TRUE(output.playbook.has_value());
  const std::string text = ir::to_json_text(*output.playbook);
  const ir::LoadResult loaded = ir::load_ir(text);
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().message;
  EXPECT_EQ(ir::to_json_text(*loaded.playbook), text);
}

std::string test_name(const testing::TestParamInfo<fs::path>& info) {
  std::string name = info.param.stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Plays, PlaysTest, testing::ValuesIn(playbooks()), test_name);

// Fig. 2 must mean what the paper says: applicable when fewer players, or in the second half
// when winning by two or more; ROLES for 1..4 robots exactly as printed; weight 3.
TEST(FigureTwoTest, MeansWhatThePaperSays) {
  diag::SourceManager sources;
  const compiler::CompileOutput output =
      compile_file(fs::path(HUDDLE_SOURCE_DIR) / "plays/fig2_strong_defense.play", sources);
  ASSERT_TRUE(output.playbook.has_value());
  const ir::Playbook& book = *output.playbook;
  ASSERT_EQ(book.plays.size(), 1u);
  const ir::Play& play = book.plays[0];
  EXPECT_EQ(play.name, "StrongDefense");
  EXPECT_EQ(play.weight, 3);
  EXPECT_EQ(book.team_size, 4);
  EXPECT_EQ(book.default_play, 0);

  auto predicate_name = [&](const ir::Literal& l) { return book.predicates.at(l.predicate).name; };
  ASSERT_EQ(play.applicable.size(), 2u);
  ASSERT_EQ(play.applicable[0].size(), 1u);
  EXPECT_EQ(predicate_name(play.applicable[0][0]), "fewerPlayers");
  EXPECT_FALSE(play.applicable[0][0].negated);
  ASSERT_EQ(play.applicable[1].size(), 2u);
  EXPECT_EQ(predicate_name(play.applicable[1][0]), "secondHalf");
  EXPECT_EQ(predicate_name(play.applicable[1][1]), "winningBy2OrMoreGoals");

  const std::vector<std::vector<std::string>> expected = {
      {"Goalkeeper"},
      {"Goalkeeper", "Defender"},
      {"Goalkeeper", "Defender", "Independent"},
      {"Goalkeeper", "Defender", "Midfielder", "Independent"}};
  ASSERT_EQ(play.roles_for_count.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    std::vector<std::string> names;
    for (int role : play.roles_for_count[k]) names.push_back(book.roles.at(role).name);
    EXPECT_EQ(names, expected[k]) << "ROLES " << k + 1;
  }
}

}  // namespace
}  // namespace huddle
