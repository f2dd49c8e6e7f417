// The compiler against hostile input. ARCHITECTURE.md's first invariant: it never crashes, hangs or
// reads outside the files it was given, whatever the input. Every input here is held to what a
// coach would notice:
//   - the process survives (a crash takes the whole test binary down: loud, never silent);
//   - the file gets IR or at least one error, never neither, and never IR despite an error;
//   - every diagnostic names a line the file has, or is about the whole file;
//   - the same bytes give the same diagnostics, rendered byte for byte, twice;
//   - rendering to the console and to JSON never throws.
// Random work is a fixed number of inputs from a fixed seed: every machine, however busy, runs the
// same inputs, so a result never depends on how fast the machine was that day. An input that breaks
// a rule is saved under <build>/test-tmp/robustness/failures/ to be minimised into crashers/, whose
// every file is run too, each in a child process so that a crash or a hang fails that input alone
// (scripts/fuzz.sh feeds the same folder to the fuzzer).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "compiler/diag/diagnostic_json.h"
#include "compiler/prelude.h"
#include "compiler/syntax/parse.h"

extern char** environ;

namespace huddle {
namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;
using Clock = std::chrono::steady_clock;

const fs::path kSourceDir = HUDDLE_SOURCE_DIR;
const fs::path kWorkDir = fs::path(HUDDLE_BINARY_DIR) / "test-tmp" / "robustness";

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const fs::path& path, std::string_view text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary)
      .write(text.data(), static_cast<std::streamsize>(text.size()));
}

std::string repeat(std::string_view piece, std::size_t times) {
  std::string out;
  out.reserve(piece.size() * times);
  for (std::size_t i = 0; i < times; ++i) out += piece;
  return out;
}

// The realistic inputs: every playbook in plays/ and the prelude, sorted so runs are repeatable.
struct Sample {
  std::string name;
  std::string text;
};

const std::vector<Sample>& samples() {
  static const std::vector<Sample> all = [] {
    std::vector<Sample> out;
    for (const auto& entry : fs::directory_iterator(kSourceDir / "plays")) {
      if (entry.path().extension() == ".play") {
        out.push_back({entry.path().filename().string(), read_text(entry.path())});
      }
    }
    std::sort(out.begin(), out.end(),
              [](const Sample& a, const Sample& b) { return a.name < b.name; });
    out.push_back({"prelude.play", read_text(kSourceDir / "compiler/prelude/prelude.play")});
    return out;
  }();
  return all;
}

// ---------------------------------------------------------------------------------------------
// One compilation, and the rules every compilation keeps.

struct Outcome {
  bool has_ir = false;
  std::vector<diag::Diagnostic> diagnostics;
  std::string rendered;  // every diagnostic for the console, then the JSON document
  std::string problem;   // the first rule this compilation broke; empty when none
};

std::uint32_t line_count(std::string_view text) {
  return 1 + static_cast<std::uint32_t>(std::count(text.begin(), text.end(), '\n'));
}

std::string position_problem(const diag::Diagnostic& d, const diag::SourceManager& sources) {
  if (!d.range.valid()) return {};  // about the whole file
  std::uint32_t lines = 0;
  try {
    lines = line_count(sources.file(d.range.file).text);
  } catch (const std::out_of_range&) {
    return d.code + " names a file the compilation never had";
  }
  if (d.range.line > lines || d.range.end_line > lines) {
    return d.code + " points at line " + std::to_string(d.range.line) + "-" +
           std::to_string(d.range.end_line) + " of a file of " + std::to_string(lines) + " lines";
  }
  // Columns count code points; one past the last is where a caret at the end of a line goes.
  const auto columns = [&](std::uint32_t line) {
    const std::string_view text = sources.line_text(d.range.file, line);
    return 1 + static_cast<std::uint32_t>(std::count_if(text.begin(), text.end(), [](char c) {
             return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
           }));
  };
  const std::string at = " at " + std::to_string(d.range.line) + ":" +
                         std::to_string(d.range.column) + "-" + std::to_string(d.range.end_line) +
                         ":" + std::to_string(d.range.end_column);
  if (d.range.column == 0 || d.range.column > columns(d.range.line)) {
    return d.code + at + ": the start column is not on its line";
  }
  if (d.range.end_line < d.range.line ||
      (d.range.end_line == d.range.line && d.range.end_column < d.range.column)) {
    return d.code + at + ": the span ends before it starts";
  }
  if (d.range.end_column > columns(d.range.end_line) + 1) {
    return d.code + at + ": the span ends past its line";
  }
  return {};
}

