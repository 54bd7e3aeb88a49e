// Policies as moment-matching blocks: for x ~ N(m, s), the control u has moments (M, S) and
// C = s^-1 cov(x, u). Reverse mode: backward() maps adjoints of (M, S, C) to adjoints of (m, s)
// and of the parameters. Parameters are a flat vector in MATLAB unwrap(policy.p) order
// (fields alphabetical, each column-major), so gradients compare with MATLAB's dJdp.
// "Block", not "Controller": lib's safepilco::Controller is the device runtime, and
// learn::TrainableController a trained policy with its device export.
#ifndef SAFEPILCO_CORE_POLICY_BLOCK_H_
#define SAFEPILCO_CORE_POLICY_BLOCK_H_

#include <Eigen/Dense>
#include <memory>

namespace safepilco::core {

struct ControlMoments {
  Eigen::VectorXd M;  // U
  Eigen::MatrixXd S;  // U x U
  Eigen::MatrixXd C;  // d x U, s^-1 cov(x, u)
};

// Forward intermediates of one moments() call, owned by the caller (one per time step).
class PolicyTape {
 public:
  virtual ~PolicyTape() = default;
};

class PolicyBlock {
 public:
  virtual ~PolicyBlock() = default;

  virtual Eigen::Index input_dim() const = 0;
  virtual Eigen::Index control_dim() const = 0;
  virtual Eigen::Index num_params() const = 0;
  virtual Eigen::VectorXd params() const = 0;
  // Throws std::invalid_argument on a wrong size or non-finite value.
  virtual void set_params(const Eigen::VectorXd& p) = 0;

  // Deterministic control for a known state (what runs on the device).
  virtual Eigen::VectorXd action(const Eigen::VectorXd& x) const = 0;

  virtual std::unique_ptr<PolicyTape> make_tape() const = 0;
  // tape may be null when no reverse pass follows.
  virtual ControlMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, PolicyTape* tape) const = 0;
  // Adds the contributions of the adjoint (dM U, dS U x U, dC d x U; empty = zero) to dm (d),
  // ds (d x d) and dparams (num_params).
  virtual void backward(const PolicyTape& tape, const ControlMoments& adjoint, Eigen::Ref<Eigen::VectorXd> dm,
                        Eigen::Ref<Eigen::MatrixXd> ds, Eigen::Ref<Eigen::VectorXd> dparams) const = 0;

  virtual std::unique_ptr<PolicyBlock> clone() const = 0;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_POLICY_BLOCK_H_
