// The `huddle` executable as a user runs it: exit codes, the console format, JSON output.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

namespace {

namespace fs = std::filesystem;

const std::string kHuddle = std::string(HUDDLE_BINARY_DIR) + "/huddle";

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class CliTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(HUDDLE_BINARY_DIR) / "test-tmp" /
           testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  // `wrapper` goes before the executable (e.g. "timeout 60 ").
  CommandResult huddle(const std::string& args, const std::string& wrapper = "") {
    const fs::path out = dir_ / "stdout";
    const fs::path err = dir_ / "stderr";
    const std::string command =
        wrapper + kHuddle + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    CommandResult run;
    EXPECT_TRUE(WIFEXITED(status)) << "huddle died: " << command;
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.out = read_text(out);
    run.err = read_text(err);
    return run;
  }

  fs::path dir_;
};

const char* kUnknownRole =
    "TEAM 1\n"
    "DEFAULT Lonely\n"
    "PLAY Lonely\n"
    "  ROLES 1 Golie\n";

// The help states each default as the code defines it: every {name} in the texts is filled in.
TEST_F(CliTest, HelpTextsStateTheDefaultsTheCodeUses) {
  for (const char* command : {"check", "compile", "run", "experiment", "serve", "lsp", "fmt"}) {
    const CommandResult help = huddle(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_EQ(help.out.find("{"), std::string::npos) << command << ":\n" << help.out;
  }
  const CommandResult serve = huddle("serve --help");
  for (const char* stated : {"(default 8080;", "(default 127.0.0.1)", "(default 20)", "1 to 60",
                             "(default 2000;", "(default 64;", "(default ./logs)"}) {
    EXPECT_NE(serve.out.find(stated), std::string::npos) << stated;
  }
  const CommandResult run = huddle("run --help");
  for (const char* stated : {"(default 1):", "the profile's 600", "(default 60)",
                             "(default 0.05 and 0.01)", "(default 30)"}) {
    EXPECT_NE(run.out.find(stated), std::string::npos) << stated;
  }
}

TEST_F(CliTest, CheckOfAValidPlaybookExitsZeroSilently) {
  const CommandResult run = huddle("check plays/cmpack_legged.play");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
}

TEST_F(CliTest, CheckOfFigureTwoSaysWhichPlayIsTheDefault) {
  const CommandResult run = huddle("check plays/fig2_strong_defense.play");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("note[PB902]: no `DEFAULT` is given; the first play `StrongDefense`"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("error"), std::string::npos) << run.err;
}

TEST_F(CliTest, CheckReportsAnErrorAtItsLineAndColumnWithACaret) {
  const fs::path file = write("bad.play", kUnknownRole);
  const CommandResult run = huddle("check " + file.string());
  EXPECT_EQ(run.exit_code, 1);
  const std::string expected = file.string() +
                               ":4:11: error[PB202]: unknown role `Golie`\n"
                               "    ROLES 1 Golie\n"
                               "            ^~~~~\n";
  EXPECT_EQ(run.err.substr(0, expected.size()), expected) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST_F(CliTest, CheckReportsEveryFileAndFailsIfAnyHasAnError) {
  const fs::path bad = write("bad.play", kUnknownRole);
  const CommandResult run = huddle("check plays/cmpack_legged.play " + bad.string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("bad.play:4:11"), std::string::npos) << run.err;
}

TEST_F(CliTest, CheckAsJsonGivesCodesLevelsAndSpans) {
  const fs::path file = write("bad.play", kUnknownRole);
  const CommandResult run = huddle("check --format=json " + file.string());
  EXPECT_EQ(run.exit_code, 1);
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["version"], 1);
  EXPECT_EQ(json["errors"], 1);
  ASSERT_EQ(json["files"].size(), 1u);
  const auto& d = json["diagnostics"].at(0);
  EXPECT_EQ(d["code"], "PB202");
  EXPECT_EQ(d["level"], "error");
  EXPECT_EQ(d["message"], "unknown role `Golie`");
  const auto& span = d["spans"].at(0);
  EXPECT_EQ(span["file"], file.string());
  EXPECT_EQ(span["line_start"], 4);
  EXPECT_EQ(span["column_start"], 11);
  EXPECT_EQ(span["column_end"], 16);
  EXPECT_EQ(run.err, "");
}

TEST_F(CliTest, CheckAsJsonOfAValidFileHasNoDiagnostics) {
  const CommandResult run = huddle("check --format=json plays/clockwork_orange_2002.play");
  EXPECT_EQ(run.exit_code, 0);
  const auto json = nlohmann::json::parse(run.out);
  EXPECT_EQ(json["errors"], 0);
  EXPECT_EQ(json["warnings"], 0);
}

TEST_F(CliTest, UsageAndInputOutputErrorsExitTwo) {
  EXPECT_EQ(huddle("check").exit_code, 2);
  EXPECT_EQ(huddle("check --format=xml plays/cmpack_legged.play").exit_code, 2);
  EXPECT_EQ(huddle("check --frobnicate plays/cmpack_legged.play").exit_code, 2);
  const CommandResult missing = huddle("check " + (dir_ / "nowhere.play").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot read"), std::string::npos) << missing.err;
  EXPECT_EQ(huddle("compile").exit_code, 2);
  EXPECT_EQ(huddle("compile plays/cmpack_legged.play -o").exit_code, 2);
  EXPECT_EQ(huddle("frobnicate").exit_code, 2);
}

TEST_F(CliTest, CompileWritesTheSameIrEveryTime) {
  const fs::path first = dir_ / "first.json";
  const fs::path second = dir_ / "second.json";
  ASSERT_EQ(huddle("compile plays/cmpack_legged.play -o " + first.string()).exit_code, 0);
  ASSERT_EQ(huddle("compile plays/cmpack_legged.play -o " + second.string()).exit_code, 0);
  const std::string ir = read_text(first);
  EXPECT_EQ(ir, read_text(second));
  const auto json = nlohmann::json::parse(ir);
  EXPECT_EQ(json["ir_version"], 3);
  const CommandResult to_stdout = huddle("compile plays/cmpack_legged.play");
  EXPECT_EQ(to_stdout.out, ir);
}

TEST_F(CliTest, CompileWithAnErrorLeavesTheOutputAsItWas) {
  const fs::path bad = write("bad.play", kUnknownRole);
  const fs::path out = write("good.ir.json", "the good one\n");
  const CommandResult run = huddle("compile " + bad.string() + " -o " + out.string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(read_text(out), "the good one\n");
  EXPECT_NE(run.err.find("error[PB202]"), std::string::npos);
}

// Two warnings: PB503 on line 3 (ball.x) and on line 4 (ball.y).
const char* kTwoWarnings =
    "TEAM 1\n"
    "DEFAULT Lonely\n"
    "PREDICATE upfield = ball.x > 1\n"
    "PREDICATE left = ball.y > 0\n"
    "PLAY Lonely\n"
    "  APPLICABLE upfield left\n"
    "  ROLES 1 Striker\n";

TEST_F(CliTest, WarningsCanBeTurnedOffByCodeAndBecomeErrorsWithWerror) {
  const fs::path file = write("warn.play", kTwoWarnings);
  const CommandResult plain = huddle("check " + file.string());
  EXPECT_EQ(plain.exit_code, 0);
  EXPECT_NE(plain.err.find("0 errors and 2 warnings\n"), std::string::npos) << plain.err;

  const CommandResult off = huddle("check -Wno-PB503 " + file.string());
  EXPECT_EQ(off.exit_code, 0);
  EXPECT_EQ(off.err.find("warning[PB503]"), std::string::npos) << off.err;
  EXPECT_NE(off.err.find("0 errors and 0 warnings (2 more silenced)"), std::string::npos)
      << off.err;

  // -Werror: the warnings are errors, so there is no IR and nothing is written.
  const fs::path out = write("kept.ir.json", "the good one\n");
  const CommandResult strict = huddle("compile -Werror " + file.string() + " -o " + out.string());
  EXPECT_EQ(strict.exit_code, 1);
  EXPECT_NE(strict.err.find(":3:21: error[PB503]: comparison on continuous feature `ball.x`"),
            std::string::npos)
      << strict.err;
  EXPECT_NE(strict.err.find("it can oscillate [-Werror]"), std::string::npos) << strict.err;
  EXPECT_EQ(read_text(out), "the good one\n");
  // Both together: what is turned off is not made an error.
  EXPECT_EQ(huddle("compile -Werror -Wno-PB503 " + file.string() + " -o " + out.string()).exit_code,
            0);
  // Only a warning's code can be turned off, and run and serve take the flags too.
  const CommandResult error_code = huddle("check -Wno-PB202 " + file.string());
  EXPECT_EQ(error_code.exit_code, 2);
  EXPECT_NE(error_code.err.find("`PB202` is an error, and only warnings can be silenced"),
            std::string::npos)
      << error_code.err;
  EXPECT_EQ(huddle("check -Wno-PB999 " + file.string()).exit_code, 2);
  EXPECT_EQ(huddle("check -Wno- " + file.string()).exit_code, 2);
  const CommandResult run = huddle("run -Werror --home " + file.string() + " --away " +
                                   file.string() + " --half-seconds 1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("error[PB503]"), std::string::npos) << run.err;
  const CommandResult serve = huddle(
      "serve --port 0 -Werror --home " + file.string() + " --away " + file.string(), "timeout 20 ");
  EXPECT_EQ(serve.exit_code, 1) << "serve does not start on a playbook that -Werror refuses";
}

// The last line of `check` counts what it printed, in the singular for one (cli/
// diagnostic_output.cpp); a file with warnings only is valid and prints each of them.
TEST_F(CliTest, CheckCountsErrorsAndWarningsInItsLastLine) {
  const fs::path two = write("two.play", kTwoWarnings);
  const CommandResult warnings_only = huddle("check " + two.string());
  EXPECT_EQ(warnings_only.exit_code, 0);
  EXPECT_EQ(warnings_only.out, "");
  EXPECT_NE(warnings_only.err.find(two.string() + ":3:21: warning[PB503]"), std::string::npos)
      << warnings_only.err;
  EXPECT_NE(warnings_only.err.find(two.string() + ":4:18: warning[PB503]"), std::string::npos)
      << warnings_only.err;
  EXPECT_TRUE(warnings_only.err.ends_with("\n0 errors and 2 warnings\n")) << warnings_only.err;

  std::string one_warning = kTwoWarnings;
  one_warning.replace(one_warning.find("ball.y > 0"), 10, "ourScore > 0");
  const fs::path one = write("one.play", one_warning);
  const CommandResult single = huddle("check " + one.string());
  EXPECT_EQ(single.exit_code, 0);
  EXPECT_TRUE(single.err.ends_with("\n0 errors and 1 warning\n")) << single.err;

  // One error (an unknown role) beside the one warning; then three of each: PB503 on lines 3, 4
  // and 5, PB202 for `Golie` twice and `Strikr` once.
  std::string one_each = one_warning;
  one_each.replace(one_each.find("Striker"), 7, "Golie");
  const CommandResult singular = huddle("check " + write("one_each.play", one_each).string());
  EXPECT_EQ(singular.exit_code, 1);
  EXPECT_TRUE(singular.err.ends_with("\n1 error and 1 warning\n")) << singular.err;

  const std::string many =
      "TEAM 2\n"
      "DEFAULT Pair\n"
      "PREDICATE upfield = ball.x > 1\n"
      "PREDICATE left = ball.y > 0\n"
      "PREDICATE wide = ball.y < 1\n"
      "PLAY Pair\n"
      "  APPLICABLE upfield left wide\n"
      "  ROLES 1 Golie\n"
      "  ROLES 2 Golie Strikr\n";
  const CommandResult plural = huddle("check " + write("many.play", many).string());
  EXPECT_EQ(plural.exit_code, 1);
  EXPECT_TRUE(plural.err.ends_with("\n3 errors and 3 warnings\n")) << plural.err;

  // A note counts as neither: the Fig. 2 file has one note and nothing else, so no last line.
  const CommandResult note = huddle("check plays/fig2_strong_defense.play");
  EXPECT_EQ(note.exit_code, 0);
  EXPECT_NE(note.err.find("note[PB902]"), std::string::npos) << note.err;
  EXPECT_EQ(note.err.find(" warning"), std::string::npos) << note.err;
}

TEST_F(CliTest, AnAllowCommentSilencesTheWarningOnTheNextLineOnly) {
  std::string text = kTwoWarnings;
  text.insert(text.find("PREDICATE left"), "# huddle: allow PB503\n");
  const fs::path file = write("allow.play", text);
  const CommandResult run = huddle("check --format=json " + file.string());
  EXPECT_EQ(run.exit_code, 0);
  const auto json = nlohmann::json::parse(run.out);
  ASSERT_EQ(json["warnings"], 1) << run.out;
  EXPECT_EQ(json["diagnostics"].at(0)["spans"].at(0)["line_start"], 3) << "ball.x's stays";
  ASSERT_EQ(json["silenced"].size(), 1u) << run.out;
  EXPECT_EQ(json["silenced"].at(0)["code"], "PB503");
  EXPECT_EQ(json["silenced"].at(0)["silenced_by"], "comment");
  EXPECT_EQ(json["silenced"].at(0)["spans"].at(0)["line_start"], 5);
  EXPECT_EQ(json["warning_policy"]["warnings_as_errors"], false);

  const CommandResult strict = huddle("check --format=json -Werror -Wno-PB503 " + file.string());
  EXPECT_EQ(strict.exit_code, 0);
  const auto both = nlohmann::json::parse(strict.out);
  EXPECT_EQ(both["warning_policy"]["disabled"], nlohmann::json::array({"PB503"}));
  EXPECT_EQ(both["warning_policy"]["warnings_as_errors"], true);
  EXPECT_EQ(both["silenced"].size(), 2u);
  EXPECT_EQ(both["silenced"].at(0)["silenced_by"], "flag");

  const CommandResult promoted = huddle("check --format=json -Werror " + file.string());
  EXPECT_EQ(promoted.exit_code, 1);
  const auto error = nlohmann::json::parse(promoted.out)["diagnostics"].at(0);
  EXPECT_EQ(error["level"], "error");
  EXPECT_EQ(error["promoted_from"], "warning");
}

// `run` and `serve` share the flags that shape a match (cli/flags.h): each bad value is the
// same usage error, word for word, from both. serve would start a server if a case slipped
// through, so each call is bounded by `timeout`.
TEST_F(CliTest, RunAndServeRejectBadMatchFlagsAlike) {
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"--profile underwater", "`--profile` needs legged or midsize, not `underwater`"},
      {"--seed -3", "`--seed` needs a whole number >= 0, not `-3`"},
      {"--seed=1.5", "`--seed` needs a whole number >= 0, not `1.5`"},
      {"--half-seconds 0", "`--half-seconds` needs a number of seconds > 0, not `0`"},
      {"--halftime-seconds -1", "`--halftime-seconds` needs a number of seconds >= 0, not `-1`"},
      {"--latency -0.1", "`--latency` needs a number of seconds >= 0, not `-0.1`"},
      {"--jitter=nan", "`--jitter` needs a number of seconds >= 0, not `nan`"},
      {"--loss 1.5", "`--loss` needs a fraction from 0 to 1, not `1.5`"},
      {"--loss=fifty", "`--loss` needs a fraction from 0 to 1, not `fifty`"},
      {"--home", "`--home` needs a value"},
      {"--seed 2 --away", "`--away` needs a value"},
      {"--halftime-seconds", "`--halftime-seconds` needs a value"},
  };
  for (const char* command : {"run", "serve"}) {
    for (const auto& c : cases) {
      const std::string args = std::string(command) + " " + c.args;
      const CommandResult run = huddle(args, "timeout 60 ");
      EXPECT_EQ(run.exit_code, 2) << args;
      EXPECT_EQ(run.err, "huddle " + std::string(command) + ": " + c.message + "\n(see `huddle " +
                             command + " --help`)\n")
          << args;
      EXPECT_EQ(run.out, "") << args;
    }
  }
}

// Beyond each flag's own check, `run` and `serve` make the match from the same options and check
// it alike (sim/match/match_config.h): a robot the playbooks do not field, or playbooks of two
// sizes, is the same usage error from both, and serve refuses it before it writes a log.
TEST_F(CliTest, RunAndServeRefuseAnUnplayableMatchAlike) {
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"--crash home:5@10",
       "the match cannot be played:\n  fault script: no robot 5 in the home team (TEAM 4)"},
      {"--away plays/ball_advancement_dsi.play",
       "the match cannot be played:\n  the playbooks field teams of different sizes (home TEAM "
       "4, away TEAM 3): both teams must field the same number of robots"},
  };
  const fs::path logs = dir_ / "logs";
  for (const std::string command : {"run", "serve"}) {
    for (const auto& c : cases) {
      std::string args = command + " " + c.args;
      if (command == "serve") args += " --port 0 --log-dir " + logs.string();
      const CommandResult run = huddle(args, "timeout 60 ");
      EXPECT_EQ(run.exit_code, 2) << args;
      EXPECT_EQ(run.err, "huddle " + command + ": " + c.message + "\n(see `huddle " + command +
                             " --help`)\n")
          << args;
      EXPECT_EQ(run.out, "") << args;
    }
  }
  EXPECT_FALSE(fs::exists(logs)) << "serve began a log of a match it refused";
}