Outcome compile_text(const std::string& text) {
  Outcome outcome;
  diag::SourceManager sources;
  const diag::FileId file = sources.add("input.play", text);
  std::optional<compiler::CompileOutput> output;
  try {
    output = compiler::compile(sources, file);
  } catch (const std::exception& error) {
    outcome.problem = std::string("compile threw: ") + error.what();
    return outcome;
  }
  outcome.has_ir = output->playbook.has_value();
  outcome.diagnostics = output->diagnostics.all();
  const bool has_errors = output->diagnostics.has_errors();
  if (outcome.has_ir && has_errors) outcome.problem = "IR despite an error";
  if (!outcome.has_ir && !has_errors) outcome.problem = "no IR and no error";
  for (const diag::Diagnostic& d : outcome.diagnostics) {
    std::string problem = position_problem(d, sources);
    for (const diag::Diagnostic& note : d.notes) {
      if (problem.empty()) problem = position_problem(note, sources);
    }
    if (outcome.problem.empty()) outcome.problem = problem;
  }
  try {
    for (const diag::Diagnostic& d : outcome.diagnostics) {
      outcome.rendered += diag::render_console(d, sources);
    }
    outcome.rendered += diag::render_json(outcome.diagnostics, sources, {file});
  } catch (const std::exception& error) {
    if (outcome.problem.empty()) outcome.problem = std::string("rendering threw: ") + error.what();
  }
  return outcome;
}

// Inputs above this size are compiled once: a megabyte file takes seconds in a Debug build, and
// determinism is already checked on thousands of smaller ones.
constexpr std::size_t kDeterminismMaxBytes = 256 << 10;

// Compiles `text` twice and returns the first outcome, its problem including any difference
// between the two runs.
Outcome compile_twice(const std::string& text) {
  Outcome first = compile_text(text);
  if (!first.problem.empty() || text.size() > kDeterminismMaxBytes) return first;
  const Outcome second = compile_text(text);
  if (!second.problem.empty()) {
    first.problem = "second run: " + second.problem;
  } else if (second.has_ir != first.has_ir || second.rendered != first.rendered) {
    first.problem = "the same input gave different diagnostics on a second run";
  }
  return first;
}

std::string printable_prefix(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, 80)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7F) {
      out += c;
    } else {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xF];
    }
  }
  return text.size() > 80 ? out + "…" : out;
}

