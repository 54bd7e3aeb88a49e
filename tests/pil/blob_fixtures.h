// Blobs and plant configurations for the PIL tests.
#ifndef SAFEPILCO_TESTS_PIL_BLOB_FIXTURES_H_
#define SAFEPILCO_TESTS_PIL_BLOB_FIXTURES_H_

#include <cstdint>
#include <vector>

#include "safepilco/pil_protocol.h"
#include "synthetic_blob.h"

namespace pil_test {

// make_synthetic_blob into a vector; throws when the encoder refuses the spec.
std::vector<std::uint8_t> make_blob(const safepilco::SyntheticPolicy& spec);

// The plant configuration the PIL driver sends for symmetric action bounds +-bound.
safepilco::pil::PlantConfig plant_config(std::uint8_t state_dim, std::uint8_t action_dim, float bound);

}  // namespace pil_test

#endif  // SAFEPILCO_TESTS_PIL_BLOB_FIXTURES_H_