// The fault flags and fault files (cli/flags.h) are match flags too: a bad fault is the same
// usage error from both, naming the flag, or the file and line, and what it needs.
TEST_F(CliTest, RunAndServeRejectBadFaultsAlike) {
  const fs::path bad_word =
      write("bad_word.faults", "# faults\ncrash home:2@10\nexplode home:1@3\n");
  const fs::path bad_value = write("bad_value.faults", "\n\n  radio-out away@30-20  # backwards\n");
  const fs::path two_values = write("two_values.faults", "crash home:2@10 away:1@5\n");
  const std::string robot =
      "TEAM:NUMBER@SECONDS, TEAM home or away, NUMBER 1 to 6 (e.g. away:3@120)";
  const std::string penalty =
      "TEAM:NUMBER@SECONDS[+SECONDS], TEAM home or away, NUMBER 1 to 6 (e.g. home:2@60+30)";
  const std::string outage =
      "TEAM@FROM-TO, TEAM home or away, FROM < TO seconds (e.g. away@100-130)";
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"--crash visitors:2@10", "`--crash` needs " + robot + ", not `visitors:2@10`"},
      {"--crash home:0@10", "`--crash` needs " + robot + ", not `home:0@10`"},
      {"--crash home:2", "`--crash` needs " + robot + ", not `home:2`"},
      {"--crash home:2@10+5", "`--crash` needs " + robot + ", not `home:2@10+5`"},
      {"--penalise=away:7@10", "`--penalise` needs " + penalty + ", not `away:7@10`"},
      {"--penalise away:1@-1", "`--penalise` needs " + penalty + ", not `away:1@-1`"},
      {"--penalise away:1@5+0", "`--penalise` needs " + penalty + ", not `away:1@5+0`"},
      {"--crash-leader home:1@5",
       "`--crash-leader` needs TEAM@SECONDS, TEAM home or away (e.g. home@200), not `home:1@5`"},
      {"--radio-out away@30-20", "`--radio-out` needs " + outage + ", not `away@30-20`"},
      {"--radio-out away@30", "`--radio-out` needs " + outage + ", not `away@30`"},
      {"--penalty-rate -0.1",
       "`--penalty-rate` needs a rate per robot per minute of play >= 0, not `-0.1`"},
      {"--crash-rate often",
       "`--crash-rate` needs a rate per robot per minute of play >= 0, not `often`"},
      {"--crash", "`--crash` needs a value"},
      {"--faults " + bad_word.string(),
       bad_word.string() + ":3: unknown fault `explode` (the faults: penalise, crash, "
                           "crash-leader, radio-out, penalty-rate, crash-rate)"},
      {"--faults " + bad_value.string(),
       bad_value.string() + ":3: `radio-out` needs " + outage + ", not `away@30-20`"},
      {"--faults " + two_values.string(), two_values.string() + ":1: `crash` needs one value"},
      {"--faults " + (dir_ / "missing.faults").string(),
       "cannot read the fault file " + (dir_ / "missing.faults").string()},
  };
  for (const char* command : {"run", "serve"}) {
    for (const auto& c : cases) {
      const std::string args = std::string(command) + " " + c.args;
      const CommandResult run = huddle(args, "timeout 60 ");
      EXPECT_EQ(run.exit_code, 2) << args;
      const std::string prefix = "huddle " + std::string(command) + ": " + c.message;
      EXPECT_EQ(run.err.substr(0, prefix.size()), prefix) << args;
      EXPECT_NE(run.err.find("(see `huddle " + std::string(command) + " --help`)\n"),
                std::string::npos)
          << args;
      EXPECT_EQ(run.out, "") << args;
    }
  }
}

