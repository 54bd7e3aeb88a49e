#include "safepilco/learn/controllers.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "safepilco/core/linear_policy_block.h"
#include "safepilco/core/rbf_policy_block.h"
#include "safepilco/core/squashed_policy_block.h"

namespace safepilco::learn {
namespace {

constexpr double kMinLengthscale = 1e-3;  // the reference's softplus lower bound

std::vector<float> to_floats_row_major(const Eigen::MatrixXd& m) {
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(static_cast<float>(m(r, c)));
  return out;
}

Eigen::VectorXd checked_max_action(Eigen::VectorXd e, Eigen::Index action_dim) {
  if (e.size() != action_dim) throw std::invalid_argument("controller: max_action needs one entry per action");
  if (!e.allFinite() || !(e.array() > 0.0).all())
    throw std::invalid_argument("controller: max_action entries must be positive and finite");
  return e;
}

Eigen::MatrixXd standard_normal(Eigen::Index rows, Eigen::Index cols, envs::Rng& rng) {
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index c = 0; c < cols; ++c)
    for (Eigen::Index r = 0; r < rows; ++r) m(r, c) = rng.normal();
  return m;
}

Eigen::MatrixXd draw_centres(Eigen::Index count, Eigen::Index dim, const CentreDistribution& dist, envs::Rng& rng) {
  Eigen::MatrixXd z = standard_normal(count, dim, rng);
  if (!dist.mean) return z;
  if (dist.mean->size() != dim || dist.cov.rows() != dim || dist.cov.cols() != dim)
    throw std::invalid_argument("controller: the centre distribution must have the state dimension");
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(dist.cov);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() >= 0.0).all())
    throw std::invalid_argument("controller: the centre covariance must be positive semi-definite");
  // A square root that also works for a singular covariance: P^T L sqrt(D).
  const Eigen::MatrixXd root = ldlt.transpositionsP().transpose() * Eigen::MatrixXd(ldlt.matrixL()) *
                               ldlt.vectorD().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  return (z * root.transpose()).rowwise() + dist.mean->transpose();
}

}  // namespace

PolicyDescription ExportedPolicy::description() const {
  PolicyDescription d;
  d.kind = kind;
  d.state_dim = static_cast<std::uint8_t>(state_dim);
  d.action_dim = static_cast<std::uint8_t>(action_dim);
  d.basis_count = static_cast<std::uint16_t>(basis_count);
  d.input_mean = input_mean.data();
  d.input_scale = input_scale.data();
  d.amplitude = amplitude.data();
  if (kind == blob::PolicyKind::kLinear) {
    d.linear_weights = linear_weights.data();
    d.linear_bias = linear_bias.data();
  } else {
    d.rbf_centres = rbf_centres.data();
    d.rbf_lengthscales = rbf_lengthscales.data();
    d.rbf_weights = rbf_weights.data();
  }
  return d;
}

TrainableController::TrainableController(std::unique_ptr<core::PolicyBlock> inner, Eigen::VectorXd max_action)
    : max_action_(checked_max_action(std::move(max_action), inner->control_dim())),
      squashed_(std::make_unique<core::SquashedPolicyBlock>(std::move(inner), max_action_)) {}

TrainableController::TrainableController(const TrainableController& other)
    : max_action_(other.max_action_),
      squashed_(static_cast<core::SquashedPolicyBlock*>(other.squashed_->clone().release())) {}

ExportedPolicy TrainableController::export_common(blob::PolicyKind kind, const Eigen::VectorXd& input_mean,
                                                  const Eigen::VectorXd& input_scale) const {
  const Eigen::Index D = state_dim();
  if ((input_mean.size() != 0 && input_mean.size() != D) || input_mean.size() != input_scale.size())
    throw std::invalid_argument("export: normalisation mean and scale must both be empty or have the state dimension");
  ExportedPolicy out;
  out.kind = kind;
  out.state_dim = static_cast<int>(D);
  out.action_dim = static_cast<int>(action_dim());
  const Eigen::VectorXd mean = input_mean.size() ? input_mean : Eigen::VectorXd::Zero(D);
  const Eigen::VectorXd scale = input_scale.size() ? input_scale : Eigen::VectorXd::Ones(D);
  out.input_mean = to_floats_row_major(mean);
  out.input_scale = to_floats_row_major(scale);
  out.amplitude = to_floats_row_major(max_action_);
  return out;
}

// ---- linear ----

LinearController::LinearController(Eigen::MatrixXd W, Eigen::VectorXd b, Eigen::VectorXd max_action)
    : TrainableController(std::make_unique<core::LinearPolicyBlock>(std::move(W), std::move(b)),
                          std::move(max_action)) {}

LinearController LinearController::reference_init(Eigen::Index state_dim, Eigen::VectorXd max_action, envs::Rng& rng) {
  const Eigen::Index U = max_action.size();
  Eigen::MatrixXd W(U, state_dim);
  Eigen::VectorXd b(U);
  for (Eigen::Index c = 0; c < state_dim; ++c)
    for (Eigen::Index r = 0; r < U; ++r) W(r, c) = rng.uniform();
  for (Eigen::Index r = 0; r < U; ++r) b(r) = rng.uniform();
  return LinearController(std::move(W), std::move(b), std::move(max_action));
}

Eigen::MatrixXd LinearController::W() const { return static_cast<const core::LinearPolicyBlock&>(inner()).W(); }
Eigen::VectorXd LinearController::b() const { return static_cast<const core::LinearPolicyBlock&>(inner()).b(); }

