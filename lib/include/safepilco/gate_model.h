// The predictive gate's dynamics model as the device holds it (blob v2 model section,
// blob_layout.h): a sparse GP with M inducing inputs shared by the E = D outputs, on the F = D + U
// inputs [x, u], predicting the state change x_{t+1} - x_t. Fixed capacity, float32, no heap.
//
// The storage is the firmware's (it may keep one per Controller slot, or none at all): a
// GateModel is about 4 (kMaxStateDim (kMaxGatePoints (kMaxGatePoints + 1) / 2 + ...)) bytes,
// 37 KB at the default capacity, so it is not part of every Controller.
#ifndef SAFEPILCO_GATE_MODEL_H_
#define SAFEPILCO_GATE_MODEL_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_layout.h"
#include "safepilco/config.h"

namespace safepilco {

struct GateModel {
  std::uint8_t input_dim = 0;     // F = D + U
  std::uint8_t output_dim = 0;    // E = D
  std::uint16_t point_count = 0;  // M, 0: no model
  float input_mean[kMaxGateInputs] = {};
  float input_scale[kMaxGateInputs] = {};
  float target_mean[kMaxStateDim] = {};
  float target_scale[kMaxStateDim] = {};
  float inducing[kMaxGatePoints * kMaxGateInputs] = {};    // M x F, row i at i * F
  float lengthscales[kMaxStateDim * kMaxGateInputs] = {};  // E x F, row a at a * F
  float signal_variance[kMaxStateDim] = {};
  float noise_variance[kMaxStateDim] = {};
  float beta[kMaxStateDim * kMaxGatePoints] = {};  // E x M, row a at a * M
  // E lower triangles (G_a, G_a G_a' = iK_a) packed by columns, M(M+1)/2 each, output a's at
  // a * model_packed_size(M) (not at a
  // capacity stride: the section's own layout, so that it is copied as it is).
  float variance_factor[kMaxStateDim * blob::model_packed_size(kMaxGatePoints)] = {};

  bool present() const { return point_count != 0; }
};

}  // namespace safepilco

#endif  // SAFEPILCO_GATE_MODEL_H_
