#pragma once
// A small, fully specified PRNG (xoshiro256**, seeded through splitmix64).
// Written out rather than taken from <random> because the standard
// distributions are implementation-defined: results must be bit-identical for
// a seed on any standard library, and plugins on either side of the .so
// boundary must draw the same numbers.
#include <array>
#include <cstdint>

namespace qplan {

/// splitmix64 step: also the mixing function for deriving child seeds.
constexpr std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Derives an independent seed for a named sub-stream (policy init, replay
/// sampling, exploration...) from a run seed.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

/// Not thread safe; give each thread its own instance.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) { reseed(seed); }
  void reseed(std::uint64_t seed);

  std::uint64_t nextU64();
  /// Uniform in [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(nextU64() >> 11) * 0x1.0p-53; }
  /// Uniform integer in [0, n); n must be > 0. Unbiased (Lemire's method).
  std::uint64_t uniformIndex(std::uint64_t n);
  /// Uniform integer in [lo, hi], inclusive.
  int uniformInt(int lo, int hi) {
    return lo + static_cast<int>(uniformIndex(static_cast<std::uint64_t>(hi - lo) + 1));
  }
  /// Standard normal (Box-Muller, no cached second value, so state is simple).
  double normal();
  bool bernoulli(double p) { return uniform01() < p; }

  /// The complete generator state, for checkpoints: an Rng given this state
  /// by setState() draws the same numbers from then on.
  using State = std::array<std::uint64_t, 4>;
  State state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  /// Throws std::invalid_argument on the all-zero state (xoshiro's only
  /// invalid one; reseed() never produces it).
  void setState(const State& state);

 private:
  std::uint64_t s_[4];
};

}  // namespace qplan