TEST_F(CliTest, EverySubcommandHasHelp) {
  const CommandResult top = huddle("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("check"), std::string::npos);
  EXPECT_NE(top.out.find("compile"), std::string::npos);
  EXPECT_NE(top.out.find("lsp"), std::string::npos);
  EXPECT_NE(top.out.find("fmt"), std::string::npos);
  EXPECT_NE(top.out.find("run"), std::string::npos);
  EXPECT_NE(top.out.find("serve"), std::string::npos);
  EXPECT_NE(top.out.find("experiment"), std::string::npos);
  for (const char* command : {"check", "compile", "run", "experiment", "serve", "lsp", "fmt"}) {
    const CommandResult help = huddle(std::string(command) + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_NE(help.out.find(std::string("usage: huddle ") + command + " "), std::string::npos)
        << command << " --help shows another command's usage";
    EXPECT_NE(help.out.find("Exit status"), std::string::npos) << command;
  }
}

// serve's exit codes (its --help): 2 for a usage error or a server that cannot start (the port
// taken), and 0 after a clean stop by any of the signals it names, with the match log complete.
TEST_F(CliTest, ServeExitsTwoOnABadFlagOrAPortInUse) {
  const std::string logs = " --log-dir " + (dir_ / "logs").string();
  const CommandResult unknown = huddle("serve --frobnicate" + logs, "timeout 60 ");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err,
            "huddle serve: unknown option `--frobnicate`\n(see `huddle serve --help`)\n");
  const CommandResult port = huddle("serve --port 65536" + logs, "timeout 60 ");
  EXPECT_EQ(port.exit_code, 2);
  EXPECT_NE(port.err.find("`--port` needs a port number 0..65535, not `65536`"), std::string::npos)
      << port.err;

  const int taken = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(taken, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(taken, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(taken, 1), 0);
  socklen_t size = sizeof address;
  ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&address), &size), 0);
  const std::string number = std::to_string(ntohs(address.sin_port));
  const CommandResult busy = huddle("serve --port " + number + logs, "timeout 60 ");
  ::close(taken);
  EXPECT_EQ(busy.exit_code, 2);
  EXPECT_NE(busy.err.find("huddle serve: cannot listen on 127.0.0.1:" + number + ": "),
            std::string::npos)
      << busy.err;
}

