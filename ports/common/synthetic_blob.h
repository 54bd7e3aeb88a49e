// Valid blobs of any size from deterministic pseudo-random parameters (the same bytes on every
// board and on the host), written by lib's encoder: the benchmarks, the PIL demo firmware's
// built-in blob and the PIL tests use them.
#ifndef SAFEPILCO_PORTS_SYNTHETIC_BLOB_H_
#define SAFEPILCO_PORTS_SYNTHETIC_BLOB_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/safe_set.h"

namespace safepilco {

// A 32-bit linear congruential generator: uniform floats in [lo, hi).
struct Lcg {
  std::uint32_t seed = 12345u;
  float next(float lo, float hi) {
    seed = seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * static_cast<float>(seed >> 8) * (1.0f / 16777216.0f);
  }
  void fill(float* values, std::size_t count, float lo, float hi) {
    for (std::size_t i = 0; i < count; ++i) values[i] = next(lo, hi);
  }
};

// The first five fields in this order, so that a table of sizes can list them (ports/bench).
struct SyntheticPolicy {
  const char* task = "synthetic";  // metadata task name
  std::uint8_t state_dim = 2;
  std::uint8_t action_dim = 1;
  std::uint16_t basis = 10;  // 0: linear policy
  SafeSet safe_set{};        // none: every state safe
  std::uint32_t seed = 12345u;
  const float* input_mean = nullptr;   // [D]; null: random in [-0.1, 0.1]
  const float* input_scale = nullptr;  // [D]; null: random in [0.5, 2]
  float amplitude = 0.0f;              // squash bound e of every output; <= 0: random in [1, 2]
  // > 0: a v2 blob with a random dynamics model of this many inducing points (inputs and
  // lengthscales of a normalised model, a small change x_{t+1} - x_t, a diagonally dominant iK).
  std::uint16_t model_points = 0;
};

// Encodes the blob into out[0 .. capacity); returns its size, 0 if the encoder refused it.
// Weights and centres are uniform in [-1, 1], lengthscales in [0.5, 2], biases in [-0.5, 0.5].
std::size_t make_synthetic_blob(const SyntheticPolicy& spec, std::uint8_t* out, std::size_t capacity);

}  // namespace safepilco

#endif  // SAFEPILCO_PORTS_SYNTHETIC_BLOB_H_