// Checks `text` and reports a broken rule as a test failure naming the input, saved to a file
// of its own. Returns the outcome for checks particular to the input.
Outcome expect_robust(const std::string& label, const std::string& text) {
  Outcome outcome = compile_twice(text);
  if (!outcome.problem.empty()) {
    std::string file_name = label;
    std::replace_if(
        file_name.begin(), file_name.end(),
        [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
    const fs::path saved = kWorkDir / "failures" / file_name;
    write_text(saved, text);
    ADD_FAILURE() << label << ": " << outcome.problem << "\n  input (" << text.size()
                  << " bytes, saved to " << saved.string() << "): " << printable_prefix(text);
  }
  return outcome;
}

bool has_code(const Outcome& outcome, std::string_view code) {
  return std::any_of(outcome.diagnostics.begin(), outcome.diagnostics.end(),
                     [&](const diag::Diagnostic& d) { return d.code == code; });
}

bool has_error_on_line(const Outcome& outcome, std::uint32_t line) {
  return std::any_of(outcome.diagnostics.begin(), outcome.diagnostics.end(),
                     [&](const diag::Diagnostic& d) {
                       return d.severity == diag::Severity::Error && d.range.line == line;
                     });
}

std::string codes(const Outcome& outcome) {
  std::string out;
  for (const diag::Diagnostic& d : outcome.diagnostics) {
    out += " " + d.code + "@" + std::to_string(d.range.line) + ":" + std::to_string(d.range.column);
  }
  return out.empty() ? " (none)" : out;
}

// ---------------------------------------------------------------------------------------------
// Random inputs, bounded.

// How many random inputs each test compiles (twice each): enough to reach every phase of the
// compiler, few enough for a quick suite; scripts/fuzz.sh is the place for long random runs.
constexpr int kRandomBytesInputs = 250;
constexpr int kTokenSoupInputs = 200;
constexpr int kMutationsPerSample = 30;

// A random run stops reporting after a few broken inputs: the first ones say enough.
constexpr int kMaxReportedFailures = 5;

// Pieces of the language, so that random inputs get past the parser into the later phases.
// clang-format off
constexpr std::array<std::string_view, 58> kTokens = {
    "PLAY ", "APPLICABLE ", "ROLES ", "ORDER ", "WEIGHT ", "TEAM ", "DEFAULT ", "COMM_TIMEOUT ",
    "FORBID ", "FIXED ", "COORDINATION ", "PREDICATE ", "HYSTERESIS ", "HOLD ", "ROLE ",
    "BEHAVIOR ", "REGION ", "UTILITY ", " and ", " or ", "not ", "true", "false", "->", "<=",
    ">=", "==", "!=", "<", ">", "=", "!", "+", "-", "*", "/", "(", ")", ",", ".", "\n", " ",
    "0", "1", "4", "0.25", "-1", "half", "ball.x", "self.y", "timeToBall", "distance(self, ball)",
    "Goalkeeper ", "Defender ", "fewerPlayers ", "possession == ours", "A ", "B "};
// clang-format on

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform enough for test inputs, and unlike std::uniform_int_distribution the same on every
  // standard library.
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(engine_() % n); }
  char byte() { return static_cast<char>(engine_() & 0xFF); }

  std::string bytes(std::size_t length) {
    std::string out(length, '\0');
    for (char& c : out) c = byte();
    return out;
  }

  std::string token_soup(std::size_t tokens) {
    std::string out;
    for (std::size_t i = 0; i < tokens; ++i) out += kTokens[below(kTokens.size())];
    return out;
  }

  // One to four mutations: bit flips, insertions of bytes or tokens, deletions, duplications, and
  // splices of a piece of another sample.
  std::string mutate(std::string text) {
    const std::size_t count = 1 + below(4);
    for (std::size_t m = 0; m < count; ++m) {
      const std::size_t at = below(text.size() + 1);
      switch (below(6)) {
        case 0:
          if (!text.empty()) text[below(text.size())] ^= static_cast<char>(1u << below(8));
          break;
        case 1:
          text.insert(at, 1, byte());
          break;
        case 2:
          text.insert(at, kTokens[below(kTokens.size())]);
          break;
        case 3:
          text.erase(at, below(64));
          break;
        case 4:
          text.insert(at, text.substr(below(text.size() + 1), below(64)));
          break;
        default: {
          const std::string& other = samples()[below(samples().size())].text;
          text.insert(at, other.substr(below(other.size() + 1), below(256)));
          break;
        }
      }
    }
    return text;
  }

 private:
  std::mt19937_64 engine_;
};

TEST(RobustnessTest, SurvivesRandomBytes) {
  Random random(20260101);
  int failures = 0;
  for (int input = 1; input <= kRandomBytesInputs && failures < kMaxReportedFailures; ++input) {
    const std::string text = random.bytes(random.below(512));
    if (!expect_robust("random bytes #" + std::to_string(input), text).problem.empty()) {
      ++failures;
    }
  }
}

TEST(RobustnessTest, SurvivesRandomTokenSoup) {
  Random random(20260102);
  int failures = 0;
  for (int input = 1; input <= kTokenSoupInputs && failures < kMaxReportedFailures; ++input) {
    const std::string text = random.token_soup(1 + random.below(200));
    if (!expect_robust("token soup #" + std::to_string(input), text).problem.empty()) {
      ++failures;
    }
  }
}

