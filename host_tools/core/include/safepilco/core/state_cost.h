// Expected per-step terms of a Gaussian state x ~ N(m, s): the saturating cost (MATLAB lossSat),
// the exponential reward (the Python reference's ExponentialReward), linear and combined rewards.
// Each returns mean, variance and C = s^-1 cov(x, value); backward() is the reverse pass.
#ifndef SAFEPILCO_CORE_STATE_COST_H_
#define SAFEPILCO_CORE_STATE_COST_H_

#include <Eigen/Dense>
#include <memory>
#include <vector>

namespace safepilco::core {

struct CostMoments {
  double mean = 0.0;
  double variance = 0.0;
  Eigen::VectorXd C;  // D, s^-1 cov(x, value)
};

class StateCost {
 public:
  virtual ~StateCost() = default;
  virtual Eigen::Index state_dim() const = 0;
  virtual CostMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const = 0;
  // Adds d(dmean*mean + dvar*variance + dC'C)/d(m, s) to dm, ds. dC empty = zero.
  virtual void backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                        const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                        Eigen::Ref<Eigen::MatrixXd> ds) const = 0;
  virtual std::unique_ptr<StateCost> clone() const = 0;
};

// r(x) = exp(-1/2 (x - z)' W (x - z)), W symmetric positive semi-definite. Variance values below
// 1e-12 are clamped to 0 when clamp_variance (MATLAB reward.m / lossSat); the reference does not.
class ExponentialReward final : public StateCost {
 public:
  ExponentialReward(Eigen::MatrixXd W, Eigen::VectorXd target, bool clamp_variance = true);
  Eigen::Index state_dim() const override { return W_.rows(); }
  CostMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const override;
  void backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds) const override;
  std::unique_ptr<StateCost> clone() const override;

 private:
  Eigen::MatrixXd W_;
  Eigen::VectorXd target_;
  bool clamp_variance_;
};

// MATLAB lossSat: cost = 1 - r(x) with r the exponential reward above (variance clamped).
class SaturatingCost final : public StateCost {
 public:
  SaturatingCost(Eigen::MatrixXd W, Eigen::VectorXd target);
  Eigen::Index state_dim() const override { return reward_.state_dim(); }
  CostMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const override;
  void backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds) const override;
  std::unique_ptr<StateCost> clone() const override;

 private:
  ExponentialReward reward_;
};

// r(x) = w' x.
class LinearReward final : public StateCost {
 public:
  explicit LinearReward(Eigen::VectorXd w);
  Eigen::Index state_dim() const override { return w_.size(); }
  CostMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const override;
  void backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds) const override;
  std::unique_ptr<StateCost> clone() const override;

 private:
  Eigen::VectorXd w_;
};

// sum_k c_k r_k: mean and C add with c_k, variance with c_k^2 (cross-covariances ignored, as
// the reference's CombinedRewards).
class CombinedReward final : public StateCost {
 public:
  CombinedReward(std::vector<std::unique_ptr<StateCost>> parts, std::vector<double> coefficients);
  CombinedReward(const CombinedReward& other);
  Eigen::Index state_dim() const override;
  CostMoments moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& s) const override;
  void backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, double dmean, double dvar,
                const Eigen::VectorXd& dC, Eigen::Ref<Eigen::VectorXd> dm,
                Eigen::Ref<Eigen::MatrixXd> ds) const override;
  std::unique_ptr<StateCost> clone() const override;

 private:
  std::vector<std::unique_ptr<StateCost>> parts_;
  std::vector<double> coefficients_;
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_STATE_COST_H_
