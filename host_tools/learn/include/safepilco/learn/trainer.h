// The PILCO / SafePILCO learning loop (paper §3, algorithm.md §3.11, environments.md §1.5, §9):
//
//   J random rollouts (exploration; with normalise_states their statistics fix the planning
//   coordinates x~ = (x - mean) / std);
//   then N iterations of
//     fit the GP dynamics model (only when there is new data),
//     optimise the policy (L-BFGS, restarts keep the best),
//     safety check (SafePILCO): predicted risk 1 - Q over the horizon against epsilon;
//       risk >= epsilon: the episode is blocked, nothing touches the system, xi *= 1.5;
//       risk <  epsilon: the policy runs, its data is added, and xi *= 0.75 if risk < epsilon / 4;
//     evaluation rollouts of the executed policy.
//
// Randomness is derived from (seed, stream, counter) (envs::derive_seed), never from a running engine:
// a run resumed from a checkpoint draws exactly what the uninterrupted run would have drawn.
#ifndef SAFEPILCO_LEARN_TRAINER_H_
#define SAFEPILCO_LEARN_TRAINER_H_

#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <memory>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/core/gp_posterior.h"
#include "safepilco/envs/dataset.h"
#include "safepilco/envs/env.h"
#include "safepilco/learn/controllers.h"
#include "safepilco/learn/safety_schedule.h"
#include "safepilco/learn/task.h"

