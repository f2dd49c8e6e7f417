// How long a coach waits for the compiler (release preset):
//   cmake --preset release && cmake --build --preset release --target compile_bench
//   build/release/bench/compile_bench
// Targets: a generated playbook of 10 000 plays under 0.3 s; each realistic playbook in plays/
// (what a coach uploads at a timeout) under 5 ms. Inputs are made or read once at start-up and
// checked to compile clean, so that the figures time the path a real upload takes, not an early
// rejection; only compile() is timed.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "compiler/diag/source.h"

namespace huddle {
namespace {

namespace fs = std::filesystem;

constexpr int kOwnPredicates = 8;

// Predicates in groups of mutually compatible meaning: a conjunction takes at most one from each
// group, so no generated APPLICABLE line is one that can never hold. The playbook's own
// predicates join the group of the feature they read.
std::vector<std::vector<std::string>> predicate_groups() {
  std::vector<std::vector<std::string>> groups = {
      {"fewerPlayers", "morePlayers", "evenPlayers"},
      {"firstHalf", "secondHalf"},
      {"lastMinute", "lastTwoMinutes", "littleTimeLeft"},
      {"winning", "losing", "tied", "winningBy2OrMoreGoals", "losingBy2OrMoreGoals"},
      {"possessionOurs", "possessionTheirs", "possessionNone"},
      {"ballInOurHalf", "ballInTheirHalf", "ballNearOurGoal", "ballNearTheirGoal"},  // ball.x
      {},                                                                            // ball.y
  };
  for (int k = 0; k < kOwnPredicates; ++k) {
    if (k % 2 == 0) {
      groups[5].push_back("ballBeyond" + std::to_string(k));
    } else {
      groups[6].push_back("ballWide" + std::to_string(k));
    }
  }
  return groups;
}

constexpr std::array<std::string_view, 12> kRoles = {
    "Goalkeeper",   "Defender",      "Midfielder",     "Striker",
    "Independent",  "Supporter",     "Attacker",       "PassiveDefend",
    "ActiveDefend", "InterceptBall", "AttackWithBall", "AttackWithoutBall"};

// A small deterministic generator (the same playbook on every machine and library).
class Lcg {
 public:
  std::uint32_t below(std::uint32_t n) {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<std::uint32_t>(state_ >> 33) % n;
  }

