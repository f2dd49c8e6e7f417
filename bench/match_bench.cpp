// What a whole match costs over its physics (release preset):
//   cmake --preset release && cmake --build --preset release --target match_bench
//   build/release/bench/match_bench [--repeat N] [--seed N] [--half-seconds S]
// A full 2 x 10 minute legged match, headless: the default match of `huddle run`
// (cmpack_legged.play against clockwork_orange_2001.play), physics at every 10 ms tick and every
// one of the 8 agents perceiving, believing, coordinating and acting at each 30 Hz camera frame
// (sim/match/match.h), both radios, the referee, and the log
// formatted line by line into a sink that counts its bytes (a file or a socket would add their
// own I/O). Then, in the same run, two baselines of raw Box2D stepping the same bodies for the
// same number of physics steps as the match took, each a bare b2World built by the same code
// (sim/physics/raw_box2d_bench.h, so this file needs no Box2D):
//   - replayed: the match played once more, untimed, recording what it did to the bodies each
//     step (velocities, kicks, dribbling, teleports: sim/physics/physics_recording.h); the bare
//     world is put through exactly that, and the bench checks step by step that it reproduces
//     the match (body states and contacts);
//   - scripted: the robots under a fixed drive that keeps them roaming apart (bench_drive).
// and PhysicsWorld under the scripted drive. The match is timed twice: as `huddle run` plays it
// on two cores, the agents deciding on their own thread while physics steps (the target's
// figure, wall time; its CPU time too), and on one thread. Both must write the same log, and the
// bench checks they do. Each figure is the best of --repeat runs (default 3): the floor of what
// the machine does, not its noise.
// Target: the match within 1.5x of the replayed raw physics. The replay is the honest floor:
// in a match the robots cluster at the ball and push each other, and Box2D pays for every
// contact; the scripted drive has few, so its ratio also charges the match for physics that any
// simulation of that play must do. Both ratios are printed. The recorded run also prints the
// FNV-1a 64 of its log (byte for byte `huddle run --seed N --log FILE`'s when --half-seconds is
// not given): a speed-up meant to leave the simulation alone must leave it unchanged. For
// figures that a loaded machine does not blur, count instructions on a shorter match instead;
// with a dump after each match, the second file holds the timed match alone:
//   valgrind --tool=callgrind --dump-after='huddle::sim::match::Match::run()'
//       match_bench --repeat=1 --half-seconds=60   (one command line)
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "compiler/compile.h"
#include "compiler/diag/diagnostic.h"
#include "sim/match/match.h"
#include "sim/physics/physics_recording.h"
#include "sim/physics/raw_box2d_bench.h"

namespace huddle {
namespace {

using Clock = std::chrono::steady_clock;

std::shared_ptr<const ir::Playbook> compile_play(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(HUDDLE_SOURCE_DIR) / "plays" / name;
  diag::SourceManager sources;
  compiler::CompileOutput output = compiler::compile_file(sources, path.string()).output;
  if (!output.playbook) {
    std::fprintf(stderr, "match_bench: %s does not compile\n", path.c_str());
    std::exit(2);
  }
  return std::make_shared<const ir::Playbook>(std::move(*output.playbook));
}

// The recorded run's sink: counts like CountingLogSink and hashes the log (FNV-1a 64, as the
// golden tests do), so that a change meant to leave the simulation alone can be checked to have:
// the hash must not move. Only the untimed run pays for hashing.
class HashingLogSink final : public sim::match::LogSink {
 public:
  void write_line(std::string_view line) override {
    for (const char c : line) add(static_cast<unsigned char>(c));
    add('\n');
  }
  std::uint64_t hash() const { return hash_; }

