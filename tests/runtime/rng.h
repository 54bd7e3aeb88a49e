// Deterministic pseudo-random numbers for the tests (same sequence on every target).
#ifndef SAFEPILCO_TESTS_RUNTIME_RNG_H_
#define SAFEPILCO_TESTS_RUNTIME_RNG_H_

#include <cmath>
#include <cstdint>

class Rng {
 public:
  explicit Rng(std::uint32_t seed) : state_(seed != 0 ? seed : 1u) {}
  std::uint32_t next() {  // xorshift32
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * (next() >> 8) * (1.0 / 16777216.0); }
  // Standard normal (Box-Muller).
  double normal() {
    const double u1 = uniform(1e-12, 1.0);
    const double u2 = uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint32_t state_;
};

#endif  // SAFEPILCO_TESTS_RUNTIME_RNG_H_