TEST_F(CliTest, ServeStopsCleanlyOnEachSignalWithTheLogComplete) {
  for (const int signal : {SIGTERM, SIGINT, SIGHUP}) {
    const std::string name = ::strsignal(signal);
    const fs::path logs = dir_ / ("logs-" + std::to_string(signal));
    const fs::path out = dir_ / ("serve-" + std::to_string(signal) + ".out");
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::execl(kHuddle.c_str(), kHuddle.c_str(), "serve", "--port", "0", "--log-dir", logs.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Signals are handled once it says it is serving; the limit only ends a hung test.
    bool serving = false;
    for (int wait = 0; wait < 1200 && !serving; ++wait) {
      serving = read_text(out).find("Huddle serving http://127.0.0.1:") != std::string::npos;
      if (!serving) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!serving) ::kill(pid, SIGKILL);
    ASSERT_TRUE(serving) << name << ": " << read_text(out);
    ASSERT_EQ(::kill(pid, signal), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status)) << name << ": died of signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 0) << name;
    const std::string said = read_text(out);
    const std::string stopping =
        "huddle serve: signal " + std::to_string(signal) + ", stopping; the match log is ";
    const std::size_t at = said.find(stopping);
    ASSERT_NE(at, std::string::npos) << name << ": " << said;
    const std::size_t from = at + stopping.size();
    const fs::path path = said.substr(from, said.find('\n', from) - from);
    EXPECT_EQ(path.parent_path(), logs) << name;
    // The log's last line is its end record: the match was stopped, not finished.
    std::string log = read_text(path);
    ASSERT_TRUE(log.ends_with("\n")) << name << ": " << path;
    log.pop_back();
    const auto end = nlohmann::json::parse(log.substr(log.rfind('\n') + 1));
    EXPECT_EQ(end["type"], "end") << name;
    EXPECT_EQ(end["finished"], false) << name;
  }
}

