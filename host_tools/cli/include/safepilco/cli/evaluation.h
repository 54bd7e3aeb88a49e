// Host evaluation of a blob: the device runtime (lib/ Controller: loader, float32 policy, safety
// gate) in closed loop with the task's simulator. `safepilco eval` reports it, `safepilco pil`
// compares the emulated board against it step by step.
#ifndef SAFEPILCO_CLI_EVALUATION_H_
#define SAFEPILCO_CLI_EVALUATION_H_

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "safepilco/cli/blob_file.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/controller.h"
#include "safepilco/envs/env.h"

namespace safepilco::cli {

// Which safety gate the runtime runs (docs/runtime.md): the plain gate, or the predictive gate
// on the blob's dynamics model (a 2.1 blob) falling back or shrinking the action.
enum class EvalGate { kPlain, kPredictive, kPredictiveShrink };
// The runtime's mode for it (the host evaluation's and the PIL firmware's).
PredictiveGate predictive_mode(EvalGate gate);

struct EvalOptions {
  EvalGate gate = EvalGate::kPlain;
  std::vector<double> fallback_action;  // the firmware fallback's constant action (empty: zero)
  int episodes = 1;
  int steps = 100;         // control decisions per episode (each applied for SUBS env steps)
  std::uint64_t seed = 0;  // episode e resets the plant with seed + e (as the PIL driver does)
};

struct EvalStep {
  std::vector<float> state;   // what the runtime received
  std::vector<float> action;  // what it answered
  bool intervened = false;    // the gate ran the fallback or bounded the policy's action
  float predicted_risk = std::numeric_limits<float>::quiet_NaN();  // the predictive gate's, NaN: not judged
};

struct EvalEpisode {
  double episode_return = 0.0;
  int steps = 0;
  int violations = 0;  // observed states outside the task's safe set: the reset's and every env
                       // step's, also between decisions when SUBS > 1 (as the trainer counts)
  int interventions = 0;
  bool terminated = false;
  std::vector<EvalStep> trace;
};

struct EvalReport {
  std::vector<EvalEpisode> episodes;
  double mean_return = 0.0;
  double std_return = 0.0;
  int steps = 0;
  int violations = 0;
  int violating_episodes = 0;
  int interventions = 0;
  int predictive_checks = 0;  // predictive gate: judged steps, fallbacks, shrunk actions
  int predicted_unsafe = 0;
  int shrunk = 0;
};

// The task's plant: make_env(env, params), checked against the task file's dimensions. Unknown
// environment names or parameters, or other dimensions, throw CliError(kInvalidTask). Evaluation
// applies the task's action repeat (SUBS) itself, so that it sees every sub-step's state.
std::unique_ptr<envs::Env> make_plant(const TaskFile& task);

// Episodes, length and seed from the task's [evaluation] table (runs, length; the rollout length
// when unset).
EvalOptions default_eval_options(const TaskFile& task);

// Throws CliError(kMismatch) when the blob's state or action dimension differs from the plant's.
void check_blob_fits(const BlobFile& blob, const envs::Env& plant, const TaskFile& task);

// `plant`: make_plant()'s, without the action repeat. A predictive gate on a blob without a model
// section throws CliError(kUsage).
EvalReport evaluate_blob(const BlobFile& blob, const TaskFile& task, envs::Env& plant, const EvalOptions& options);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_EVALUATION_H_
