// Blobs for the PIL tests, written with lib's encoder from deterministic pseudo-random
// parameters, and the host-side reference: the same Controller the firmware runs, compiled for
// the host.
#ifndef SAFEPILCO_TESTS_PIL_TEST_BLOBS_H_
#define SAFEPILCO_TESTS_PIL_TEST_BLOBS_H_

#include <cstdint>
#include <vector>

#include "pil_protocol.h"
#include "safepilco/safe_set.h"

namespace pil_test {

struct PolicySpec {
  std::uint8_t state_dim = 2;
  std::uint8_t action_dim = 1;
  std::uint16_t basis = 10;  // 0: linear
  std::uint32_t seed = 1;
  float amplitude = 1.0f;
  std::vector<float> input_mean;   // empty: 0
  std::vector<float> input_scale;  // empty: 1
  safepilco::SafeSet safe_set;
};

std::vector<std::uint8_t> make_blob(const PolicySpec& spec);

// The plant configuration the PIL driver sends for symmetric action bounds +-bound.
safepilco::pil::PlantConfig plant_config(std::uint8_t state_dim, std::uint8_t action_dim, float bound);

}  // namespace pil_test

#endif  // SAFEPILCO_TESTS_PIL_TEST_BLOBS_H_