TEST(RobustnessTest, SurvivesMutationsOfEveryRealPlaybook) {
  Random random(20260103);
  // The samples in turn, so that each gets the same share.
  const int inputs = kMutationsPerSample * static_cast<int>(samples().size());
  int failures = 0;
  for (int input = 1; input <= inputs && failures < kMaxReportedFailures; ++input) {
    const Sample& sample = samples()[static_cast<std::size_t>(input) % samples().size()];
    const std::string text = random.mutate(sample.text);
    if (!expect_robust("mutation #" + std::to_string(input) + " of " + sample.name, text)
             .problem.empty()) {
      ++failures;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Inputs of particular shapes.

// Text around a point of interest, which is always on line 3.
std::string in_context(std::string_view middle) {
  return "PLAY Keeper\n  ROLES 1 Goalkeeper\n  WEIGHT 1 # " + std::string(middle) +
         " comment\nTEAM 1\n";
}

TEST(RobustnessTest, EmptyAndCommentOnlyFilesAreAnswered) {
  for (const std::string& text :
       {std::string(), std::string("\n"), std::string(" \t\f\r\n"), std::string("# only a comment"),
        std::string("// only a comment\n# and another\n"), repeat("# a line of comment\n", 10000),
        std::string("#"), std::string("//")}) {
    expect_robust("trivial file `" + printable_prefix(text) + "`", text);
  }
}

TEST(RobustnessTest, InvalidUtf8IsReportedAtItsLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"lone continuation byte", "\x80"},
      {"lone last continuation byte", "\xBF"},
      {"overlong slash, 2 bytes", "\xC0\xAF"},
      {"overlong, C1", "\xC1\xBF"},
      {"overlong slash, 3 bytes", "\xE0\x80\xAF"},
      {"overlong slash, 4 bytes", "\xF0\x80\x80\xAF"},
      {"high surrogate", "\xED\xA0\x80"},
      {"low surrogate", "\xED\xBF\xBF"},
      {"truncated 3-byte sequence", "\xE2\x82"},
      {"truncated 4-byte sequence", "\xF0\x9F\x98"},
      {"beyond U+10FFFF", "\xF4\x90\x80\x80"},
      {"F5 lead byte", "\xF5\x80\x80\x80"},
      {"FF byte", "\xFF"},
      {"FE byte", "\xFE"},
  };
  for (const auto& [name, bytes] : cases) {
    const Outcome in_comment = expect_robust(name + " in a comment", in_context(bytes));
    EXPECT_TRUE(has_code(in_comment, "PB101")) << name << ":" << codes(in_comment);
    EXPECT_TRUE(has_error_on_line(in_comment, 3)) << name << ":" << codes(in_comment);

    const Outcome in_name =
        expect_robust(name + " in a name", "PLAY Kee" + bytes + "per\n  ROLES 1 Goalkeeper\n");
    EXPECT_TRUE(has_code(in_name, "PB101")) << name << ":" << codes(in_name);

    // Truncated at the very end of the file: nothing follows to complete the sequence.
    const Outcome at_end = expect_robust(name + " at the end", samples().front().text + bytes);
    EXPECT_TRUE(has_code(at_end, "PB101")) << name << ":" << codes(at_end);
    EXPECT_TRUE(has_error_on_line(at_end, line_count(samples().front().text)))
        << name << ":" << codes(at_end);
  }
  // A playbook saved as UTF-16 by a Windows editor: byte-order mark, then a NUL after each ASCII
  // character.
  std::string utf16 = "\xFF\xFE";
  for (const char c : samples().front().text) utf16 += std::string{c, '\0'};
  const Outcome wide = expect_robust("UTF-16 file", utf16);
  EXPECT_TRUE(wide.has_ir == false && has_code(wide, "PB101")) << codes(wide);
}

TEST(RobustnessTest, ValidUtf8InCommentsIsAccepted) {
  // Accents, CJK, an emoji (4 bytes) and U+10FFFF, the last code point: all valid.
  const Outcome outcome = expect_robust(
      "valid UTF-8", in_context("Gegenpressing für die Abwehr, 守门员 🥅 \xF4\x8F\xBF\xBF"));
  EXPECT_FALSE(has_code(outcome, "PB101")) << codes(outcome);
}

TEST(RobustnessTest, DeepNestingIsRefusedNotRecursed) {
  constexpr std::size_t kDeep = 100000;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"100 000 `(`", "PREDICATE p = " + repeat("(", kDeep) + "half > 1"},
      {"100 000 balanced `( )`",
       "PREDICATE p = " + repeat("(", kDeep) + "half > 1" + repeat(")", kDeep)},
      {"100 000 `not `", "PREDICATE p = " + repeat("not ", kDeep) + "true"},
      {"100 000 `- `", "PREDICATE p = " + repeat("- ", kDeep) + "half > 1"},
      {"100 000 `!`", "PLAY A APPLICABLE " + repeat("!", kDeep) + "tied ROLES 1 Goalkeeper"},
      {"100 000 `-` in a utility", "ROLE R BEHAVIOR roam UTILITY " + repeat("-", kDeep) + "self.x"},
      {"100 000 `(` in a call",
       "ROLE R BEHAVIOR roam UTILITY " + repeat("abs(", kDeep) + "self.x" + repeat(")", kDeep)},
  };
  for (const auto& [name, text] : cases) {
    const Outcome outcome = expect_robust(name, text);
    EXPECT_FALSE(outcome.has_ir) << name << ":" << codes(outcome);
    EXPECT_TRUE(has_code(outcome, "PB104")) << name << ":" << codes(outcome);
  }
  // Parentheses just inside the limit around a long argument list: every level must not cost a
  // pass over everything inside it.
  const Outcome wide =
      expect_robust("deep parentheses around 2 000 arguments",
                    "ROLE R BEHAVIOR roam UTILITY " + repeat("(", syntax::kMaxNesting - 8) +
                        "max(" + repeat("1, ", 2000) + "1)" + repeat(")", syntax::kMaxNesting - 8));
  EXPECT_FALSE(wide.has_ir) << codes(wide);  // max takes two arguments
  // Nesting a person writes stays well inside the limit.
  const std::size_t reasonable = syntax::kMaxNesting / 2;
  const Outcome fine = expect_robust(
      "reasonable nesting",
      "PREDICATE p = " + repeat("(", reasonable) + "ourScore > 1" + repeat(")", reasonable) +
          "\nPLAY A APPLICABLE p ROLES 1 Goalkeeper ROLES 2 Goalkeeper Defender ROLES 3 Goalkeeper "
          "Defender Striker ROLES 4 Goalkeeper Defender Striker Midfielder\n");
  EXPECT_FALSE(has_code(fine, "PB104")) << codes(fine);
}

