// Trainable policies: the linear and RBF controllers of the reference, squashed by e .* sin(.),
// as moment-matching blocks for planning (core::SquashedPolicyBlock) and as the deterministic
// map the device runs (lib/ Policy). The trainable parameters are unconstrained and are the
// core controller's own vector (MATLAB unwrap order): linear [b; W(:)], RBF [log lengthscales;
// two fixed rows; centres(:); pseudo-targets(:)] (the fixed rows have zero gradient).
#ifndef SAFEPILCO_LEARN_CONTROLLERS_H_
#define SAFEPILCO_LEARN_CONTROLLERS_H_

#include <Eigen/Dense>
#include <memory>
#include <optional>
#include <vector>

#include "safepilco/blob_contents.h"
#include "safepilco/core/policy_block.h"
#include "safepilco/core/squashed_policy_block.h"
#include "safepilco/envs/random.h"
#include "safepilco/learn/task.h"

namespace safepilco::learn {

// Where the RBF centres come from, at initialisation and at every randomised restart.
struct CentreDistribution {
  // Empty: the reference's N(0, I) (in the planning coordinates). Set: MATLAB PILCO's choice,
  // N(mean, cov) of the initial state (pilco-matlab scenarios: mvnrnd(mu0, S0)).
  std::optional<Eigen::VectorXd> mean;
  Eigen::MatrixXd cov;
};

// Float32 policy parameters owned in one place, viewed as the runtime's PolicyDescription
// (what the CLI exporter hands to encode_blob with the gate and metadata).
struct ExportedPolicy {
  blob::PolicyKind kind = blob::PolicyKind::kLinear;
  int state_dim = 0;
  int action_dim = 0;
  int basis_count = 0;
  std::vector<float> input_mean, input_scale, amplitude;
  std::vector<float> linear_weights, linear_bias;                 // row-major U x D, U
  std::vector<float> rbf_centres, rbf_lengthscales, rbf_weights;  // N x D, U x D, U x N
  // Pointers into this object: valid while it lives and is not moved or modified.
  PolicyDescription description() const;
};

class TrainableController {
 public:
  virtual ~TrainableController() = default;

  virtual ControllerKind kind() const = 0;
  Eigen::Index state_dim() const { return squashed_->input_dim(); }
  Eigen::Index action_dim() const { return squashed_->control_dim(); }
  const Eigen::VectorXd& max_action() const { return max_action_; }

  // The squashed controller as a moment-matching block for core::Propagator.
  const core::PolicyBlock& block() const { return *squashed_; }

  Eigen::Index num_params() const { return squashed_->num_params(); }
  Eigen::VectorXd params() const { return squashed_->params(); }
  // Throws std::invalid_argument for a wrong size or a non-finite entry.
  void set_params(const Eigen::VectorXd& p) { squashed_->set_params(p); }

  // Deterministic action e .* sin(pi(x)) at a known state (planning coordinates).
  Eigen::VectorXd action(const Eigen::VectorXd& x) const { return squashed_->action(x); }

  // A randomised restart point of the reference's randomize() (controllers.py).
  virtual void randomise(envs::Rng& rng) = 0;

  // The device form. input_mean / input_scale map raw plant states to the planning coordinates
  // (x~ = (x - mean) / scale; empty = identity).
  virtual ExportedPolicy export_policy(const Eigen::VectorXd& input_mean, const Eigen::VectorXd& input_scale) const = 0;

  virtual std::unique_ptr<TrainableController> clone() const = 0;

 protected:
  TrainableController(std::unique_ptr<core::PolicyBlock> inner, Eigen::VectorXd max_action);
  TrainableController(const TrainableController& other);
  ExportedPolicy export_common(blob::PolicyKind kind, const Eigen::VectorXd& input_mean,
                               const Eigen::VectorXd& input_scale) const;
  const core::PolicyBlock& inner() const { return squashed_->inner(); }

  Eigen::VectorXd max_action_;
  std::unique_ptr<core::SquashedPolicyBlock> squashed_;
};

// u = e .* sin(W x + b). Reference initialisation W, b ~ U[0, 1); randomise: N(0, 1).
class LinearController final : public TrainableController {
 public:
  LinearController(Eigen::MatrixXd W, Eigen::VectorXd b, Eigen::VectorXd max_action);
  static LinearController reference_init(Eigen::Index state_dim, Eigen::VectorXd max_action, envs::Rng& rng);

  ControllerKind kind() const override { return ControllerKind::kLinear; }
  Eigen::MatrixXd W() const;
  Eigen::VectorXd b() const;
  void randomise(envs::Rng& rng) override;
  ExportedPolicy export_policy(const Eigen::VectorXd& input_mean, const Eigen::VectorXd& input_scale) const override;
  std::unique_ptr<TrainableController> clone() const override;
};

// u_a = e_a sin(sum_i beta_ai exp(-1/2 |(x - c_i) / l_a|^2)), beta_a = (K_a + 1e-4 I)^-1 y_a:
// the reference's RbfController (a deterministic GP with signal variance 1, noise 1e-4).
// Reference initialisation: centres from `centres` (default N(0, I)), pseudo-targets 0.1 N(0, 1),
// lengthscales 1. randomise: centres again, targets (e_a / 10) N(0, 1), lengthscales
// 1 + 0.1 N(0, 1) (floored at 1e-3, the reference's lower bound).
class RbfController final : public TrainableController {
 public:
  // centres N x D, pseudo_targets N x U, lengthscales U x D (positive).
  RbfController(Eigen::MatrixXd centres, Eigen::MatrixXd pseudo_targets, const Eigen::MatrixXd& lengthscales,
                Eigen::VectorXd max_action, CentreDistribution centre_distribution = {});
  static RbfController reference_init(Eigen::Index state_dim, Eigen::Index basis_count, Eigen::VectorXd max_action,
                                      envs::Rng& rng, CentreDistribution centre_distribution = {});

  ControllerKind kind() const override { return ControllerKind::kRbf; }
  Eigen::Index basis_count() const;
  Eigen::MatrixXd centres() const;         // N x D
  Eigen::MatrixXd pseudo_targets() const;  // N x U
  Eigen::MatrixXd lengthscales() const;    // U x D
  Eigen::MatrixXd weights() const;         // U x N, beta
  void randomise(envs::Rng& rng) override;
  ExportedPolicy export_policy(const Eigen::VectorXd& input_mean, const Eigen::VectorXd& input_scale) const override;
  std::unique_ptr<TrainableController> clone() const override;

 private:
  CentreDistribution centre_distribution_;
};

// The task's controller (kind, basis functions, max_action) with the reference initialisation.
std::unique_ptr<TrainableController> make_controller(const TaskConfig& task, Eigen::Index state_dim, envs::Rng& rng,
                                                     const CentreDistribution& centres = {});

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_CONTROLLERS_H_