 private:
  void add(unsigned char c) {
    hash_ ^= c;
    hash_ *= 1099511628211ULL;
  }
  std::uint64_t hash_ = 14695981039346656037ULL;
};

struct MatchRun {
  double seconds = 0;      // wall clock
  double cpu_seconds = 0;  // the process's CPU time, every thread's
  std::int64_t ticks = 0;
  std::int64_t physics_steps = 0;
  std::uint64_t log_bytes = 0;
  std::uint64_t log_lines = 0;
  std::array<int, 2> score = {0, 0};
};

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

MatchRun play(const sim::match::MatchConfig& config,
              sim::physics::PhysicsRecording* recording = nullptr,
              HashingLogSink* hashing = nullptr) {
  sim::match::CountingLogSink counting;
  sim::match::LogSink& sink =
      hashing != nullptr ? static_cast<sim::match::LogSink&>(*hashing) : counting;
  const double cpu_start = process_cpu_seconds();
  const auto start = Clock::now();
  std::optional<sim::physics::PhysicsRecorder> recorder;
  if (recording != nullptr) recorder.emplace(*recording, *sim::match::match_profile(config));
  sim::match::Match match(config, &sink, recorder ? &*recorder : nullptr);
  match.run();
  const auto stop = Clock::now();
  MatchRun run;
  run.seconds = std::chrono::duration<double>(stop - start).count();
  run.cpu_seconds = process_cpu_seconds() - cpu_start;
  run.ticks = match.ticks();
  run.physics_steps = match.physics_steps();
  run.log_bytes = counting.bytes();
  run.log_lines = counting.lines();
  run.score = match.game_state().score;
  return run;
}

bool parse_flag(std::string_view arg, std::string_view name, double& value) {
  if (!arg.starts_with(name) || arg.size() <= name.size() || arg[name.size()] != '=') return false;
  const std::string text(arg.substr(name.size() + 1));
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !(value > 0)) {
    std::fprintf(stderr, "match_bench: %.*s needs a positive number\n",
                 static_cast<int>(name.size()), name.data());
    std::exit(2);
  }
  return true;
}

}  // namespace
}  // namespace huddle