void LinearController::randomise(envs::Rng& rng) {
  const Eigen::Index U = action_dim(), D = state_dim();
  Eigen::VectorXd p(U + U * D);  // [b; W(:)]
  for (Eigen::Index i = 0; i < p.size(); ++i) p(i) = rng.normal();
  set_params(p);
}

ExportedPolicy LinearController::export_policy(const Eigen::VectorXd& input_mean,
                                               const Eigen::VectorXd& input_scale) const {
  ExportedPolicy out = export_common(blob::PolicyKind::kLinear, input_mean, input_scale);
  out.linear_weights = to_floats_row_major(W());
  out.linear_bias = to_floats_row_major(b());
  return out;
}

std::unique_ptr<TrainableController> LinearController::clone() const {
  return std::make_unique<LinearController>(*this);
}

// ---- RBF ----

RbfController::RbfController(Eigen::MatrixXd centres, Eigen::MatrixXd pseudo_targets,
                             const Eigen::MatrixXd& lengthscales, Eigen::VectorXd max_action,
                             CentreDistribution centre_distribution)
    : TrainableController(std::make_unique<core::RbfPolicyBlock>(
                              std::move(centres), std::move(pseudo_targets),
                              [&] {
                                if (!(lengthscales.array() > 0.0).all())
                                  throw std::invalid_argument("RBF controller: lengthscales must be positive");
                                return Eigen::MatrixXd(lengthscales.transpose().array().log());
                              }()),
                          std::move(max_action)),
      centre_distribution_(std::move(centre_distribution)) {}

RbfController RbfController::reference_init(Eigen::Index state_dim, Eigen::Index basis_count,
                                            Eigen::VectorXd max_action, envs::Rng& rng,
                                            CentreDistribution centre_distribution) {
  if (basis_count < 1) throw std::invalid_argument("RBF controller: at least one basis function is needed");
  const Eigen::Index U = max_action.size();
  Eigen::MatrixXd centres = draw_centres(basis_count, state_dim, centre_distribution, rng);
  Eigen::MatrixXd targets = 0.1 * standard_normal(basis_count, U, rng);
  return RbfController(std::move(centres), std::move(targets), Eigen::MatrixXd::Ones(U, state_dim),
                       std::move(max_action), std::move(centre_distribution));
}

Eigen::Index RbfController::basis_count() const { return centres().rows(); }

Eigen::MatrixXd RbfController::centres() const {
  return static_cast<const core::RbfPolicyBlock&>(inner()).posterior().inputs;
}

Eigen::MatrixXd RbfController::pseudo_targets() const {
  const Eigen::Index D = state_dim(), U = action_dim(), N = centres().rows();
  const Eigen::VectorXd p = params();
  return Eigen::Map<const Eigen::MatrixXd>(p.data() + (D + 2) * U + N * D, N, U);
}

Eigen::MatrixXd RbfController::lengthscales() const {
  const auto& hyp = static_cast<const core::RbfPolicyBlock&>(inner()).posterior().hyp;
  return hyp.topRows(state_dim()).transpose().array().exp();
}

Eigen::MatrixXd RbfController::weights() const {
  return static_cast<const core::RbfPolicyBlock&>(inner()).posterior().beta.transpose();
}

void RbfController::randomise(envs::Rng& rng) {
  const Eigen::Index D = state_dim(), U = action_dim(), N = centres().rows();
  Eigen::VectorXd p = params();
  Eigen::Map<Eigen::MatrixXd> hyp(p.data(), D + 2, U);
  for (Eigen::Index a = 0; a < U; ++a)
    for (Eigen::Index d = 0; d < D; ++d) hyp(d, a) = std::log(std::max(1.0 + 0.1 * rng.normal(), kMinLengthscale));
  Eigen::Map<Eigen::MatrixXd>(p.data() + (D + 2) * U, N, D) = draw_centres(N, D, centre_distribution_, rng);
  Eigen::Map<Eigen::MatrixXd> targets(p.data() + (D + 2) * U + N * D, N, U);
  for (Eigen::Index a = 0; a < U; ++a)
    for (Eigen::Index i = 0; i < N; ++i) targets(i, a) = max_action_(a) / 10.0 * rng.normal();
  set_params(p);
}

ExportedPolicy RbfController::export_policy(const Eigen::VectorXd& input_mean,
                                            const Eigen::VectorXd& input_scale) const {
  ExportedPolicy out = export_common(blob::PolicyKind::kRbf, input_mean, input_scale);
  out.basis_count = static_cast<int>(centres().rows());
  out.rbf_centres = to_floats_row_major(centres());
  // The optimiser switches an input off by growing its lengthscale without bound (seen: 2.8e16);
  // the blob holds at most kMaxPolicyMagnitude. Saturating there is exact in float32: the
  // factor exp(-(x - c)^2 / (2 l^2)) stays 1 to within half an ulp for |x - c| < 3e5 input units.
  out.rbf_lengthscales = to_floats_row_major(lengthscales().cwiseMin(double{blob::kMaxPolicyMagnitude}));
  out.rbf_weights = to_floats_row_major(weights());
  return out;
}

std::unique_ptr<TrainableController> RbfController::clone() const { return std::make_unique<RbfController>(*this); }

std::unique_ptr<TrainableController> make_controller(const TaskConfig& task, Eigen::Index state_dim, envs::Rng& rng,
                                                     const CentreDistribution& centres) {
  if (task.controller == ControllerKind::kLinear)
    return std::make_unique<LinearController>(LinearController::reference_init(state_dim, task.max_action, rng));
  return std::make_unique<RbfController>(
      RbfController::reference_init(state_dim, task.basis_functions, task.max_action, rng, centres));
}

}  // namespace safepilco::learn
