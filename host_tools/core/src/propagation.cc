// MATLAB propagate.m (HEAD a0b48b7) and the reverse pass of propagated.m: the joint
// [x; trig; u; Delta] grows block by block, then x_next = P [x; trig; u; Delta] with
// P = [0 I] and P(difi, difi) = I.
#include "safepilco/core/propagation.h"

#include <numeric>
#include <stdexcept>

#include "joint_gaussian.h"
#include "safepilco/core/trig_moments.h"

namespace safepilco::core {

namespace {

std::vector<TrigTerm> angle_terms(const std::vector<Index>& angi) {
  return gtrig_terms(angi, Eigen::VectorXd::Ones(static_cast<Index>(angi.size())));
}

std::vector<Index> range(Index begin, Index end) {
  std::vector<Index> r(static_cast<size_t>(end - begin));
  std::iota(r.begin(), r.end(), begin);
  return r;
}

void check_indices(const std::vector<Index>& idx, Index limit, const char* name) {
  for (Index i : idx) {
    if (i < 0 || i >= limit) throw std::invalid_argument(std::string("Propagator: index out of range in ") + name);
  }
}

}  // namespace

PlantStructure PlantStructure::all_delta(Index state_dim) {
  PlantStructure p;
  p.poli = p.dyni = p.difi = range(0, state_dim);
  return p;
}

Propagator::Propagator(const GpPosterior& dynamics, const PolicyBlock& controller, PlantStructure plant,
                       PredictionNoise noise)
    : dynamics_(dynamics, GpMomentKind::kFull), controller_(&controller), plant_(std::move(plant)) {
  state_dim_ = dynamics.output_dim();
  noise_variance_ = Eigen::VectorXd::Zero(state_dim_);
  if (noise == PredictionNoise::kWithNoise) {
    noise_variance_ = (2.0 * dynamics.hyp.row(dynamics.input_dim() + 1).transpose().array()).exp();
  }
  const Index D1 = state_dim_ + 2 * static_cast<Index>(plant_.angi.size());
  check_indices(plant_.angi, state_dim_, "angi");
  check_indices(plant_.difi, state_dim_, "difi");
  check_indices(plant_.poli, D1, "poli");
  check_indices(plant_.dyni, D1, "dyni");
  if (static_cast<Index>(plant_.poli.size()) != controller.input_dim()) {
    throw std::invalid_argument("Propagator: |poli| != controller input dimension");
  }
  gp_input_index_ = plant_.dyni;
  for (Index u = 0; u < controller.control_dim(); ++u) gp_input_index_.push_back(D1 + u);
  if (static_cast<Index>(gp_input_index_.size()) != dynamics.input_dim()) {
    throw std::invalid_argument("Propagator: |dyni| + controls != dynamics GP input dimension");
  }
}

std::unique_ptr<StepTape> Propagator::make_tape() const {
  auto t = std::make_unique<StepTape>();
  t->policy_tape = controller_->make_tape();
  return t;
}

void Propagator::forward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, StepTape* tape, Eigen::VectorXd* m_next,
                         Eigen::MatrixXd* s_next) const {
  const Index D0 = state_dim_, A2 = 2 * static_cast<Index>(plant_.angi.size());
  const Index D1 = D0 + A2, U = controller_->control_dim(), D2 = D1 + U, D3 = D2 + D0;
  if (m.size() != D0 || s.rows() != D0 || s.cols() != D0) {
    throw std::invalid_argument("Propagator::forward: state mean/covariance size mismatch");
  }
  StepTape local;
  StepTape& t = tape ? *tape : local;
  if (tape && !t.policy_tape) t.policy_tape = controller_->make_tape();
  t.m = m;
  t.s = s;
  t.joint_M = Eigen::VectorXd::Zero(D3);
  t.joint_S = Eigen::MatrixXd::Zero(D3, D3);
  t.joint_M.head(D0) = m;
  t.joint_S.topLeftCorner(D0, D0) = s;

  const std::vector<Index> x_idx = range(0, D0);
  const TrigMoments trig = trig_moments(m, s, angle_terms(plant_.angi));
  t.trig_C = trig.C;
  append_block(D0, x_idx, trig.M, trig.S, trig.C, t.joint_M, t.joint_S);

  t.control = controller_->moments(gather(t.joint_M, plant_.poli), gather(t.joint_S, plant_.poli),
                                   tape ? t.policy_tape.get() : nullptr);
  append_block(D1, plant_.poli, t.control.M, t.control.S, t.control.C, t.joint_M, t.joint_S);

  t.gp = dynamics_.forward(gather(t.joint_M, gp_input_index_), gather(t.joint_S, gp_input_index_),
                           tape ? &t.gp_tape : nullptr);
  append_block(D2, gp_input_index_, t.gp.M, t.gp.S, t.gp.V, t.joint_M, t.joint_S);

  *m_next = t.joint_M.tail(D0);
  Eigen::MatrixXd S = t.joint_S.bottomRightCorner(D0, D0);
  for (Index i : plant_.difi) {
    (*m_next)(i) += t.joint_M(i);
    for (Index j : plant_.difi) S(i, j) += t.joint_S(i, j);
    S.row(i) += t.joint_S.block(i, D2, 1, D0);
    S.col(i) += t.joint_S.block(D2, i, D0, 1);
  }
  *s_next = 0.5 * (S + S.transpose());
  s_next->diagonal() += noise_variance_;
}

