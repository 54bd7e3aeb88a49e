// A valid blob of a benchmark size, from deterministic pseudo-random parameters (the same bytes
// on every board): used by the benchmark and as the PIL demo firmware's built-in blob.
#ifndef SAFEPILCO_PORTS_BENCH_BLOB_H_
#define SAFEPILCO_PORTS_BENCH_BLOB_H_

#include <cstddef>
#include <cstdint>

#include "bench_sizes.h"

namespace safepilco::bench {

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

// Encodes the blob into out[0 .. capacity); returns its size, 0 if the encoder refused it.
std::size_t make_bench_blob(const BenchSize& size, std::uint8_t* out, std::size_t capacity);

}  // namespace safepilco::bench

#endif  // SAFEPILCO_PORTS_BENCH_BLOB_H_