TEST(RobustnessTest, HugeNumbersAreReportedOrAccepted) {
  const std::string digits400 = repeat("9", 400);
  const std::string almost_max = "1" + repeat("0", 308);  // 1e308: finite
  const std::string play_tail = " ROLES 1 Goalkeeper\nTEAM 1\n";
  const std::vector<std::pair<std::string, std::string>> out_of_range = {
      {"400-digit weight", "PLAY A WEIGHT " + digits400 + play_tail},
      {"400-digit negative weight", "PLAY A WEIGHT -" + digits400 + play_tail},
      {"400-digit team", "TEAM " + digits400 + "\nPLAY A ROLES 1 Goalkeeper\n"},
      {"400-digit roles count", "PLAY A ROLES " + digits400 + " Goalkeeper\nTEAM 1\n"},
      {"400-digit hysteresis", "PREDICATE p = ball.x > 0 HYSTERESIS " + digits400 + "\n"},
      {"400-digit constant", "PREDICATE p = ball.x > " + digits400 + " HYSTERESIS 0.1\n"},
      {"400-digit region", "ROLE R BEHAVIOR roam REGION " + digits400 + " 0 1 1\n"},
  };
  for (const auto& [name, text] : out_of_range) {
    const Outcome outcome = expect_robust(name, text);
    EXPECT_FALSE(outcome.has_ir) << name << ":" << codes(outcome);
  }
  // Numbers that fit a double but no integer a count could be stored in, and other extremes:
  // reported or accepted, never a crash or a wrapped count.
  for (const std::string& n :
       {almost_max, std::string("4294967296"), std::string("4294967297"), std::string("2147483648"),
        std::string("18446744073709551616"), std::string("0"), std::string("1.5"),
        "0." + repeat("0", 100000) + "1", repeat("0", 5000) + "1"}) {
    const std::string label = "number " + printable_prefix(n);
    expect_robust(label + " as weight", "PLAY A WEIGHT " + n + play_tail);
    expect_robust(label + " as team", "TEAM " + n + "\nPLAY A ROLES 1 Goalkeeper\n");
    expect_robust(label + " as roles count", "PLAY A ROLES " + n + " Goalkeeper\nTEAM 1\n");
    expect_robust(label + " as fixed robot",
                  "FIXED " + n + " Goalkeeper\nPLAY A ROLES 1 Defender\n");
    expect_robust(label + " as timeout", "COMM_TIMEOUT " + n + "\nPLAY A" + play_tail);
    expect_robust(label + " as hold", "PREDICATE p = ball.x > 0 HOLD " + n + "\n");
    expect_robust(label + " in arithmetic",
                  "PREDICATE p = ourScore * " + n + " * " + n + " > " + n + " / 0\n");
    expect_robust(label + " as region", "ROLE R BEHAVIOR roam REGION -" + n + " 0 " + n + " 1\n");
  }
}

