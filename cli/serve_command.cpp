// huddle serve [--home FILE] [--away FILE] [--port N] [--bind ADDR] [--speed X] [--seed N]
//              [--profile legged|midsize] [--latency S] [--jitter S] [--loss F] [--rate HZ]
//              [--half-seconds S] [--halftime-seconds S] [--log-dir DIR] [--web-root DIR]
//              [--home-token T] [--away-token T]
// Parses the flags and runs the server library (server/serve.h), which owns everything else:
// this file never sees Beast.
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "cli/command.h"
#include "cli/flags.h"
#include "server/serve.h"

namespace huddle::cli {

namespace {

constexpr std::string_view kName = "serve";

std::optional<server::ServeOptions> parse(std::span<const std::string_view> args) {
  server::ServeOptions o;
  MatchFlags match;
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
                       flag == "--home-token" || flag == "--away-token";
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
      if (!x || *x <= 0 || *x > 1000) return bad("a factor > 0 and <= 1000");
      o.speed = *x;
    } else if (flag == "--rate") {
      const auto hz = parse_number(text);
      if (!hz || *hz < 1 || *hz > 60) return bad("a rate of 1 to 60 Hz");
      o.rate = *hz;
    } else if (flag == "--log-dir") {
      if (text.empty()) return bad("a folder");
      o.log_dir = text;
    } else if (flag == "--web-root") {
      if (text.empty()) return bad("a folder");
      o.web_root = text;
    } else if (flag == "--home-token" || flag == "--away-token") {
      if (text.size() < 8) return bad("a token of at least 8 characters");
      (flag == "--home-token" ? o.home_token : o.away_token) = text;
    }
  }
  o.home = match.home;
  o.away = match.away;
  o.profile = match.profile;
  o.seed = match.seed;
  o.half_seconds = match.half_seconds;
  o.halftime_seconds = match.halftime_seconds;
  o.latency = match.latency;
  o.jitter = match.jitter;
  o.loss = match.loss;
  if (!o.home_token.empty() && o.home_token == o.away_token) {
    usage_error(kName, "`--home-token` and `--away-token` must differ");
    return std::nullopt;
  }
  return o;
}

}  // namespace

int run_serve(std::span<const std::string_view> args) {
  if (wants_help(args)) {
    for (const Command& command : commands()) {
      if (command.name == kName) std::fwrite(command.usage.data(), 1, command.usage.size(), stdout);
    }
    return kExitOk;
  }
  const std::optional<server::ServeOptions> options = parse(args);
  if (!options) return kExitUsage;
  return server::serve(*options);
}

}  // namespace huddle::cli
