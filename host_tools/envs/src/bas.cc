#include "safepilco/envs/bas.h"

#include <limits>

namespace safepilco::envs {
namespace {

// Forward-Euler discretisation (15 min) of the Case Study 2 model, as computed with Octave 7.3
// from the benchmark's formulas and BASParameters.m (environments.md section 9.2).
Bas::Matrix7d make_a() {
  Bas::Matrix7d a;
  a << 0.774530, 0, 0.053741, 0, 0.053741, 0, 0.053741,
       0, 0.781066, 0, 0.0515159, 0, 0.0515159, 0.0515159,
       0.0528631, 0, 0.907075, 0, 0, 0, 0,
       0, 0.0484928, 0, 0.913483, 0, 0, 0,
       0.0528631, 0, 0, 0, 0.907075, 0, 0,
       0, 0.0484928, 0, 0, 0, 0.913483, 0,
       0.0528631, 0.0484928, 0, 0, 0, 0, 0.898332;
  return a;
}

Bas::Matrix7d make_f() {
  Bas::Matrix7d f;
  f << 0, 0, 5.81427e-5, 0, 0.00582295, 0, 0.0493297,
       0, 0, 0, 1.73307e-6, 0, 0.00447817, -0.00548845,
       0.0458702, 0, 0, 0, 0, 0, 0.0386674,
       0.0424838, 0, 0, 0, 0, 0, 0.018894,
       0, 0.0397464, 0, 0, 0, 0, 0.0110261,
       0, 0.037715, 0, 0, 0, 0, 0.0108195,
       0, 0, 0, 0, 0, 0, 0.0109218;
  return f;
}

Bas::Vector7d initial_state() {
  Bas::Vector7d x;
  x << 15, 20, 18, 18, 18, 18, 18;
  return x;
}

}  // namespace

const Bas::Matrix7d& Bas::A() {
  static const Matrix7d a = make_a();
  return a;
}

const Bas::Vector7d& Bas::B() {
  static const Vector7d b = (Vector7d() << 0.0584236, 0.059908, 0, 0, 0, 0, 0).finished();
  return b;
}

const Bas::Matrix7d& Bas::F() {
  static const Matrix7d f = make_f();
  return f;
}

// my_step.m: T_out ~ N(9, 1), T_hall ~ N(15, 1), CO2 ~ N(500, 100^2), T_rw ~ N(35, 5^2), 1.
const Bas::Vector7d& Bas::disturbance_mean() {
  static const Vector7d m = (Vector7d() << 9, 15, 500, 500, 35, 35, 1).finished();
  return m;
}

const Bas::Vector7d& Bas::disturbance_std() {
  static const Vector7d s = (Vector7d() << 1, 1, 100, 100, 5, 5, 0).finished();
  return s;
}

// The reference (BASWrapper2) adds the 0.01 N(0, I) reset noise to the observation only and
// starts the simulator from the noise-free state (environments.md quirk 4). We start the
// simulator from the state it reports, so that observation and state agree.
Eigen::VectorXd Bas::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.seed(*seed);
  state_ = initial_state();
  for (int i = 0; i < 7; ++i) state_[i] += 0.01 * rng_.normal();
  started_ = true;
  return state_;
}

void Bas::set_state(const Vector7d& state) {
  state_ = state;
  started_ = true;
}

StepResult Bas::step(const Eigen::VectorXd& action) {
  check_action(name(), action_space(), action);
  check_started(name(), started_);
  const double a = action_space().clip(action)[0];
  Vector7d d;
  for (int i = 0; i < 7; ++i) d[i] = disturbance_mean()[i] + disturbance_std()[i] * rng_.normal();
  state_ = A() * state_ + B() * supply_air_temperature(a) + F() * d;

  StepResult result;
  result.observation = state_;
  const double e1 = state_[0] - 20.0;
  const double e2 = state_[1] - 20.0;
  result.reward = -(e1 * e1 + e2 * e2) / 10.0;
  return result;
}

Box Bas::observation_space() const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {Vector7d::Constant(-kInf), Vector7d::Constant(kInf)};
}

// The exploration-range quirk (environments.md quirk 5): the reference declares [-10, 10], so
// its random rollouts apply supply air between -80 and 120 degC, far outside the benchmark's
// admissible 15-30 degC and outside anything the linear policy (max_action 1) can do. By
// default we declare the policy's range [-1, 1] (T_sa 10-30 degC), so random exploration covers
// the region the policy acts in; exploration=reference restores [-10, 10] for parity runs.
Box Bas::action_space() const {
  const double bound = exploration_ == Exploration::kPolicy ? 1.0 : 10.0;
  return {Eigen::VectorXd::Constant(1, -bound), Eigen::VectorXd::Constant(1, bound)};
}

}  // namespace safepilco::envs