 private:
  std::uint64_t state_ = 20260612;
};

// TEAM 4, a default play of the lowest weight, a few predicates of its own with HYSTERESIS or
// HOLD, then `plays` plays: one to three APPLICABLE lines of one to three literals (prelude
// predicates, own ones, some negated), ROLES 1..4 from the prelude's roles, distinct weights.
std::string generated_playbook(int plays) {
  Lcg random;
  const std::vector<std::vector<std::string>> groups = predicate_groups();
  std::string out = "TEAM 4\nDEFAULT Fallback\n\n";
  for (int k = 0; k < kOwnPredicates; ++k) {
    if (k % 2 == 0) {
      out += "PREDICATE ballBeyond" + std::to_string(k) + " = ball.x > " +
             std::to_string(-2.0 + 0.5 * k) + " HYSTERESIS 0.2\n";
    } else {
      out += "PREDICATE ballWide" + std::to_string(k) + " = abs(ball.y) > " +
             std::to_string(0.25 * k) + " HYSTERESIS 0.1 HOLD 0.5\n";
    }
  }
  out +=
      "\nPLAY Fallback\n  ROLES 1 Goalkeeper\n  ROLES 2 Goalkeeper Defender\n"
      "  ROLES 3 Goalkeeper Defender Midfielder\n"
      "  ROLES 4 Goalkeeper Defender Midfielder Striker\n  WEIGHT 0\n";
  for (int i = 1; i <= plays; ++i) {
    out += "\nPLAY Play" + std::to_string(i) + "\n";
    const std::uint32_t lines = 1 + random.below(3);
    for (std::uint32_t line = 0; line < lines; ++line) {
      out += "  APPLICABLE";
      std::vector<bool> used(groups.size());
      const std::uint32_t literals = 1 + random.below(3);
      for (std::uint32_t l = 0; l < literals; ++l) {
        const std::uint32_t group = random.below(static_cast<std::uint32_t>(groups.size()));
        if (used[group]) continue;
        used[group] = true;
        out += random.below(4) == 0 ? " !" : " ";
        out += groups[group][random.below(static_cast<std::uint32_t>(groups[group].size()))];
      }
      out += "\n";
    }
    for (std::uint32_t k = 1; k <= 4; ++k) {
      out += "  ROLES " + std::to_string(k);
      const std::uint32_t first = random.below(kRoles.size());
      for (std::uint32_t r = 0; r < k; ++r) {
        out += " ";
        out += kRoles[(first + r) % kRoles.size()];
      }
      out += "\n";
    }
    // Distinct and above the default's 0, so that every play can be selected.
    out += "  WEIGHT " + std::to_string(i) + "." + std::to_string(random.below(10)) + "\n";
  }
  return out;
}

struct Input {
  std::string name;
  std::string text;
};

// Compiles `input` once; a benchmark of an input that does not compile clean would time an
// early rejection, so say so and stop.
bool compiles_clean(const Input& input) {
  diag::SourceManager sources;
  const diag::FileId file = sources.add(input.name, input.text);
  const compiler::CompileOutput output = compiler::compile(sources, file);
  if (output.playbook.has_value() && output.diagnostics.warning_count() == 0) return true;
  std::fprintf(stderr, "compile_bench: %s does not compile clean:\n", input.name.c_str());
  std::size_t shown = 0;
  for (const diag::Diagnostic& d : output.diagnostics.all()) {
    if (d.severity == diag::Severity::Note) continue;
    std::fputs(diag::render_console(d, sources).c_str(), stderr);
    if (++shown == 5) break;
  }
  return false;
}

void compile_input(benchmark::State& state, const Input* input) {
  for (auto _ : state) {
    state.PauseTiming();
    diag::SourceManager sources;
    const diag::FileId file = sources.add(input->name, input->text);
    state.ResumeTiming();
    compiler::CompileOutput output = compiler::compile(sources, file);
    benchmark::DoNotOptimize(output);
    state.PauseTiming();
    output = {};  // freeing the IR and diagnostics is not the coach's wait either
    state.ResumeTiming();
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(input->text.size()));
}

// The file's text through the compiler's own reader (diag::read_file); "" when unreadable, which
// fails where the text is used.
std::string read_text(const fs::path& path) {
  std::string error;
  return diag::read_file(path.string(), error).value_or("");
}

}  // namespace
}  // namespace huddle

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using huddle::Input;
  // Made and read once, before any timing; the benchmarks hold pointers into this list.
  static std::vector<Input> inputs;
  inputs.push_back({"generated_10000_plays.play", huddle::generated_playbook(10000)});
  std::vector<fs::path> plays;
  for (const auto& entry : fs::directory_iterator(fs::path(HUDDLE_SOURCE_DIR) / "plays")) {
    if (entry.path().extension() == ".play") plays.push_back(entry.path());
  }
  std::sort(plays.begin(), plays.end());
  for (const fs::path& path : plays) {
    inputs.push_back({path.filename().string(), huddle::read_text(path)});
  }
  for (const Input& input : inputs) {
    if (!huddle::compiles_clean(input)) return 1;
  }

  benchmark::RegisterBenchmark("CompileGenerated10000Plays", huddle::compile_input, &inputs[0])
      ->Unit(benchmark::kMillisecond);
  for (std::size_t i = 1; i < inputs.size(); ++i) {
    const std::string stem = fs::path(inputs[i].name).stem().string();
    benchmark::RegisterBenchmark(("CompileRealPlaybook/" + stem).c_str(), huddle::compile_input,
                                 &inputs[i])
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