namespace safepilco::learn {

// Quality of the GP dynamics model fitted in an iteration.
struct ModelFitLog {
  bool refitted = false;  // false: no new data, the previous model was kept
  int data_points = 0;
  std::vector<double> nlml;       // per output, at the optimum (fitting coordinates)
  std::vector<double> noise_std;  // per output, planning coordinates
  std::vector<double> signal_std;
  std::vector<double> jitter;  // extra diagonal the final factorisation needed
  int cholesky_failures = 0;
  // RMSE per output of the previous model's mean prediction on the newest rollout (held-out
  // data for that model); empty on the first fit.
  std::vector<double> new_data_rmse;
  double seconds = 0.0;
};

struct PolicyOptimisationLog {
  int runs = 0;
  int evaluations = 0;
  int failed_evaluations = 0;
  int best_run = 0;
  bool budget_exhausted = false;
  // The optimum was not certified (risk >= epsilon) and the best certified policy the search
  // evaluated was taken instead (docs/algorithm.md section 3).
  bool certified_fallback = false;
  double best_objective = 0.0;  // J at the optimum
  // policy_start kBestExecuted: the search started from TrainingState::executed_params[start]
  // (-1: from the last policy, the only start with kLast), whose J was start_objective.
  int start = -1;
  double start_objective = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> failures;
  double seconds = 0.0;
};

struct EpisodeLog {
  double return_full = 0.0;  // sum of every environment reward (all sub-steps)
  int steps = 0;             // environment steps
  int violation_steps = 0;   // environment steps whose state was outside the safe set
  bool terminated = false;
};

struct IterationLog {
  int iteration = 0;                                       // 1-based
  IterationVerdict verdict = IterationVerdict::kExecuted;  // in run.json by name (to_string)
  double xi = 0.0;                                         // safety weight the policy was optimised with
  double next_xi = 0.0;                                    // after the adaptation
  double predicted_return = 0.0;                           // R, raw reward units (linear offsets restored)
  double predicted_risk = 0.0;                             // 1 - Q over the horizon
  double predicted_risk_error = 0.0;
  ModelFitLog model;
  PolicyOptimisationLog policy;
  std::optional<EpisodeLog> rollout;  // the executed episode (absent when blocked)
  std::vector<EpisodeLog> evaluations;
  double evaluation_mean_return = 0.0;
  double rollout_seconds = 0.0;
  double evaluation_seconds = 0.0;
  double seconds = 0.0;
};

// What the model predicted for the last executed policy next to what the system did: the plot
// PILCO users judge the model by (the CLI's rollout.svg). Raw coordinates, the first initial
// distribution (m_init/S_init), from the moment-matched prediction the safety check judged.
struct PlannedRollout {
  int iteration = 0;         // 1-based, of the executed policy
  Eigen::MatrixXd mean;      // (H + 1) x D: predicted mean of x_t, t = 0..H
  Eigen::MatrixXd variance;  // (H + 1) x D: predicted marginal variance of x_t
  Eigen::MatrixXd executed;  // (decisions + 1) x D: the executed episode's state at every decision
};

// Everything needed to continue a run: serialised after every completed iteration.
struct TrainingState {
  std::string task_name;
  std::uint64_t seed = 0;
  int iterations_done = 0;            // completed learning iterations
  std::int64_t episodes_started = 0;  // every env episode so far (random, policy, evaluation)
  double xi = 1.0;
  bool new_data = true;
  Eigen::VectorXd norm_mean, norm_std;  // planning coordinates (empty: none)
  envs::TransitionDataset data{1, 1};   // planning coordinates (resized by the first rollouts)
  Eigen::VectorXd policy_params;
  Eigen::VectorXd accepted_params;               // last policy that ran on the system (empty: none yet)
  std::vector<Eigen::VectorXd> executed_params;  // every policy that ran on the system, in order
  double accepted_risk = 1.0;
  // The current dynamics model (refactorised from these on resume) and the next fit's warm start.
  Eigen::MatrixXd model_hyp;       // (D+U+2) x D, MATLAB layout (empty: no model yet)
  Eigen::MatrixXd model_inducing;  // FITC inducing inputs (empty for a full GP)
  int blocked_episodes = 0;
  int violation_episodes = 0;  // training episodes with at least one violating step
  int violation_steps = 0;
  int evaluation_violation_steps = 0;
  std::vector<EpisodeLog> random_rollouts;
  std::vector<IterationLog> log;
  std::optional<PlannedRollout> planned_rollout;  // of the last executed policy (none yet: unset)
};

enum class Phase { kRandomRollouts, kModelFit, kPolicyOptimisation, kSafetyCheck, kRollout, kEvaluation, kDone };
const char* to_string(Phase phase);

struct Progress {
  Phase phase = Phase::kRandomRollouts;
  int iteration = 0;  // 1-based; 0 during the random rollouts
  int iterations = 0;
  int optimiser_run = 0;
  int evaluation = 0;      // objective evaluations in the current optimiser run
  double objective = 0.0;  // best J so far in the policy optimisation
  int episode = 0;         // rollout index within the phase
};

struct Hooks {
  std::function<void(const Progress&)> on_progress;
  // Called after every completed iteration (and after the random rollouts) with the state a
  // resumed run continues from.
  std::function<void(const TrainingState&)> on_checkpoint;
};

struct RunOptions {
  std::uint64_t seed = 0;
  Hooks hooks;
  const TrainingState* resume = nullptr;  // continue from this checkpoint
};

struct RunResult {
  std::unique_ptr<TrainableController> policy;  // the last policy that ran (or the last optimised one)
  bool policy_was_executed = false;
  double predicted_risk = 1.0;          // of `policy`, under the model that produced it
  Eigen::VectorXd norm_mean, norm_std;  // raw -> planning coordinates, for export
  core::GpPosterior model;
  TrainingState state;  // data, log, counters
};

// Runs the task on `env` (raw coordinates; the trainer adds the normalisation and the action
// repeat itself so that it can check the safe set at every environment step). Throws
// std::invalid_argument for an inconsistent task (the message names the field), and, in
// SafePILCO mode, InfeasibleInitialState (initial_risk.h) after the random rollouts when an
// initial distribution's risk alone is at least epsilon.
RunResult train(const TaskConfig& task, envs::Env& env, const RunOptions& options = {});

// Checks a task against an env's dimensions; throws std::invalid_argument naming the field.
void validate_task(const TaskConfig& task, Eigen::Index state_dim, Eigen::Index action_dim);

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_TRAINER_H_
