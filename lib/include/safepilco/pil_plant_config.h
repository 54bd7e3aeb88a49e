// The controller configuration a PlantConfig (kConfigure, safepilco/pil_protocol.h) stands for:
// the firmware installs it, the host reference evaluation of the same blob uses it.
#ifndef SAFEPILCO_PIL_PLANT_CONFIG_H_
#define SAFEPILCO_PIL_PLANT_CONFIG_H_

#include "safepilco/controller.h"
#include "safepilco/pil_protocol.h"

namespace safepilco::pil {

// Dims, hardware bounds, fallback and predictive gate mode as given; no safe-set envelope of the
// firmware's own (the blob's safe set applies). With the predictive gate on, the caller adds the
// models' storage and the gate's step (ControllerConfig::gate_models, predictive_step). Check the
// result with safepilco::validate().
ControllerConfig controller_config(const PlantConfig& plant);

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_PLANT_CONFIG_H_
