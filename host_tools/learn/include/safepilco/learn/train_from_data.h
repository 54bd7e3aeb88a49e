// Training from logged plant data instead of a simulator (`safepilco train --from-log`): one
// offline iteration of the learning loop (trainer.h).
//
//   The logged transitions (raw coordinates, episode ids as in the CSV convention of
//   docs/environments-notes.md) take the place of the J random rollouts: with normalise_states
//   their states fix the planning coordinates exactly as the random rollouts' would.
//   Then the GP dynamics model is fitted, the policy optimised and, in safe-pilco mode, checked:
//   predicted risk >= epsilon blocks it, xi grows by the task's xi_increase (1.5) and the policy
//   is re-optimised, up to `max_attempts` times. Nothing runs on a system, so no attempt adds data.
//
// The result: `policy` is the last optimised policy, `policy_was_executed` is false,
// `predicted_risk` is its risk (certified for export when below epsilon), and `state.log` holds
// one IterationLog per attempt (verdict "accepted", "accepted_relaxed", "blocked", or "executed"
// in PILCO mode; no rollout, no evaluations). state.blocked_episodes counts blocked attempts.
#ifndef SAFEPILCO_LEARN_TRAIN_FROM_DATA_H_
#define SAFEPILCO_LEARN_TRAIN_FROM_DATA_H_

#include "safepilco/envs/dataset.h"
#include "safepilco/learn/task.h"
#include "safepilco/learn/trainer.h"

namespace safepilco::learn {

struct OfflineOptions {
  std::uint64_t seed = 0;
  Hooks hooks;           // on_checkpoint is not called: an offline run has nothing to resume
  int max_attempts = 8;  // optimisations while the safety check blocks (xi 1.5^7 xi0 at most)
};

// Throws std::invalid_argument for an inconsistent task (naming the field, as validate_task),
// an empty dataset, or a dataset whose dimensions differ from `state_dim` x `action_dim` (the
// task's plant), and for max_attempts < 1.
RunResult train_from_data(const TaskConfig& task, const envs::TransitionDataset& raw, Eigen::Index state_dim,
                          Eigen::Index action_dim, const OfflineOptions& options = {});

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_TRAIN_FROM_DATA_H_
