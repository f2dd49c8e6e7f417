// Seeded randomness for the simulator. Deterministic by construction: our own generator and our
// own distributions, because std::normal_distribution and friends differ between standard
// library versions and the same seed must give the same match everywhere. Each purpose (camera
// noise of robot 3, network jitter, referee decisions…) gets its own stream, derived from the
// match seed and a purpose tag, so adding a draw in one place never shifts another.
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

namespace huddle::sim {

// SplitMix64: tiny, fast, statistically good enough for simulation noise, and fully specified.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  // A stream for one purpose: the same (seed, purpose, index) always gives the same stream.
  static Random stream(std::uint64_t seed, std::string_view purpose, std::uint64_t index = 0) {
    std::uint64_t h = 1469598103934665603ULL;  // FNV-1a over the purpose tag
    for (char c : purpose) {
      h ^= static_cast<unsigned char>(c);
      h *= 1099511628211ULL;
    }
    return Random(mix(seed ^ mix(h + index)));
  }

  std::uint64_t next_u64() {
    state_ += 0x9E3779B97F4A7C15ULL;
    return mix(state_);
  }

  // Uniform in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  // Uniform integer in [0, n); n > 0.
  std::uint64_t below(std::uint64_t n) { return next_u64() % n; }

  bool chance(double probability) { return uniform() < probability; }

  // Normal(mean, stddev) by the Box–Muller transform, one value per call (the second is
  // dropped so that the stream position never depends on an earlier call's parity).
  double normal(double mean = 0, double stddev = 1) {
    double u1 = uniform();
    const double u2 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double radius = std::sqrt(-2.0 * std::log(u1));
    return mean + stddev * radius * std::cos(6.283185307179586 * u2);
  }
  // Two independent standard normals by Marsaglia's polar method: both of a draw's values, and
  // no trigonometry (the camera needs its noise in pairs, for every object it sees). A point
  // uniform in the unit disc, with rejection: about 1.27 pairs of uniforms per call.
  struct NormalPair {
    double first;
    double second;
  };
  NormalPair normal_pair() {
    for (;;) {
      const double u = 2.0 * uniform() - 1.0;
      const double v = 2.0 * uniform() - 1.0;
      const double s = u * u + v * v;
      if (s >= 1.0 || s < 1e-300) continue;
      const double factor = std::sqrt(-2.0 * std::log(s) / s);
      return {u * factor, v * factor};
    }
  }

 private:
  static std::uint64_t mix(std::uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  std::uint64_t state_;
};

}  // namespace huddle::sim