TEST(RobustnessTest, MegabyteLinesAreAnswered) {
  constexpr std::size_t kMegabyte = 1 << 20;
  const Outcome name = expect_robust("a 1 MB name alone", repeat("a", kMegabyte));
  EXPECT_FALSE(name.has_ir) << codes(name);
  const Outcome plus = expect_robust("1 MB of `+`", repeat("+", kMegabyte));
  EXPECT_FALSE(plus.has_ir) << codes(plus);
  const Outcome chain = expect_robust("1 MB of `a + a + ...`",
                                      "PREDICATE p = " + repeat("a + ", kMegabyte / 4) + "a");
  EXPECT_FALSE(chain.has_ir) << codes(chain);
  const Outcome stray = expect_robust("1 MB of unexpected characters", repeat("@", kMegabyte));
  EXPECT_FALSE(stray.has_ir) << codes(stray);
  // Valid, however long the name: answered like any play (a note about the default at most).
  const Outcome play = expect_robust(
      "a play with a 1 MB name", "TEAM 1 PLAY " + repeat("a", kMegabyte) + " ROLES 1 Goalkeeper");
  EXPECT_TRUE(play.has_ir) << codes(play);
}

TEST(RobustnessTest, ManyErrorsInOneFileAreAnswered) {
  // A 2 000-line file where every line is wrong: undefined roles and a play declared again and
  // again. Each error quotes its line; the file must still be answered.
  const Outcome outcome =
      expect_robust("2 000 wrong lines", repeat("PLAY Same ROLES 1 Nobody\n", 2000));
  EXPECT_FALSE(outcome.has_ir);
}

TEST(RobustnessTest, NulBytesAreReportedAtTheirLine) {
  const Outcome alone = expect_robust("one NUL", std::string(1, '\0'));
  EXPECT_FALSE(alone.has_ir);
  const Outcome many = expect_robust("4096 NULs", std::string(4096, '\0'));
  EXPECT_FALSE(many.has_ir);
  const Outcome inside = expect_robust("NUL inside a directive",
                                       "PLAY A\nROLES 1 Goalkeeper\nWEIGHT 1\0 2\nTEAM 1\n"s);
  EXPECT_FALSE(inside.has_ir);
  EXPECT_TRUE(has_error_on_line(inside, 3)) << codes(inside);
  const Outcome after = expect_robust("NUL after a valid file", samples().front().text + '\0');
  EXPECT_FALSE(after.has_ir);
}

TEST(RobustnessTest, CrlfLineEndingsMeanTheSameAsLf) {
  for (const Sample& sample : samples()) {
    std::string crlf;
    for (const char c : sample.text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    const Outcome lf = expect_robust(sample.name, sample.text);
    const Outcome windows = expect_robust(sample.name + " with CRLF", crlf);
    EXPECT_EQ(windows.has_ir, lf.has_ir) << sample.name;
    EXPECT_EQ(codes(windows), codes(lf)) << sample.name;
    // Old Mac endings (CR alone) are whitespace too: no line breaks, but no crash.
    std::string cr = sample.text;
    std::replace(cr.begin(), cr.end(), '\n', '\r');
    expect_robust(sample.name + " with CR", cr);
  }
}

// ---------------------------------------------------------------------------------------------
// The regression corpus, each input in a child process of its own: an input that crashes the
// compiler again fails alone instead of taking the suite down, and one that hangs again is
// stopped. A hang has no symptom but time, so this is the one place a clock decides: the child
// gets kHangSeconds, thousands of times what any of these inputs takes even in a Debug build.

constexpr auto kHangSeconds = std::chrono::seconds(30);

// Waits for `pid` until `deadline`; kills it and returns nullopt when the deadline passes.
std::optional<int> wait_until(pid_t pid, Clock::time_point deadline) {
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (Clock::now() >= deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status;
}

std::string isolated_problem(const std::string& text) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return "cannot create a pipe";
  const pid_t pid = fork();
  if (pid < 0) return "cannot fork";
  if (pid == 0) {
    close(pipe_fds[0]);
    // Short, so that the write never blocks on a full pipe the parent only reads at the end.
    const std::string problem = compile_twice(text).problem.substr(0, 1024);
    const ssize_t written = write(pipe_fds[1], problem.data(), problem.size());
    _exit(written == static_cast<ssize_t>(problem.size()) ? 0 : 3);
  }
  close(pipe_fds[1]);
  const std::optional<int> status = wait_until(pid, Clock::now() + kHangSeconds);
  std::string problem(1024, '\0');
  const ssize_t got = read(pipe_fds[0], problem.data(), problem.size());
  close(pipe_fds[0]);
  problem.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
  if (!status) return "no answer within " + std::to_string(kHangSeconds.count()) + " s: a hang";
  if (WIFSIGNALED(*status)) return "killed by signal " + std::to_string(WTERMSIG(*status));
  if (!WIFEXITED(*status) || WEXITSTATUS(*status) != 0) return "the checking child failed";
  return problem;
}

TEST(RobustnessTest, EveryRegressionInputIsAnswered) {
  const fs::path folder = kSourceDir / "tests/compiler/robustness/crashers";
  ASSERT_TRUE(fs::is_directory(folder)) << folder;
  std::vector<fs::path> inputs;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file()) inputs.push_back(entry.path());
  }
  std::sort(inputs.begin(), inputs.end());
  for (const fs::path& input : inputs) {
    const std::string problem = isolated_problem(read_text(input));
    EXPECT_EQ(problem, "") << "crashers/" << input.filename().string();
  }
  EXPECT_FALSE(inputs.empty());
}

