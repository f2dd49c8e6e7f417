// huddle serve [--home FILE] [--away FILE] [--port N] [--bind ADDR] [--speed X] [--seed N]
//              [--profile legged|midsize] [--latency S] [--jitter S] [--loss F] [--rate HZ]
//              [--half-seconds S] [--halftime-seconds S] [--log-dir DIR] [--web-root DIR]
//              [--home-token T] [--away-token T]
// Parses the flags and runs the server library (server/serve.h), which owns everything else:
// this file never sees Beast.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "cli/command.h"
#include "cli/flags.h"
#include "server/serve.h"
#include "sim/physics/profile.h"

namespace huddle::cli {

namespace {

constexpr std::string_view kName = "serve";

std::optional<server::ServeOptions> parse(std::span<const std::string_view> args) {
  server::ServeOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const FlagArgument argument = split_flag(args[i]);
    const std::string_view flag = argument.flag;
    const bool known = flag == "--home" || flag == "--away" || flag == "--port" ||
                       flag == "--bind" || flag == "--speed" || flag == "--seed" ||
                       flag == "--profile" || flag == "--latency" || flag == "--jitter" ||
                       flag == "--loss" || flag == "--rate" || flag == "--half-seconds" ||
                       flag == "--halftime-seconds" || flag == "--log-dir" ||
                       flag == "--web-root" || flag == "--home-token" || flag == "--away-token";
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
    if (flag == "--home") {
      o.home = text;
    } else if (flag == "--away") {
      o.away = text;
    } else if (flag == "--port") {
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
    } else if (flag == "--seed") {
      const auto seed = parse_whole<std::uint64_t>(text);
      if (!seed) return bad("a whole number >= 0");
      o.seed = *seed;
    } else if (flag == "--profile") {
      if (sim::physics::find_profile(text) == nullptr) return bad("legged or midsize");
      o.profile = text;
    } else if (flag == "--latency" || flag == "--jitter") {
      const auto s = parse_number(text);
      if (!s || *s < 0) return bad("a number of seconds >= 0");
      (flag == "--latency" ? o.latency : o.jitter) = *s;
    } else if (flag == "--loss") {
      const auto f = parse_number(text);
      if (!f || *f < 0 || *f > 1) return bad("a fraction from 0 to 1");
      o.loss = *f;
    } else if (flag == "--rate") {
      const auto hz = parse_number(text);
      if (!hz || *hz < 1 || *hz > 60) return bad("a rate of 1 to 60 Hz");
      o.rate = *hz;
    } else if (flag == "--half-seconds") {
      const auto s = parse_number(text);
      if (!s || *s <= 0) return bad("a number of seconds > 0");
      o.half_seconds = *s;
    } else if (flag == "--halftime-seconds") {
      const auto s = parse_number(text);
      if (!s || *s < 0) return bad("a number of seconds >= 0");
      o.halftime_seconds = *s;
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
