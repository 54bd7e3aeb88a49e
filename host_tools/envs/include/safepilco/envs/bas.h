// Building automation system, Case Study 2 "M_c" (Cauchi & Abate 2018; environments.md 9.2):
// two zones heated by one common supply-air temperature, five walls, stochastic disturbances.
#ifndef SAFEPILCO_ENVS_BAS_H_
#define SAFEPILCO_ENVS_BAS_H_

#include "safepilco/envs/env.h"
#include "safepilco/envs/random.h"

namespace safepilco::envs {

class Bas final : public Env {
 public:
  using Matrix7d = Eigen::Matrix<double, 7, 7>;
  using Vector7d = Eigen::Matrix<double, 7, 1>;

  enum class Exploration {
    kPolicy,     // action space [-1, 1]: T_sa in [10, 30] degC, the linear policy's range
    kReference,  // action space [-10, 10] as declared by the reference (T_sa in [-80, 120])
  };

  explicit Bas(Exploration exploration = Exploration::kPolicy) : exploration_(exploration) {}
  // State [T_z1, T_z2, T_w5, T_w6, T_w2, T_w3, T_w7] = x0 + 0.01 N(0, I), x0 = [15, 20, 18 x5].
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  // x' = A x + B T_sa + F d with T_sa = 20 + 10 a (a clipped to the action space) and fresh
  // disturbances d each step. Reward -((T_z1 - 20)^2 + (T_z2 - 20)^2) / 10 of the new state.
  StepResult step(const Eigen::VectorXd& action) override;
  Box observation_space() const override;
  Box action_space() const override;
  std::string name() const override { return "bas"; }
  const Vector7d& state() const { return state_; }
  void set_state(const Vector7d& state);

  static const Matrix7d& A();
  static const Vector7d& B();
  static const Matrix7d& F();  // columns: T_out, T_hall, CO2_1, CO2_2, T_rw1, T_rw2, 1
  static const Vector7d& disturbance_mean();
  static const Vector7d& disturbance_std();
  static double supply_air_temperature(double action) { return 20.0 + 10.0 * action; }

 private:
  Exploration exploration_;
  Rng rng_;
  Vector7d state_ = Vector7d::Zero();
  bool started_ = false;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_BAS_H_