// ---------------------------------------------------------------------------------------------
// The real executable, as a coach runs it: `huddle check` on hostile files answers with exit
// code 1 and diagnostics on stderr, and is never killed by a signal.

struct CheckRun {
  bool answered = false;  // false: stopped after kHangSeconds
  bool exited = false;
  int exit_code = -1;
  int signal = 0;
  std::string err;
};

CheckRun run_check(const fs::path& input, const fs::path& err_path) {
  const std::string binary = std::string(HUDDLE_BINARY_DIR) + "/huddle";
  const std::string out_path = err_path.string() + ".stdout";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  std::string arg0 = binary;
  std::string arg1 = "check";
  std::string arg2 = input.string();
  std::array<char*, 4> argv = {arg0.data(), arg1.data(), arg2.data(), nullptr};
  pid_t pid = 0;
  CheckRun run;
  const int spawned = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return run;
  const std::optional<int> status = wait_until(pid, Clock::now() + kHangSeconds);
  run.answered = status.has_value();
  if (!status) return run;
  run.exited = WIFEXITED(*status);
  run.exit_code = run.exited ? WEXITSTATUS(*status) : -1;
  run.signal = WIFSIGNALED(*status) ? WTERMSIG(*status) : 0;
  run.err = read_text(err_path);
  return run;
}

TEST(RobustnessTest, CheckCommandAnswersHostileFilesWithExitCodeOne) {
  const fs::path binary = fs::path(HUDDLE_BINARY_DIR) / "huddle";
  ASSERT_TRUE(fs::exists(binary)) << binary << " is not built";
  const fs::path dir = kWorkDir / "check";
  fs::remove_all(dir);
  const std::vector<std::pair<std::string, std::string>> inputs = {
      {"invalid_utf8.play", in_context("\xC0\xAF")},
      {"nul.play", "PLAY A\0 ROLES 1 Goalkeeper\n"s},
      {"deep_parens.play", "PREDICATE p = " + repeat("(", 100000) + "half > 1"},
      {"plus.play", repeat("+", 64 << 10)},
      {"truncated.play",
       samples().back().text.substr(0, samples().back().text.size() / 2) + "PLAY"},
      {"huge_number.play", "PLAY A WEIGHT " + repeat("9", 400) + " ROLES 1 Goalkeeper\nTEAM 1\n"},
  };
  for (const auto& [name, text] : inputs) {
    write_text(dir / name, text);
    const CheckRun run = run_check(dir / name, dir / (name + ".stderr"));
    EXPECT_TRUE(run.answered) << name << ": huddle check did not answer: a hang";
    EXPECT_EQ(run.signal, 0) << name << ": huddle check was killed by signal " << run.signal;
    EXPECT_TRUE(run.exited) << name;
    EXPECT_EQ(run.exit_code, 1) << name << "\n" << run.err;
    EXPECT_FALSE(run.err.empty()) << name << ": no diagnostics on stderr";
  }
}

}  // namespace
}  // namespace huddle
