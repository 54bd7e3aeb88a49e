// The predictive safety gate's arithmetic (docs/runtime.md, "Predictive gate"): the one-step
// prediction of a blob v2's dynamics model and the probability that the predicted next state is
// outside the safe set. Float32, fixed capacity, no heap; the Controller calls both every step
// when the active blob has a model and the firmware enabled the gate.
#ifndef SAFEPILCO_PREDICTIVE_GATE_H_
#define SAFEPILCO_PREDICTIVE_GATE_H_

#include <cstddef>

#include "safepilco/controller.h"
#include "safepilco/gate_model.h"
#include "safepilco/safe_set.h"

namespace safepilco {

// N(mean[a], variance[a]) of x_{t+1,a} for a = 0 .. D-1, from the state x[0 .. D) and the action
// u[0 .. U) (the formulas of docs/blob-format.md, "Model section"): variance >= the model's noise
// (> 0). The model must be present (a loaded v2 section).
void predict_next_state(const GateModel& model, const float* x, const float* u, float* mean, float* variance);

// P(x outside `set`) for x with independent coordinates x_d ~ N(mean[d], variance[d]) (variance
// > 0), with the clause/literal semantics of safe_set.h: 1 - P(every clause has a literal that
// holds), by inclusion-exclusion over the clauses (as the trainer's risk), each term a product
// over the dimensions of the Gaussian mass of the intersection of the failing literals' sets. An
// empty set (no clauses) gives 0. The result is clamped to [0, 1]; accuracy: docs/runtime.md.
float probability_outside(const SafeSet& set, const float* mean, const float* variance, std::size_t state_dim);

// probability_outside of predict_next_state. D is the model's output dim.
float predicted_risk(const GateModel& model, const SafeSet& set, const float* state, const float* action);

// The predictive gate's part of a step, for ControllerConfig::predictive_step: when the action
// (already limited and clamped to [lo, hi]) has a predicted risk above the blob's threshold, the
// fallback's action (clamped) replaces it, or with PredictiveGate::kShrink first the action
// halved toward it up to max_halvings times until acceptable; counts each case in the
// controller's gate counters.
StepStatus predictive_gate_step(Controller& controller, StepStatus status, const LoadedBlob& blob,
                                const GateModel& model, const float* lo, const float* hi, const float* state,
                                float* action);

}  // namespace safepilco

#endif  // SAFEPILCO_PREDICTIVE_GATE_H_
