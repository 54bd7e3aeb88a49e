#include "safepilco/pil_plant_config.h"

namespace safepilco::pil {

ControllerConfig controller_config(const PlantConfig& plant) {
  ControllerConfig config;
  config.state_dim = plant.state_dim;
  config.action_dim = plant.action_dim;
  config.accept_forced_export = plant.accept_forced_export;
  config.predictive = static_cast<PredictiveGate>(plant.predictive);
  for (std::size_t a = 0; a < plant.action_dim; ++a) {
    config.action_lo[a] = plant.action_lo[a];
    config.action_hi[a] = plant.action_hi[a];
    config.fallback.offset[a] = plant.offset[a];
    for (std::size_t d = 0; d < plant.state_dim; ++d) {
      config.fallback.gain[a][d] = plant.gain[a * plant.state_dim + d];
    }
  }
  for (std::size_t d = 0; d < plant.state_dim; ++d) config.fallback.setpoint[d] = plant.setpoint[d];
  return config;
}

}  // namespace safepilco::pil