const char* kMessy = "TEAM 1  DEFAULT Solo\nPLAY Solo   ROLES 1 Independent # alone\n";
const char* kTidy = "TEAM 1\nDEFAULT Solo\n\nPLAY Solo\nROLES 1 Independent  # alone\n";

TEST_F(CliTest, FmtRewritesInPlaceAndCheckThenPasses) {
  const fs::path messy = write("messy.play", kMessy);
  const fs::path tidy = write("tidy.play", kTidy);
  const CommandResult check = huddle("fmt --check " + messy.string() + " " + tidy.string());
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_EQ(check.out, messy.string() + "\n");  // only the file that would change
  EXPECT_EQ(read_text(messy), kMessy);          // --check writes nothing

  const CommandResult run = huddle("fmt " + messy.string() + " " + tidy.string());
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(read_text(messy), kTidy);
  EXPECT_FALSE(fs::exists(messy.string() + ".tmp"));
  const CommandResult again = huddle("fmt --check " + messy.string() + " " + tidy.string());
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_EQ(again.out, "");
}

TEST_F(CliTest, FmtOfStdinWritesStdout) {
  const fs::path messy = write("messy.play", kMessy);
  const CommandResult run = huddle("fmt < " + messy.string());
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, kTidy);
  EXPECT_EQ(huddle("fmt - < " + messy.string()).out, kTidy);
}