int main(int argc, char** argv) {
  using namespace huddle;
  double repeat = 3;
  double seed = 1;
  double half_seconds = 0;  // 0: the profile's (legged: 600 s), as `huddle run` plays it
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (!parse_flag(arg, "--repeat", repeat) && !parse_flag(arg, "--seed", seed) &&
        !parse_flag(arg, "--half-seconds", half_seconds)) {
      std::fprintf(stderr, "usage: match_bench [--repeat=N] [--seed=N] [--half-seconds=S]\n");
      return 2;
    }
  }

  sim::match::MatchConfig config = sim::match::default_match_config("legged");
  config.teams[0].playbook = compile_play("cmpack_legged.play");
  config.teams[1].playbook = compile_play("clockwork_orange_2001.play");
  config.seed = static_cast<std::uint64_t>(seed);
  // Left unset by default, so that the log (and its hash) is byte for byte that of
  // `huddle run --seed N --log FILE`.
  if (half_seconds > 0) config.half_seconds = half_seconds;
  const sim::physics::Profile profile = *sim::match::match_profile(config);

  // The recorded match, untimed: recording costs a little, and the timed runs record nothing.
  // On one thread; then once more with the agents' thread, to check it plays the same match.
  sim::physics::PhysicsRecording recording;
  HashingLogSink hashing;
  const MatchRun recorded = play(config, &recording, &hashing);
  sim::match::MatchConfig threaded = config;
  threaded.agents_thread = true;
  HashingLogSink threaded_hashing;
  play(threaded, nullptr, &threaded_hashing);
  const bool same_match = threaded_hashing.hash() == hashing.hash();

  // Timed: the match as `huddle run` plays it on two cores (the agents' thread), and on one.
  MatchRun best;
  MatchRun best_single;
  // The replay between them: on a shared machine the speed drifts by tens of percent within a
  // minute, and interleaving exposes the match and its baseline to the same drift.
  double replayed = 0;
  for (int r = 0; r < static_cast<int>(repeat); ++r) {
    const MatchRun run = play(threaded);
    if (r == 0 || run.seconds < best.seconds) best = run;
    replayed = std::max(replayed, sim::physics::replayed_box2d_steps_per_second(recording));
    const MatchRun single = play(config);
    if (r == 0 || single.seconds < best_single.seconds) best_single = single;
  }
  if (recorded.physics_steps != best.physics_steps || recording.steps != best.physics_steps) {
    std::fprintf(stderr, "match_bench: the recorded match took %lld steps, the timed one %lld\n",
                 static_cast<long long>(recording.steps),
                 static_cast<long long>(best.physics_steps));
    return 1;
  }
  // After the timed runs, so that a callgrind dump after each Match::run holds one match alone.
  const sim::physics::ReplayComparison replay_check = sim::physics::compare_replay(recording);
  // The same bodies for the same number of steps; best of the same number of runs.
  const auto steps = static_cast<int>(best.physics_steps);
  double raw = 0;
  double layered = 0;
  for (int r = 0; r < static_cast<int>(repeat); ++r) {
    raw =
        std::max(raw, sim::physics::raw_box2d_steps_per_second(profile, profile.team_size, steps));
    layered = std::max(
        layered, sim::physics::physics_world_steps_per_second(profile, profile.team_size, steps));
  }
  const double replayed_seconds = steps / replayed;
  const double raw_seconds = steps / raw;
  const double layered_seconds = steps / layered;
  const double scripted_contacts = static_cast<double>(sim::physics::raw_box2d_touching_contacts(
                                       profile, profile.team_size, steps)) /
                                   steps;

  std::printf("match: %s vs %s, legged, %d a side, 2 x %g s, seed %llu; best of %d\n",
              config.teams[0].playbook->source.c_str(), config.teams[1].playbook->source.c_str(),
              profile.team_size, profile.half_seconds, static_cast<unsigned long long>(config.seed),
              static_cast<int>(repeat));
  std::printf("  %lld ticks (%lld with physics), score %d-%d, log %.1f MB in %llu lines\n",
              static_cast<long long>(best.ticks), static_cast<long long>(best.physics_steps),
              best.score[0], best.score[1], static_cast<double>(best.log_bytes) / 1e6,
              static_cast<unsigned long long>(best.log_lines));
  std::printf(
      "  log hash %016llx (the same simulation gives the same hash); with the agents' "
      "thread: %016llx, %s\n",
      static_cast<unsigned long long>(hashing.hash()),
      static_cast<unsigned long long>(threaded_hashing.hash()),
      same_match ? "the same match" : "A DIFFERENT MATCH");
  std::printf(
      "  recording %.1f MB; replay reproduces %lld of %lld steps (first mismatch %lld); "
      "touching contacts a step: match %.2f, replay %.2f, scripted %.2f\n",
      static_cast<double>(recording.bytes()) / 1e6,
      static_cast<long long>(replay_check.steps - replay_check.mismatched_steps),
      static_cast<long long>(replay_check.steps),
      static_cast<long long>(replay_check.first_mismatch),
      static_cast<double>(replay_check.recorded_contacts) / steps,
      static_cast<double>(replay_check.replayed_contacts) / steps, scripted_contacts);
  std::printf(
      "match (agents, radios, referee, log)  %8.3f s  %7.2f us/tick  (agents' thread; "
      "CPU %.3f s)\n",
      best.seconds, 1e6 * best.seconds / static_cast<double>(best.ticks), best.cpu_seconds);
  std::printf("the same match on one thread           %8.3f s  %7.2f us/tick\n",
              best_single.seconds, 1e6 * best_single.seconds / static_cast<double>(best.ticks));
  std::printf("raw Box2D replaying the match          %8.3f s  %7.2f us/step\n", replayed_seconds,
              1e6 / replayed);
  std::printf("raw Box2D, scripted drive              %8.3f s  %7.2f us/step\n", raw_seconds,
              1e6 / raw);
  std::printf("PhysicsWorld, scripted drive           %8.3f s  %7.2f us/step\n", layered_seconds,
              1e6 / layered);
  std::printf("ratio match / replayed raw Box2D       %8.2f x  (target <= 1.5 x)\n",
              best.seconds / replayed_seconds);
  std::printf("ratio match / scripted raw Box2D       %8.2f x\n", best.seconds / raw_seconds);
  std::printf("ratio one thread / replayed raw Box2D  %8.2f x  (CPU: %.2f x)\n",
              best_single.seconds / replayed_seconds, best.cpu_seconds / replayed_seconds);
  return replay_check.mismatched_steps == 0 && same_match ? 0 : 1;
}
