// File-driven compiler tests (like Carbon's file tests): every tests/compiler/testdata/**.play
// is compiled, and its diagnostics must be exactly the ones written inline in it:
//
//   ROLES 1 Golie   # CHECK: error[PB202]: unknown role `Golie`
//   # CHECK@7: warning[PB503]: can oscillate      (a diagnostic on line 7)
//   # CHECK@0: error[PB210]                        (a diagnostic without a position)
//   # CHECK@prelude: note[PB903]: is declared      (a note pointing into the prelude)
//
// The text after the code is a substring of the message. Notes count like any diagnostic;
// notes that point into the prelude are checked only where a CHECK@prelude line asks for them.
// Files under testdata/valid/ also have their expected IR beside them (NAME.ir.json);
// UPDATE_IR_GOLDEN=1 rewrites those (tests/golden_file.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "compiler/diag/source.h"
#include "ir/ir_json.h"
#include "tests/golden_file.h"

namespace huddle {
namespace {

namespace fs = std::filesystem;

const fs::path kTestdata = fs::path(HUDDLE_SOURCE_DIR) / "tests/compiler/testdata";

// The file's text through the compiler's own reader (diag::read_file); "" when unreadable, which
// fails where the text is used.
std::string read_text(const fs::path& path) {
  std::string error;
  return diag::read_file(path.string(), error).value_or("");
}

// The line of expectations about the prelude: `CHECK@prelude`.
constexpr std::uint32_t kPreludeLine = 0xFFFFFFFF;

struct Expectation {
  std::uint32_t line = 0;
  std::string severity;
  std::string code;
  std::string message;  // substring of the message; may be empty
  bool matched = false;
};

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<Expectation> read_expectations(const std::string& text) {
  static const std::regex kCheck(
      R"(#\s*CHECK(?:@(\d+|prelude))?:\s*(error|warning|note)\[(PB\d+)\]:?)");
  std::vector<Expectation> out;
  std::istringstream lines(text);
  std::string line;
  std::uint32_t number = 0;
  while (std::getline(lines, line)) {
    ++number;
    std::vector<std::smatch> found;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), kCheck);
         it != std::sregex_iterator(); ++it) {
      found.push_back(*it);
    }
    for (std::size_t i = 0; i < found.size(); ++i) {
      const std::smatch& m = found[i];
      Expectation e;
      if (!m[1].matched) {
        e.line = number;
      } else if (m[1].str() == "prelude") {
        e.line = kPreludeLine;
      } else {
        e.line = static_cast<std::uint32_t>(std::stoul(m[1].str()));
      }
      e.severity = m[2].str();
      e.code = m[3].str();
      const std::size_t start = static_cast<std::size_t>(m.position(0) + m.length(0));
      const std::size_t end =
          i + 1 < found.size() ? static_cast<std::size_t>(found[i + 1].position(0)) : line.size();
      e.message = trim(line.substr(start, end - start));
      out.push_back(std::move(e));
    }
  }
  return out;
}

struct Actual {
  std::uint32_t line;  // kPreludeLine for a note in the prelude
  std::string severity;
  std::string code;
  std::string message;
  std::string rendered;
};

// Every diagnostic of the test file and every note, flattened; a note elsewhere than the test
// file is in the prelude.
std::vector<Actual> flatten(const diag::Diagnostics& diagnostics,
                            const diag::SourceManager& sources, diag::FileId file) {
  std::vector<Actual> out;
  auto add = [&](const diag::Diagnostic& d) {
    std::uint32_t line = 0;
    if (d.range.valid()) line = d.range.file == file ? d.range.line : kPreludeLine;
    out.push_back({line, std::string(diag::severity_name(d.severity)), d.code, d.message,
                   diag::render_console(d, sources)});
  };
  for (const diag::Diagnostic& d : diagnostics.all()) {
    add(d);
    for (const diag::Diagnostic& note : d.notes) add(note);
  }
  return out;
}

