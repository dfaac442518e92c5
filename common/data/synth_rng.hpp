#pragma once
/// @file synth_rng.hpp
/// @brief Internal to the synthetic generator: seeded random streams that give the same
/// numbers with every standard library (std::mt19937_64 is fully specified by the standard;
/// the std:: distributions are not, so uniform and normal variates are computed here).

#include <cmath>
#include <cstdint>
#include <random>
#include <string>

namespace gaitcast::synth_detail {

/// SplitMix64 finalizer: turns structured seeds (small integers, xor-ed tags) into
/// well-spread 64-bit states.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// FNV-1a of a string (std::hash is not stable across implementations).
inline std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (unsigned char ch : text) h = (h ^ ch) * 0x100000001B3ull;
  return h;
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(splitmix64(seed)) {}
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Standard normal (Box–Muller; one variate per call keeps streams simple to reason about).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925286766559 * u2);
  }

 private:
  std::mt19937_64 engine_;
};

/// Independent streams of one (seed, subject): changing one config field (e.g. the noise)
/// leaves every other stream's numbers unchanged.
enum class Stream : std::uint64_t {
  Subject = 1, Walk, Timing, ShapeL, ShapeR, EventL, EventR, Noise, Dropout
};

inline Rng make_rng(std::uint64_t seed, const std::string& subject_id, Stream stream) {
  return Rng(splitmix64(seed) ^ fnv1a(subject_id) ^
             splitmix64(static_cast<std::uint64_t>(stream) * 0xD1B54A32D192ED03ull));
}

}  // namespace gaitcast::synth_detail
