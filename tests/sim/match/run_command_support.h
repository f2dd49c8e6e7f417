// Running the built `huddle` executable from a test, as a user runs it.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace huddle::sim::match::testing_support {

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A scratch folder of the build tree for the current test.
inline std::filesystem::path scratch_dir() {
  const std::filesystem::path dir = std::filesystem::path(HUDDLE_BINARY_DIR) / "test-tmp" /
                                    "match" /
                                    ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// `huddle ARGS`, from the repository root (the working directory of every test).
inline CommandResult huddle(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout";
  const std::filesystem::path err = dir / "stderr";
  const std::string command = std::string(HUDDLE_BINARY_DIR) + "/huddle " + args + " >" +
                              out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  CommandResult run;
  EXPECT_TRUE(WIFEXITED(status)) << "huddle died: " << command;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_text(out);
  run.err = read_text(err);
  return run;
}

// A quick match for the command line: one-second halves and halftime.
inline constexpr const char* kQuick = "--half-seconds 1 --halftime-seconds 0.5";

// A match whose every figure `run` prints has something to count: halves long enough for role
// changes, their intervals and oscillations (the away team's), and for the home team a penalty
// (time off the field), a radio outage (fallback) and a leader crash (a leader change).
inline constexpr const char* kEventful =
    "--seed 5 --half-seconds 15 --halftime-seconds 1 --penalise home:3@4+6"
    " --radio-out home@6-9 --crash-leader home@20";

}  // namespace huddle::sim::match::testing_support