TEST_F(CliTest, FmtLeavesAFileWithASyntaxErrorAsItWas) {
  const std::string bad = "PLAY Solo\n  WEIGHT   heavy\n";
  const fs::path path = write("bad.play", bad);
  const CommandResult run = huddle("fmt " + path.string());
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("bad.play:2:12: error[PB103]"), std::string::npos) << run.err;
  EXPECT_EQ(read_text(path), bad);
  EXPECT_EQ(huddle("fmt --check " + path.string()).exit_code, 1);
}

// Every command that compiles a playbook reads it through compiler::compile_file: a file that
// cannot be read is the same I/O error from each, with the reason, and exit 2.
TEST_F(CliTest, EveryCommandReportsAnUnreadablePlaybookAlike) {
  const std::string missing = (dir_ / "missing.play").string();
  for (const std::string& args :
       {"check " + missing, "compile " + missing, "run --home " + missing,
        "serve --port 0 --log-dir " + (dir_ / "logs").string() + " --home " + missing}) {
    const CommandResult run = huddle(args, "timeout 60 ");
    EXPECT_EQ(run.exit_code, 2) << args;
    const std::string command = args.substr(0, args.find(' '));
    EXPECT_EQ(run.err.substr(0, run.err.find('\n') + 1),
              "huddle " + command + ": cannot read " + missing + ": No such file or directory\n")
        << args;
  }
}

