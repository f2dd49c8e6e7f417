#include "cli/command.h"

#include <array>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>

#include "server/serve.h"
#include "sim/match/match_config.h"
#include "sim/physics/profile.h"

namespace huddle::cli {

// The help texts keep their layout: they are pieced together from string macros.
// clang-format off
// The fault flags of `run` and `serve` (MatchFlags, cli/flags.h): one text for both usages.
#define HUDDLE_FAULT_FLAGS_HELP                                                             \
  "\n"                                                                                      \
  "Faults (TEAM is home or away, NUMBER a robot 1..TEAM, times s of match time from the\n"  \
  "first kickoff, pauses included; each may be given many times):\n"                        \
  "  --penalise TEAM:NUMBER@T[+S]  take the robot off at T for S s (default {penalty})\n"   \
  "  --crash TEAM:NUMBER@T     the robot crashes at T and leaves for good\n"                \
  "  --crash-leader TEAM@T     whichever robot leads the team at T crashes\n"               \
  "  --radio-out TEAM@T1-T2    nothing of the team's radio gets through from T1 to T2\n"    \
  "  --penalty-rate R, --crash-rate R\n"                                                    \
  "                            random penalties, crashes per robot per minute of play\n"    \
  "                            (default 0), from the match seed\n"                          \
  "  --faults FILE             the faults of FILE, one a line in the words above without\n" \
  "                            their --: `crash away:3@120`; `#` starts a comment\n"

// The flags that shape a match, which `run` and `serve` read alike (MatchFlags, cli/flags.h):
// one text for both usages. Each {name} is a default, filled in from where it is defined
// (with_defaults below).
#define HUDDLE_MATCH_FLAGS_HELP                                                             \
  "  --home FILE, --away FILE  the playbooks (default: the example playbooks\n"             \
  "                            plays/cmpack_legged.play against\n"                          \
  "                            plays/clockwork_orange_2001.play, from huddle's share\n"     \
  "                            folder or source tree); both must field the same TEAM\n"     \
  "  --profile NAME            legged (default: 6 m x 4 m, slow robots) or midsize\n"       \
  "  --seed N                  the match seed (default {seed}): the same seed, playbooks and\n" \
  "                            flags give the same match and the same log, byte for byte\n" \
  "  --half-seconds S          seconds of play per half (default: the profile's {half})\n"  \
  "  --halftime-seconds S      length of the halftime break (default {halftime})\n"         \
  "  --latency S, --jitter S   both radios' one-way delay and its uniform jitter\n"         \
  "                            (default {latency} and {jitter})\n"                          \
  "  --loss F                  fraction of radio messages lost, 0 to 1 (default {loss})\n"

// The warning flags of every command that compiles (compiler/diag/warning_policy.h).
#define HUDDLE_WARNING_FLAGS_HELP                                                           \
  "  -Wno-CODE                 do not report warning CODE (e.g. -Wno-PB503); a comment\n"  \
  "                            `# huddle: allow CODE` silences the one on the next line\n"  \
  "  -Werror                   report every warning left as an error (then there is no IR)\n"

namespace {

std::string number_text(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

// `text` with each {name} replaced by the default it names, from the constants that define it:
// the help never states a default of its own.
std::string with_defaults(std::string_view text) {
  const sim::match::MatchOptions match;
  const sim::referee::RefereeConfig referee = sim::referee::default_referee_config();
  const sim::net::NetworkConfig network = sim::net::default_network_config();
  const server::ServeOptions serve;
  const std::pair<std::string_view, std::string> defaults[] = {
      {"{seed}", std::to_string(match.seed)},
      {"{half}", number_text(sim::physics::find_profile(match.profile)->half_seconds)},
      {"{halftime}", number_text(referee.halftime_seconds)},
      {"{penalty}", number_text(referee.penalty_seconds)},
      {"{latency}", number_text(network.latency)},
      {"{jitter}", number_text(network.jitter)},
      {"{loss}", number_text(network.loss)},
      {"{port}", std::to_string(serve.port)},
      {"{bind}", serve.bind},
      {"{speed}", number_text(serve.speed)},
      {"{rate}", number_text(serve.rate)},
      {"{min_rate}", number_text(server::kMinRate)},
      {"{max_rate}", number_text(server::kMaxRate)},
      {"{log_dir}", serve.log_dir},
      {"{max_viewers}", std::to_string(serve.max_viewers)},
      {"{per_address}", std::to_string(serve.max_per_address)},
  };
  std::string out(text);
  for (const auto& [name, value] : defaults) {
    for (std::size_t at; (at = out.find(name)) != std::string::npos;) {
      out.replace(at, name.size(), value);
    }
  }
  return out;
}

}  // namespace

namespace {
const std::array<Command, 7> kCommandTexts = {{
      {"check", "check playbooks and report their diagnostics",
       "usage: huddle check [--format=text|json] [-Wno-CODE]... [-Werror] FILE...\n"
       "\n"
       "Checks each playbook and reports every error, warning and note:\n"
       "  FILE:LINE:COL: error[CODE]: message   (then the line and a caret), on stderr;\n"
       "  with --format=json, one JSON document on stdout instead (docs/language.md).\n"
       "\n"
       HUDDLE_WARNING_FLAGS_HELP
       "\n"
       "Exit status: 0 when every file is valid (warnings allowed), 1 when any file has an\n"
       "error, 2 on a usage or I/O error.\n",
       run_check},
      {"compile", "compile a playbook to its IR (JSON)",
       "usage: huddle compile [--format=text|json] [-Wno-CODE]... [-Werror] FILE [-o OUT]\n"
       "\n"
       "Compiles FILE and writes its IR as JSON (docs/ir.md) to OUT, or to stdout. The output\n"
       "is byte-identical for the same input. Diagnostics go to stderr (as JSON with\n"
       "--format=json). On any error nothing is written, and an existing OUT stays as it was.\n"
       "\n"
       HUDDLE_WARNING_FLAGS_HELP
       "\n"
       "Exit status: 0 on success, 1 when FILE has an error, 2 on a usage or I/O error.\n",
       run_compile},
      {"run", "play a headless match and print its coordination metrics",
       "usage: huddle run [--home FILE] [--away FILE] [--profile legged|midsize] [--seed N]\n"
       "                  [--half-seconds S] [--halftime-seconds S] [--latency SECONDS]\n"
       "                  [--jitter SECONDS] [--loss FRACTION] [FAULTS] [--log FILE] [--json]\n"
       "                  [--home-weights FILE] [--away-weights FILE] [-Wno-CODE]... [-Werror]\n"
       "\n"
       "Compiles both playbooks, plays one match between them as fast as the machine allows,\n"
       "and prints the score and, per team, the time per play, the share of it the field\n"
       "players agreed on the play, the time per role of each robot, the role changes and\n"
       "the mean +- std of the time between them, oscillations, time in fallback and leader\n"
       "changes, all computed from the match's log (docs/log.md).\n"
       "\n"
       HUDDLE_MATCH_FLAGS_HELP
       "  --log FILE                also write the match log (JSON Lines) to FILE\n"
       "  --json                    print the metrics as one JSON document instead\n"
       "  --home-weights FILE, --away-weights FILE\n"
       "                            a playbook with ADAPT: the team starts from the weights\n"
       "                            it learnt in earlier matches, read from FILE when it\n"
       "                            exists, and FILE gets its weights at the final whistle, so\n"
       "                            a series of runs against one opponent is one learning run\n"
       HUDDLE_WARNING_FLAGS_HELP
       HUDDLE_FAULT_FLAGS_HELP
       "\n"
       "Exit status: 0 after a match, 1 when a playbook has errors (its diagnostics are\n"
       "printed), 2 on a usage or I/O error.\n",
       run_run},
      {"experiment", "run an experiment's trials on every core, or on a Slurm cluster",
       "usage: huddle experiment FILE [-j N] [--out DIR] [--shard I/N] [--list]\n"
       "       huddle experiment FILE --slurm [--shards N] [--submit] [--out DIR]\n"
       "       huddle experiment merge DIR... [--out DIR]\n"
       "\n"
       "Plays the trials an experiment file declares (docs/experiments.md: its configurations,\n"
       "the number of trials, the seed and the measures) and writes into DIR (default\n"
       "results/NAME, NAME the file's stem) each trial's result as it finishes (trials.jsonl),\n"
       "then, once every trial is there, the summary: a table on the terminal, results.json,\n"
       "results.csv, report.html and the plots. The results are the same whatever -j or shard:\n"
       "each trial's seed derives from the experiment's seed and the trial's index. A rerun\n"
       "into the same DIR continues where it stopped; Ctrl-C stops at once and keeps every\n"
       "finished trial.\n"
       "\n"
       "  -j N, --jobs N            trials played at once (default: every core)\n"
       "  --out DIR                 the output folder\n"
       "  --shard I/N               play only part I (0 to N-1) of N, for a cluster's task:\n"
       "                            the trials whose number modulo N is I\n"
       "  --list                    check the file and list its configurations; play nothing\n"
       "  --slurm                   write DIR/slurm/run.sbatch, a job array of --shards tasks\n"
       "                            (default 4) each playing its shard on -j CPUs (default 1),\n"
       "                            and merge.sbatch, which merges them; with --submit, submit\n"
       "                            both (sbatch)\n"
       "  merge DIR...              combine shards' folders into --out: exactly the results\n"
       "                            of a single run\n"
       "\n"
       "Exit status: 0 when every trial asked for is done, 1 when the file has errors (they are\n"
       "printed as `huddle check` prints a playbook's), 2 on a usage or I/O error, 130 when\n"
       "interrupted (the finished trials are kept).\n",
       run_experiment},
      {"serve", "serve a live match to browsers, with coach controls",
       "usage: huddle serve [--home FILE] [--away FILE] [--port N] [--bind ADDR] [--speed X]\n"
       "                    [--seed N] [--profile legged|midsize] [--latency S] [--jitter S]\n"
       "                    [--loss F] [--rate HZ] [--half-seconds S] [--halftime-seconds S]\n"
       "                    [--log-dir DIR] [--web-root DIR] [--home-token-file F]\n"
       "                    [--away-token-file F] [--home-token T] [--away-token T]\n"
       "                    [--max-viewers N] [--max-per-address N] [--allow-origin URL]...\n"
       "                    [--tls-cert FILE --tls-key FILE] [FAULTS] [-Wno-CODE]... [-Werror]\n"
       "\n"
       "Compiles both playbooks, plays one match between them in real time and serves it: the\n"
       "viewer's files, a JSON API and a WebSocket that streams state and events\n"
       "(docs/protocol.md). Each team's coach token is printed at start-up; a coach connects\n"
       "with it to call the team's timeout and, at halftime or during a timeout, force a play,\n"
       "change weights or upload a new playbook. After full time the final state stays on.\n"
       "SIGINT, SIGTERM or SIGHUP stops the server, with the match log complete. Once it\n"
       "listens it prints a line `Huddle serving URL` (with --port 0, the port it chose), for\n"
       "a script to wait for.\n"
       "\n"
       HUDDLE_MATCH_FLAGS_HELP
       "  --port N                  the TCP port (default {port}; 0: any free port)\n"
       "  --bind ADDR               the address to listen on (default {bind})\n"
       "  --speed X                 match seconds per second of wall time (default {speed})\n"
       "  --rate HZ                 state frames per second to viewers, {min_rate} to {max_rate}\n"
       "                            (default {rate})\n"
       "  --log-dir DIR             where match logs go (default ./{log_dir})\n"
       "  --web-root DIR            the viewer's files (default: $HUDDLE_WEB_ROOT, else\n"
       "                            share/huddle/web beside the installed huddle, else the\n"
       "                            source tree's web/)\n"
       "  --home-token-file F, --away-token-file F\n"
       "                            read a coach's secret token from the first line of F\n"
       "  --home-token T, --away-token T\n"
       "                            the token itself (visible in `ps`: prefer a file or\n"
       "                            $HUDDLE_HOME_TOKEN / $HUDDLE_AWAY_TOKEN). Default: random.\n"
       "                            A given token must carry at least 128 bits: 32 hex\n"
       "                            digits or 22 letters and digits (`openssl rand -hex 16`)\n"
       "  --max-viewers N           WebSocket viewers at once (default {max_viewers}; 0: no limit)\n"
       "  --max-per-address N       connections at once from one IP address (default {per_address};\n"
       "                            0: no limit); one more is answered 503\n"
       "  --allow-origin URL        also let pages of URL (e.g. https://lab.example:8443) open\n"
       "                            the WebSocket; by default only the server's own pages may\n"
       "  --tls-cert FILE, --tls-key FILE\n"
       "                            serve https:// and wss:// with this PEM certificate\n"
       "                            (chain) and private key\n"
       HUDDLE_WARNING_FLAGS_HELP
       "                            (for both playbooks and every coach's upload)\n"
       HUDDLE_FAULT_FLAGS_HELP
       "\n"
       "Exit status: 0 after a clean stop, 1 when a playbook has errors (its diagnostics are\n"
       "printed), 2 on a usage error or when the server cannot start.\n",
       run_serve},
      {"lsp", "the language server for editors, on stdin/stdout",
       "usage: huddle lsp [--prelude-dir DIR] [-Wno-CODE]... [-Werror]\n"
       "\n"
       "Speaks the Language Server Protocol (JSON-RPC) on stdin and stdout, for an editor to\n"
       "start (editors/vscode/ does). It answers from the compiler itself: the diagnostics of\n"
       "`huddle check` as you type, hover, go to definition and find references (the\n"
       "prelude's too), completion in context, document symbols and rename (docs/editor.md).\n"
       "\n"
       "  --prelude-dir DIR         where to write the prelude, read-only, for the editor to\n"
       "                            open (default: $TMPDIR, else /tmp)\n"
       HUDDLE_WARNING_FLAGS_HELP
       "\n"
       "Exit status: 0 after the client's shutdown and exit, 1 when the client exits or\n"
       "closes the input without a shutdown, 2 on a usage error.\n",
       run_lsp},
      {"fmt", "rewrite playbooks in their one canonical layout",
       "usage: huddle fmt [--check] [FILE...]\n"
       "\n"
       "Rewrites each playbook in place in the canonical layout of docs/language.md (\"Layout\"):\n"
       "one declaration or directive a line, ROLE clauses indented by 2, one space between\n"
       "words and around operators, every comment kept where it was, at most one blank line in\n"
       "a row. Only spaces and line breaks change: the IR stays byte for byte the same. With\n"
       "no FILE, or FILE `-`, reads stdin and writes the result to stdout. A file with a syntax\n"
       "error is left as it was and its errors are reported.\n"
       "\n"
       "  --check                   write nothing; list on stdout the files that would change\n"
       "\n"
       "Exit status: 0 when every file is formatted (with --check: none would change), 1 when\n"
       "a file has a syntax error or, with --check, would change, 2 on a usage or I/O error.\n",
       run_fmt},
}};

}  // namespace

std::span<const Command> commands() {
  static const std::array<Command, 7> kCommands = [] {
    std::array<Command, 7> commands = kCommandTexts;
    static std::array<std::string, 7> usages;
    for (std::size_t i = 0; i < commands.size(); ++i) {
      usages[i] = with_defaults(commands[i].usage);
      commands[i].usage = usages[i];
    }
    return commands;
  }();
  return kCommands;
}

// clang-format on

#undef HUDDLE_FAULT_FLAGS_HELP
#undef HUDDLE_MATCH_FLAGS_HELP
#undef HUDDLE_WARNING_FLAGS_HELP

const Command& command_named(std::string_view name) {
  for (const Command& command : commands()) {
    if (command.name == name) return command;
  }
  std::abort();  // a command's own name is always in the table
}

bool wants_help(std::span<const std::string_view> args) {
  for (std::string_view arg : args) {
    if (arg == "--help" || arg == "-h") return true;
  }
  return false;
}

int usage_error(std::string_view command, std::string_view message) {
  std::fprintf(stderr, "huddle %.*s: %.*s\n(see `huddle %.*s --help`)\n",
               static_cast<int>(command.size()), command.data(), static_cast<int>(message.size()),
               message.data(), static_cast<int>(command.size()), command.data());
  return kExitUsage;
}

}  // namespace huddle::cli
