// huddle serve: the usage is in command.cpp.
// Parses the flags, reads the coach tokens (flag, file or environment), and runs the server library
// (server/serve.h), which owns everything else: this file never sees Beast.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "cli/command.h"
#include "cli/flags.h"
#include "cli/install_paths.h"
#include "compiler/diag/source.h"
#include "server/serve.h"

namespace huddle::cli {

namespace {

constexpr std::string_view kName = "serve";

// Where a team's token comes from: --X-token, else --X-token-file, else $HUDDLE_X_TOKEN, else
// the server makes a random one.
struct TokenSource {
  std::optional<std::string> value;
  std::optional<std::string> file;
};

// The token `source` gives, "" for a random one; nullopt after printing the usage error.
std::optional<std::string> read_token(const char* team, const TokenSource& source) {
  const std::string flag = std::string("--") + team + "-token";
  if (source.value && source.file) {
    usage_error(kName, "give `" + flag + "` or `" + flag + "-file`, not both");
    return std::nullopt;
  }
  if (source.value) return source.value;
  if (source.file) {
    std::string error;
    const std::optional<std::string> text = diag::read_file(*source.file, error);
    if (!text) {
      usage_error(kName, "cannot read the " + std::string(team) + " token file " + *source.file +
                             ": " + error);
      return std::nullopt;
    }
    std::string token = text->substr(0, text->find('\n'));
    while (!token.empty() && (token.back() == '\r' || token.back() == ' ')) token.pop_back();
    if (token.empty()) {
      usage_error(kName, "the " + std::string(team) + " token file " + *source.file +
                             " has no token on its first line");
      return std::nullopt;
    }
    return token;
  }
  const std::string variable =
      std::string("HUDDLE_") + (team[0] == 'h' ? "HOME" : "AWAY") + "_TOKEN";
  if (const char* env = std::getenv(variable.c_str()); env != nullptr) return std::string(env);
  return std::string();
}

std::optional<server::ServeOptions> parse(std::span<const std::string_view> args) {
  server::ServeOptions o;
  MatchFlags match;
  TokenSource home_token;
  TokenSource away_token;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const FlagArgument argument = split_flag(args[i]);
    const std::string_view flag = argument.flag;
    if (const MatchFlagResult read = read_match_flag(kName, argument, args, i, match);
        read != MatchFlagResult::NotMatchFlag) {
      if (read == MatchFlagResult::Bad) return std::nullopt;
      continue;
    }
    const bool known = flag == "--port" || flag == "--bind" || flag == "--speed" ||
                       flag == "--rate" || flag == "--log-dir" || flag == "--web-root" ||
                       flag == "--home-token" || flag == "--away-token" ||
                       flag == "--home-token-file" || flag == "--away-token-file" ||
                       flag == "--max-viewers" || flag == "--max-per-address" ||
                       flag == "--allow-origin" || flag == "--tls-cert" || flag == "--tls-key";
    if (!known) {
      unknown_argument(kName, flag);
      return std::nullopt;
    }
    const std::optional<std::string_view> value = flag_value(kName, argument, args, i);
    if (!value) return std::nullopt;
    const std::string text(*value);
    const auto bad = [&](const char* what) {
      bad_value(kName, flag, what, text);
      return std::nullopt;
    };
    if (flag == "--port") {
      const auto port = parse_whole<unsigned>(text);
      if (!port || *port > 65535) return bad("a port number 0..65535");
      o.port = static_cast<std::uint16_t>(*port);
    } else if (flag == "--bind") {
      if (text.empty()) return bad("an IP address");
      o.bind = text;
    } else if (flag == "--speed") {
      const auto x = parse_number(text);
      if (!x || *x <= 0 || *x > server::kMaxSpeed) {
        return bad(
            ("a factor > 0 and <= " + std::to_string(static_cast<int>(server::kMaxSpeed))).c_str());
      }
      o.speed = *x;
    } else if (flag == "--rate") {
      const auto hz = parse_number(text);
      if (!hz || *hz < server::kMinRate || *hz > server::kMaxRate) {
        return bad(("a rate of " + server::rate_bounds()).c_str());
      }
      o.rate = *hz;
    } else if (flag == "--log-dir") {
      if (text.empty()) return bad("a folder");
      o.log_dir = text;
    } else if (flag == "--web-root") {
      if (text.empty()) return bad("a folder");
      o.web_root = text;
    } else if (flag == "--home-token" || flag == "--away-token") {
      if (text.empty()) return bad("a token");
      (flag == "--home-token" ? home_token : away_token).value = text;
    } else if (flag == "--home-token-file" || flag == "--away-token-file") {
      if (text.empty()) return bad("a file");
      (flag == "--home-token-file" ? home_token : away_token).file = text;
    } else if (flag == "--max-viewers" || flag == "--max-per-address") {
      const auto n = parse_whole<std::size_t>(text);
      if (!n || *n > 1000000) return bad("a whole number 0..1000000");
      (flag == "--max-viewers" ? o.max_viewers : o.max_per_address) = *n;
    } else if (flag == "--allow-origin") {
      const bool web = text.starts_with("http://") || text.starts_with("https://");
      if (!web || text.size() <= 8) return bad("an origin such as https://lab.example:8443");
      o.allowed_origins.push_back(text);
    } else if (flag == "--tls-cert" || flag == "--tls-key") {
      if (text.empty()) return bad("a file");
      (flag == "--tls-cert" ? o.tls_cert : o.tls_key) = text;
    }
  }
  if (!resolve_default_playbooks(kName, match)) return std::nullopt;
  const char* web_root_env = std::getenv("HUDDLE_WEB_ROOT");
  if (o.web_root.empty() && (web_root_env == nullptr || *web_root_env == '\0')) {
    const std::optional<std::filesystem::path> data = data_dir();
    if (!data) {
      usage_error(kName, "cannot find the viewer's files (" + where_data_was_looked_for() +
                             "): give --web-root DIR, or reinstall huddle");
      return std::nullopt;
    }
    o.web_root = (*data / "web").string();
  }
  o.home = match.home;
  o.away = match.away;
  o.match = match.options;
  o.warnings = match.warnings;
  const std::optional<std::string> home = read_token("home", home_token);
  if (!home) return std::nullopt;
  const std::optional<std::string> away = read_token("away", away_token);
  if (!away) return std::nullopt;
  o.home_token = *home;
  o.away_token = *away;
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    usage_error(kName, "`--tls-cert` and `--tls-key` go together");
    return std::nullopt;
  }
  if (!o.home_token.empty() && o.home_token == o.away_token) {
    usage_error(kName, "`--home-token` and `--away-token` must differ");
    return std::nullopt;
  }
  return o;
}

}  // namespace

int run_serve(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    std::fputs(command_named(kName).usage.data(), stdout);
    return kExitOk;
  }
  const std::optional<server::ServeOptions> options = parse(args);
  if (!options) return kExitUsage;
  try {
    return server::serve(*options);
  } catch (const server::ServeError& e) {
    const std::string_view message = e.what();
    if (e.exit_code() == kExitInvalid) {  // a playbook's diagnostics, as `huddle check` prints them
      std::fprintf(stderr, "%s%s", e.what(), message.ends_with('\n') ? "" : "\n");
    } else if (e.usage()) {
      usage_error(kName, message);
    } else {
      std::fprintf(stderr, "huddle %s: %s\n", kName.data(), e.what());
    }
    return e.exit_code();
  }
}

}  // namespace huddle::cli
