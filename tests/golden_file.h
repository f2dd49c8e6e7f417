// Golden files: text a test produces, held against a file in the repository that a person has
// reviewed. A golden is text, not a bare hash, so that a change shows where it is: the test
// reports the first line that differs, and writes what it got beside the build for `diff -u`.
//
// Each kind of golden has its own update switch, an environment variable naming it, so that
// re-blessing one (say the IR) can never re-bless another (say a match) along with it:
//
//   UPDATE_IR_GOLDEN        the compiler's IR of tests/compiler/testdata/valid/
//   UPDATE_IR_JSON_GOLDEN   the IR's JSON form (tests/ir/testdata/sample.ir.json)
//   UPDATE_PHYSICS_GOLDEN   the scripted physics trace (tests/sim/physics/testdata/)
//   UPDATE_MATCH_TRACES     the pinned matches (tests/sim/match/testdata/traces/)
//   UPDATE_MATCH_LOG_GOLDEN the match log's format (tests/sim/match/testdata/)
//
// With its switch set, a golden test writes its file and is skipped. scripts/test.sh (and so
// CI) refuses to run with any UPDATE_* switch set: a suite that re-blesses its goldens tests
// nothing.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace huddle::golden {

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The file's text, or "" when there is none.
inline std::string read_golden(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Where `expected` and `actual` part: the first line that differs, with the lines before it.
inline std::string first_difference(const std::string& expected, const std::string& actual) {
  const std::vector<std::string> want = lines_of(expected);
  const std::vector<std::string> got = lines_of(actual);
  std::size_t at = 0;
  while (at < want.size() && at < got.size() && want[at] == got[at]) ++at;
  std::ostringstream out;
  out << "first difference at line " << at + 1 << ":\n";
  for (std::size_t i = at >= 3 ? at - 3 : 0; i < at; ++i) out << "    " << want[i] << "\n";
  out << "  - " << (at < want.size() ? want[at] : "(end of the golden file)") << "\n";
  out << "  + " << (at < got.size() ? got[at] : "(end of the output)") << "\n";
  return out.str();
}

// Compares `actual` with the golden file at `relative_path` (from the repository's root); with
// the environment variable `update_switch` set, writes it there instead and skips the test.
inline void expect_matches(const std::string& relative_path, const std::string& actual,
                           const char* update_switch) {
  const std::filesystem::path golden = std::filesystem::path(HUDDLE_SOURCE_DIR) / relative_path;
  if (std::getenv(update_switch) != nullptr) {
    std::filesystem::create_directories(golden.parent_path());
    std::ofstream(golden, std::ios::binary) << actual;
    GTEST_SKIP() << update_switch << " is set: wrote " << relative_path;
  }
  const std::string expected = read_golden(golden);
  ASSERT_FALSE(expected.empty()) << "no golden file " << relative_path << "; to record it, run "
                                 << "this test with " << update_switch << "=1";
  if (actual == expected) return;
  const std::filesystem::path got =
      std::filesystem::path(HUDDLE_BINARY_DIR) / "golden-actual" / relative_path;
  std::filesystem::create_directories(got.parent_path());
  std::ofstream(got, std::ios::binary) << actual;
  ADD_FAILURE() << relative_path << " differs from what the test produced; "
                << first_difference(expected, actual) << "the whole output: " << got.string()
                << " (diff -u it against "
                << "the golden); if the change is intended, review it and re-record with "
                << update_switch << "=1";
}

}  // namespace huddle::golden