TEST_F(CliTest, FmtUsageAndInputOutputErrorsExitTwo) {
  EXPECT_EQ(huddle("fmt --wide plays/fig2_strong_defense.play").exit_code, 2);
  const CommandResult missing = huddle("fmt --check " + (dir_ / "missing.play").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("cannot read"), std::string::npos);
}

// What CI runs: the shipped playbooks are in the canonical layout.
TEST_F(CliTest, FmtCheckOfTheShippedPlaybooksPasses) {
  const CommandResult run = huddle("fmt --check plays/*.play");
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
}

// `huddle run --home-weights F` carries the home team's learnt weights from match to match: the
// first run creates F, the next reads it and counts one match more.
TEST_F(CliTest, RunCarriesLearntWeightsFromMatchToMatch) {
  const fs::path weights = dir_ / "home.weights";
  const std::string args =
      "run --home plays/adaptation.play --away plays/opponent_rush.play "
      "--half-seconds 3 --halftime-seconds 1 --home-weights " +
      weights.string();
  const CommandResult first = huddle(args);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const nlohmann::json once = nlohmann::json::parse(read_text(weights));
  EXPECT_EQ(once["huddle_weights"], 1);
  EXPECT_EQ(once["matches"], 1);
  for (const char* play : {"Fortress", "Hunt", "Spread"}) {
    EXPECT_TRUE(once["weights"][play].is_number()) << play << " missing: " << once.dump();
  }
  const CommandResult second = huddle(args);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(weights))["matches"], 2);
}

TEST_F(CliTest, RunRefusesWeightsForAPlaybookWithoutAdapt) {
  const CommandResult run = huddle(
      "run --home plays/adaptation_fixed.play --away plays/opponent_rush.play "
      "--half-seconds 1 --home-weights " +
      (dir_ / "home.weights").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--home-weights"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("does not adapt"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "home.weights"));
}

TEST_F(CliTest, RunRefusesABadWeightsFileNamingIt) {
  const fs::path bad = write("bad.weights", R"({"huddle_weights":1,"weights":{"Hunt":99}})");
  const CommandResult run = huddle(
      "run --home plays/adaptation.play --away plays/opponent_rush.play --half-seconds 1 "
      "--home-weights " +
      bad.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(bad.string()), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("`Hunt` 99 is outside the BOUNDS"), std::string::npos) << run.err;
  const fs::path not_json = write("not.weights", "Hunt 2\n");
  const CommandResult garbled = huddle(
      "run --home plays/adaptation.play --away plays/opponent_rush.play --half-seconds 1 "
      "--home-weights " +
      not_json.string());
  EXPECT_EQ(garbled.exit_code, 2);
  EXPECT_NE(garbled.err.find(not_json.string()), std::string::npos) << garbled.err;
}

}  // namespace