void Propagator::backward(const StepTape& t, const Eigen::VectorXd& dm_next, const Eigen::MatrixXd& ds_next,
                          Eigen::Ref<Eigen::VectorXd> dm, Eigen::Ref<Eigen::MatrixXd> ds,
                          Eigen::Ref<Eigen::VectorXd> dparams) const {
  const Index D0 = state_dim_, A2 = 2 * static_cast<Index>(plant_.angi.size());
  const Index D1 = D0 + A2, U = controller_->control_dim(), D2 = D1 + U, D3 = D2 + D0;
  // Adjoint of x_next = P z, S_next = sym(P S_z P').
  Eigen::VectorXd dM = Eigen::VectorXd::Zero(D3);
  Eigen::MatrixXd dS = Eigen::MatrixXd::Zero(D3, D3);
  const Eigen::MatrixXd dSn = 0.5 * (ds_next + ds_next.transpose());
  dM.tail(D0) = dm_next;
  dS.bottomRightCorner(D0, D0) = dSn;
  for (Index i : plant_.difi) {
    dM(i) += dm_next(i);
    for (Index j : plant_.difi) dS(i, j) += dSn(i, j);
    dS.block(i, D2, 1, D0) += dSn.row(i);
    dS.block(D2, i, D0, 1) += dSn.col(i);
  }

  Eigen::VectorXd dMy, dmi;
  Eigen::MatrixXd dSy, dC, dsi;
  // Dynamics GP block.
  append_block_backward(D2, D0, gp_input_index_, t.gp.V, t.joint_S, dM, dS, &dMy, &dSy, &dC);
  const Index Dg = static_cast<Index>(gp_input_index_.size());
  dmi = Eigen::VectorXd::Zero(Dg);
  dsi = Eigen::MatrixXd::Zero(Dg, Dg);
  dynamics_.backward(t.gp_tape, dMy, dSy, dC, dmi, dsi, nullptr);
  scatter_add(dmi, gp_input_index_, dM);
  scatter_add(dsi, gp_input_index_, dS);

  // Policy block.
  append_block_backward(D1, U, plant_.poli, t.control.C, t.joint_S, dM, dS, &dMy, &dSy, &dC);
  const Index Dp = static_cast<Index>(plant_.poli.size());
  dmi = Eigen::VectorXd::Zero(Dp);
  dsi = Eigen::MatrixXd::Zero(Dp, Dp);
  controller_->backward(*t.policy_tape, ControlMoments{dMy, dSy, dC}, dmi, dsi, dparams);
  scatter_add(dmi, plant_.poli, dM);
  scatter_add(dsi, plant_.poli, dS);

  // Angle augmentation block.
  const std::vector<Index> x_idx = range(0, D0);
  append_block_backward(D0, A2, x_idx, t.trig_C, t.joint_S, dM, dS, &dMy, &dSy, &dC);
  Eigen::VectorXd dmx = dM.head(D0);
  Eigen::MatrixXd dsx = dS.topLeftCorner(D0, D0);
  if (A2 > 0) trig_moments_backward(t.m, t.s, angle_terms(plant_.angi), dMy, dSy, dC, dmx, dsx);
  dm += dmx;
  ds += 0.5 * (dsx + dsx.transpose());
}

}  // namespace safepilco::core
