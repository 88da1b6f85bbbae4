// Seeded random streams, one per purpose.
//
// Every random draw in the project comes from a RandomStream obtained here, so
// that a run is a pure function of (config, seed). Streams for different
// purposes are independent: adding draws to one (say, more channel packets)
// never shifts another (say, the plant disturbance).
//
// Bit-for-bit reproducibility holds for the same binary and standard library;
// std::normal_distribution's algorithm is implementation-defined.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace ugv {

/// SplitMix64 finaliser: a bijective mix used to derive stream seeds.
inline std::uint64_t mixSeed(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// FNV-1a of the purpose name; stable across platforms and builds.
inline std::uint64_t hashPurpose(std::string_view purpose) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : purpose) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

/// A random stream for one purpose. Copyable: a copy continues the same
/// sequence independently of the original.
class RandomStream {
 public:
  /// `purpose` names the stream, e.g. "plant.disturbance" or "channel.s2c.delay".
  RandomStream(std::uint64_t run_seed, std::string_view purpose)
      : engine_(mixSeed(run_seed ^ mixSeed(hashPurpose(purpose)))) {}

  /// N(0, stddev^2). stddev == 0 returns exactly 0 and still consumes a draw,
  /// so turning a noise off does not shift the rest of the stream.
  double gaussian(double stddev) {
    const double z = normal_(engine_);
    return stddev * z;
  }

  /// Uniform on [0, 1).
  double uniform() { return uniform_(engine_); }

  /// Uniform integer on {lo, ..., hi}.
  std::int64_t uniformInt(std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(engine_);
  }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace ugv