std::vector<fs::path> testdata_files() {
  std::vector<fs::path> files;
  if (!fs::exists(kTestdata)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(kTestdata)) {
    if (entry.is_regular_file() && entry.path().extension() == ".play")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class GoldenTest : public testing::TestWithParam<fs::path> {};

TEST_P(GoldenTest, DiagnosticsAndIrMatchExpectations) {
  const fs::path& path = GetParam();
  const std::string text = read_text(path);
  diag::SourceManager sources;
  const diag::FileId file = sources.add(fs::relative(path, HUDDLE_SOURCE_DIR).string(), text);
  const compiler::CompileOutput output = compiler::compile(sources, file);

  std::vector<Expectation> expected = read_expectations(text);
  std::vector<Actual> actual = flatten(output.diagnostics, sources, file);
  std::string unexpected;
  for (const Actual& a : actual) {
    auto match = std::find_if(expected.begin(), expected.end(), [&](const Expectation& e) {
      return !e.matched && e.line == a.line && e.severity == a.severity && e.code == a.code &&
             a.message.find(e.message) != std::string::npos;
    });
    if (match == expected.end()) {
      if (a.line != kPreludeLine) unexpected += a.rendered;  // prelude notes are optional
    } else {
      match->matched = true;
    }
  }
  EXPECT_TRUE(unexpected.empty()) << "diagnostics no CHECK line expects:\n" << unexpected;
  for (const Expectation& e : expected) {
    EXPECT_TRUE(e.matched) << path.filename().string() << ":" << e.line << ": expected "
                           << e.severity << "[" << e.code << "]: " << e.message
                           << " but the compiler did not report it";
  }

  EXPECT_EQ(output.playbook.has_value(), !output.diagnostics.has_errors())
      << "a playbook with errors must produce no IR, and one without must";

  if (path.parent_path().filename() != "valid") return;
  ASSERT_TRUE(output.playbook.has_value());
  fs::path golden = path;
  golden.replace_extension(".ir.json");
  golden::expect_matches(fs::relative(golden, HUDDLE_SOURCE_DIR).string(),
                         ir::to_json_text(*output.playbook), "UPDATE_IR_GOLDEN");
}

std::string test_name(const testing::TestParamInfo<fs::path>& info) {
  std::string name = fs::relative(info.param, kTestdata).replace_extension().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Testdata, GoldenTest, testing::ValuesIn(testdata_files()), test_name);

// --- the table of diagnostic kinds ------------------------------------------------------------

TEST(DiagnosticKindsTest, CodesAreUnique) {
  std::set<std::string_view> codes;
  for (const diag::KindInfo& kind : diag::all_kinds()) {
    EXPECT_TRUE(codes.insert(kind.code).second) << "code " << kind.code << " is used twice";
  }
}

TEST(DiagnosticKindsTest, CodesHaveTheirSeverityRange) {
  for (const diag::KindInfo& kind : diag::all_kinds()) {
    ASSERT_EQ(kind.code.size(), 5u) << kind.name;
    const char group = kind.code[2];
    switch (kind.severity) {
      case diag::Severity::Warning:
        EXPECT_EQ(group, '5') << kind.name;
        break;
      case diag::Severity::Note:
        EXPECT_EQ(group, '9') << kind.name;
        break;
      case diag::Severity::Error:
        EXPECT_TRUE(group >= '1' && group <= '4') << kind.name;
        break;
    }
  }
}

TEST(DiagnosticKindsTest, MessagesFollowTheHouseStyle) {
  for (const diag::KindInfo& kind : diag::all_kinds()) {
    ASSERT_FALSE(kind.format.empty()) << kind.name;
    EXPECT_NE(kind.format.back(), '.') << kind.name << ": no trailing period";
    EXPECT_FALSE(std::isupper(static_cast<unsigned char>(kind.format.front())))
        << kind.name << ": messages start lower case";
  }
}

// Every kind is exercised by some test file; with the golden test above passing, every CHECK
// line was matched by a diagnostic the compiler really emitted. The one exception needs an input
// too large to keep in the repository and has a unit test of its own.
TEST(DiagnosticKindsTest, EveryKindIsExercisedByTestdata) {
  std::set<std::string> checked = {
      "PB107",  // FileTooLarge: ParseTest.AFileOverTheSizeLimitIsRefusedWithoutParsing
  };
  for (const fs::path& path : testdata_files()) {
    for (const Expectation& e : read_expectations(read_text(path))) checked.insert(e.code);
  }
  for (const diag::KindInfo& kind : diag::all_kinds()) {
    EXPECT_TRUE(checked.count(std::string(kind.code)) > 0)
        << kind.code << " (" << kind.name << ") is exercised by no file under " << kTestdata;
  }
}

}  // namespace
}  // namespace huddle
