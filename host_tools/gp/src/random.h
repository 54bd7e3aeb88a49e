// Seeded random numbers with a fixed algorithm (std::mt19937_64 plus our own uniform and normal
// transforms, so the streams do not depend on the standard library's distributions).
#ifndef SAFEPILCO_GP_SRC_RANDOM_H_
#define SAFEPILCO_GP_SRC_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

namespace safepilco::gp::detail {

// An independent stream for (seed, stream, substream), mixed by splitmix64.
inline std::mt19937_64 make_rng(std::uint64_t seed, std::uint64_t stream, std::uint64_t substream) {
  std::uint64_t z = seed ^ (stream * 0x9E3779B97F4A7C15ULL) ^ (substream * 0xC2B2AE3D27D4EB4FULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return std::mt19937_64(z ^ (z >> 31));
}

// Uniform on [0, 1) with 53 random bits.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Standard normal by Box-Muller (one value per call).
inline double standard_normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586476925286766559 * u2);
}

}  // namespace safepilco::gp::detail

#endif  // SAFEPILCO_GP_SRC_RANDOM_H_
