/// @file random.hpp
/// An explicit, seedable random stream. No hidden global RNG anywhere in the library: every
/// algorithm that draws random numbers takes an Rng, so a seed fixes the answer.
#pragma once

#include <cstdint>
#include <random>

namespace continuum {

/// 64-bit Mersenne Twister with portable uniform draws (the standard distributions are
/// implementation-defined; these are not). Not thread-safe: one Rng per thread.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  /// Uniform double in [0, 1), 53 random bits.
  double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform double in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform01(); }
  /// Uniform integer in [0, n), n > 0 (tiny modulo bias is irrelevant for n << 2^64).
  std::uint64_t below(std::uint64_t n) { return engine_() % n; }
  /// Raw 64 random bits, e.g. to seed a child stream.
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

/// Seed of the k-th child stream of a parent seed (SplitMix64 mixing), so that work item k
/// gets the same random numbers whatever thread runs it.
inline std::uint64_t childSeed(std::uint64_t seed, std::uint64_t k) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (k + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace continuum
