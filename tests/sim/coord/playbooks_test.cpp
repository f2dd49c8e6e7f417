// The coordinators on the real playbooks of plays/, compiled with the prelude: every file runs
// under its own COORDINATION and gives a consistent team, and the papers' behaviours hold with
// the prelude's real utilities (holds-role bonus included), not only with the tests' hand-built
// ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "tests/sim/coord/coord_test_support.h"

namespace huddle::sim::coord {
namespace {

namespace fs = std::filesystem;
using testing::TeamHarness;

fs::path plays_dir() { return fs::path(HUDDLE_SOURCE_DIR) / "plays"; }

ir::Playbook compile_playbook(const fs::path& path) {
  diag::SourceManager sources;
  compiler::FileCompileOutput compiled = compiler::compile_file(sources, path.string());
  if (!compiled.output.playbook) throw std::runtime_error(path.string() + " does not compile");
  return *compiled.output.playbook;
}

std::vector<fs::path> playbooks() {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(plays_dir())) {
    if (entry.path().extension() == ".play") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::int32_t index_of(const std::vector<ir::Play>& plays, const std::string& name) {
  for (std::size_t p = 0; p < plays.size(); ++p) {
    if (plays[p].name == name) return static_cast<std::int32_t>(p);
  }
  return -1;
}

class CoordPlaybooksTest : public ::testing::TestWithParam<fs::path> {};

// Every robot ends up with a play and a role, and together (under the schemes that distribute a
// play's roles) they hold exactly the play's roles for the team's size.
TEST_P(CoordPlaybooksTest, TeamSettlesOnOnePlayWithItsRoles) {
  const ir::Playbook playbook = compile_playbook(GetParam());
  TeamHarness team(playbook);
  team.run(3.0);
  const int n = playbook.team_size;
  std::vector<std::int32_t> assigned;
  for (int r = 1; r <= n; ++r) {
    ASSERT_GE(team.out(r).play, 0) << "robot " << r;
    ASSERT_GE(team.out(r).role, 0) << "robot " << r;
    EXPECT_EQ(team.out(r).play, team.out(1).play) << "robot " << r;
    EXPECT_FALSE(team.out(r).fallback) << "robot " << r;
    const bool fixed = std::any_of(playbook.fixed.begin(), playbook.fixed.end(),
                                   [&](const ir::Fixed& f) { return f.robot == r; });
    if (fixed) {
      EXPECT_EQ(team.out(r).role,
                std::find_if(playbook.fixed.begin(), playbook.fixed.end(), [&](const ir::Fixed& f) {
                  return f.robot == r;
                })->role);
    } else {
      assigned.push_back(team.out(r).role);
    }
    if (playbook.scheme == ir::Scheme::PlayBased) {
      EXPECT_EQ(team.out(r).leader, 1);
    }
  }
  if (playbook.scheme != ir::Scheme::Greedy) {
    std::vector<std::int32_t> wanted = playbook.plays[static_cast<std::size_t>(team.out(1).play)]
                                           .roles_for_count[assigned.size() - 1];
    std::sort(wanted.begin(), wanted.end());
    std::sort(assigned.begin(), assigned.end());
    EXPECT_EQ(assigned, wanted);
  }
}

std::string test_name(const ::testing::TestParamInfo<fs::path>& info) {
  std::string name = info.param.stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Plays, CoordPlaybooksTest, ::testing::ValuesIn(playbooks()), test_name);

void set_possession(TeamHarness& team, ir::PossessionValue possession) {
  team.change_beliefs([&](ir::TeamFeatures& belief) { belief.possession = possession; });
}

TEST(RealPlaybooksTest, ClockworkOrangeDefendsUntilItWinsTheBallOnlyFromGermanOpen2002) {
  for (const char* file : {"clockwork_orange_2001.play", "clockwork_orange_2002.play"}) {
    const ir::Playbook playbook = compile_playbook(plays_dir() / file);
    const std::int32_t defend = index_of(playbook.plays, "Defend");
    const std::int32_t intercept = index_of(playbook.plays, "Intercept");
    const std::int32_t attack = index_of(playbook.plays, "Attack");
    const bool forbids = !playbook.forbidden.empty();
    TeamHarness team(playbook);
    set_possession(team, ir::PossessionValue::Theirs);
    team.run(0.5);
    set_possession(team, ir::PossessionValue::None);
    team.run(0.5);
    for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, forbids ? defend : intercept) << file;
    set_possession(team, ir::PossessionValue::Ours);
    team.run(0.5);
    for (int r = 1; r <= 4; ++r) EXPECT_EQ(team.out(r).play, attack) << file;
  }
}

TEST(RealPlaybooksTest, GreedyBaselineHysteresisComesFromThePlaybook) {
  const ir::Playbook playbook = compile_playbook(plays_dir() / "greedy_baseline.play");
  ASSERT_EQ(playbook.greedy_hysteresis, 0.5);
  for (const bool with_hysteresis : {true, false}) {
    CoordinatorOptions options;
    if (!with_hysteresis) options.greedy_hysteresis = 0;
    TeamHarness team(playbook, options);
    team.features(4).time_to_ball = 9;
    team.run(0.1);
    int switches = 0;
    for (int tick = 0; tick < 100; ++tick) {
      const bool first_phase = tick % 4 < 2;
      team.features(2).time_to_ball = first_phase ? 2.0 : 2.2;
      team.features(3).time_to_ball = first_phase ? 2.2 : 2.0;
      team.tick();
      switches += team.out(2).has(EventKind::RoleChanged);
    }
    if (with_hysteresis) {
      EXPECT_EQ(switches, 0);
    } else {
      EXPECT_GE(switches, 40);
    }
  }
}

}  // namespace
}  // namespace huddle::sim::coord
