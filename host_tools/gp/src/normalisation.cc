#include "normalisation.h"

#include <cmath>

namespace safepilco::gp::detail {

Eigen::MatrixXd Standardiser::to_fit(const Eigen::MatrixXd& raw) const {
  return (raw.rowwise() - mean).array().rowwise() / scale.array();
}

Eigen::MatrixXd Standardiser::to_raw(const Eigen::MatrixXd& fit) const {
  return (fit.array().rowwise() * scale.array()).matrix().rowwise() + mean;
}

Eigen::RowVectorXd column_std(const Eigen::MatrixXd& A) {
  Eigen::RowVectorXd sd = Eigen::RowVectorXd::Ones(A.cols());
  if (A.rows() < 2) return sd;
  const Eigen::RowVectorXd mean = A.colwise().mean();
  for (Eigen::Index j = 0; j < A.cols(); ++j) {
    const double v = std::sqrt((A.col(j).array() - mean(j)).square().sum() / static_cast<double>(A.rows() - 1));
    if (std::isfinite(v) && v > 0) sd(j) = v;
  }
  return sd;
}

Standardiser make_standardiser(const Eigen::MatrixXd& A, bool enabled) {
  Standardiser s;
  if (enabled) {
    s.mean = A.colwise().mean();
    s.scale = column_std(A);
  } else {
    s.mean = Eigen::RowVectorXd::Zero(A.cols());
    s.scale = Eigen::RowVectorXd::Ones(A.cols());
  }
  return s;
}

void fold_to_raw(const Standardiser& in, const Standardiser& out, core::GpPosterior* posterior) {
  const Eigen::Index D = posterior->input_dim();
  posterior->inputs = in.to_raw(posterior->inputs);
  const Eigen::ArrayXd log_sx = in.scale.transpose().array().log();
  for (Eigen::Index a = 0; a < posterior->output_dim(); ++a) {
    const double sy = out.scale(a);
    posterior->hyp.col(a).head(D).array() += log_sx;
    posterior->hyp.col(a).tail(2).array() += std::log(sy);
    posterior->beta.col(a) /= sy;
    posterior->iK[static_cast<std::size_t>(a)] /= sy * sy;
  }
  posterior->target_offset = out.mean.transpose();
}

Eigen::VectorXd log_hyp_to_fit(const Standardiser& in, const Standardiser& out, Eigen::Index a,
                               const Eigen::VectorXd& raw_log_hyp) {
  const Eigen::Index D = in.scale.size();
  Eigen::VectorXd h = raw_log_hyp;
  h.head(D).array() -= in.scale.transpose().array().log();
  h.tail(2).array() -= std::log(out.scale(a));
  return h;
}

}  // namespace safepilco::gp::detail
