// A task description: everything the paper's Table 3 varies. The CLI fills it from a TOML task
// file (host_tools/cli), the learning loop (host_tools/learn) consumes it.
// Every state-space quantity here (m_init, S_init, reward target/weights, constraints, extra
// initial states) is in the raw coordinates the plant reports. With normalise_states the learner
// maps them to its planning coordinates x~ = (x - mean) / std itself. Scales (covariances,
// reward weights) may instead be given in planning units (`*_normalised`), as the reference
// scripts state them: the std that fixes those units is measured by the random rollouts, so a
// script value converted to raw units would change with every seed. Points (means, targets,
// safe-set bounds) are places on the plant and always raw.
#ifndef SAFEPILCO_LEARN_TASK_H_
#define SAFEPILCO_LEARN_TASK_H_

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/safe_set.h"

namespace safepilco::learn {

enum class ControllerKind { kLinear, kRbf };
enum class RewardKind { kExponential, kLinear, kCombined };
enum class Mode { kPilco, kSafePilco };
enum class PolicyStart { kLast, kBestExecuted };

struct RewardSpec {
  RewardKind kind = RewardKind::kExponential;
  Eigen::VectorXd target;           // exponential reward: t
  Eigen::MatrixXd weights;          // exponential: W (D x D); linear: a D x 1 weight vector
  bool weights_normalised = false;  // weights in planning units (needs normalise_states)
  // Combined reward: sum of coefficient_i * reward_i over the parts.
  std::vector<RewardSpec> parts;
  std::vector<double> coefficients;
};

// An initial-state distribution N(mean, cov), raw coordinates.
struct InitialState {
  Eigen::VectorXd mean;
  Eigen::MatrixXd cov;
};

struct TaskConfig {
  std::string name;               // e.g. "safe-cars"
  std::string env;                // environment id understood by the env factory
  int J = 1;                      // random rollouts before learning
  int N = 1;                      // learning iterations
  int subs = 1;                   // action repeat (SUBS)
  int horizon = 10;               // planning horizon H
  int rollout_length = 0;         // decisions per rollout (0 = horizon)
  int random_rollout_length = 0;  // decisions per random rollout (0 = rollout_length)
  int data_kept_per_rollout = 0;  // first k transitions stored (0 = all)
  ControllerKind controller = ControllerKind::kRbf;
  int basis_functions = 10;
  Eigen::VectorXd max_action;  // squash bound e per action dim
  Eigen::VectorXd m_init;      // empty: the first state of the data (only the missing part defaults)
  Eigen::MatrixXd S_init;      // empty: 0.1 I in planning coordinates (the reference's default)
  // More initial distributions, planned for jointly: the objective averages over all of them
  // (m_init/S_init first), the predicted risk is the worst of them.
  std::vector<InitialState> extra_initial_states;
  bool initial_cov_normalised = false;  // S_init and the extra covariances in planning units
  // RBF centres (initialisation and restarts) drawn from N(m_init, S_init) as in MATLAB PILCO
  // instead of the reference's N(0, I).
  bool rbf_centres_from_initial_state = false;
  RewardSpec reward;
  Mode mode = Mode::kPilco;
  SafeSet constraints;        // safe set in raw state coordinates (same language as the gate)
  double epsilon = 0.05;      // risk threshold
  double xi0 = 1.0;           // initial safety weight
  double xi_increase = 1.5;   // xi *= xi_increase after a blocked episode
  double xi_decrease = 0.75;  // xi *= xi_decrease when the risk is below xi_relax_fraction * epsilon
  double xi_relax_fraction = 0.25;
  int policy_maxiter = 50;
  int policy_restarts = 1;                     // total optimisation runs per iteration (the reference's meaning)
  std::optional<double> policy_time_budget_s;  // wall-clock budget per policy optimisation
  // Where each policy search starts: the last policy (the reference), or whichever of the last
  // policy and the policies that ran on the system has the highest J under the current model.
  PolicyStart policy_start = PolicyStart::kLast;
  int model_maxiter = 100;
  int model_restarts = 1;             // extra randomised runs per GP output (1 + restarts runs, as the reference)
  std::optional<double> fixed_noise;  // fixed GP noise variance for every output (planning coordinates)
  int inducing_points = 0;            // > 0 selects the sparse (FITC) GP
  // Plan with x_{t+1} = f(x_t, u_t) + eps: the model's noise variance joins every predicted
  // state's variance, so the risk accounts for process noise. false: PILCO's latent propagation.
  bool predict_with_noise = false;
  bool normalise_states = false;
  int eval_runs = 5;
  int eval_length = 0;  // 0 = rollout_length
};

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_TASK_H_
