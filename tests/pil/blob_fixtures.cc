#include "blob_fixtures.h"

#include <stdexcept>
#include <string>

#include "safepilco/blob_layout.h"

namespace pil_test {

std::vector<std::uint8_t> make_blob(const safepilco::SyntheticPolicy& spec) {
  std::vector<std::uint8_t> blob(8192);
  blob.resize(safepilco::make_synthetic_blob(spec, blob.data(), blob.size()));
  if (blob.empty()) throw std::runtime_error(std::string("the encoder refused the test blob ") + spec.task);
  return blob;
}

safepilco::pil::PlantConfig plant_config(std::uint8_t state_dim, std::uint8_t action_dim, float bound) {
  safepilco::pil::PlantConfig plant;
  plant.state_dim = state_dim;
  plant.action_dim = action_dim;
  for (std::size_t a = 0; a < action_dim; ++a) {
    plant.action_lo[a] = -bound;
    plant.action_hi[a] = bound;
  }
  return plant;
}

}  // namespace pil_test
