#include "safepilco/gp/matlab_gp.h"

#include <cmath>
#include <limits>
#include <string>

#include "fitc.h"
#include "full_gp.h"
#include "fit_common.h"
#include "normalisation.h"
#include "safepilco/gp/errors.h"
#include "safepilco/gp/training_data.h"
#include "safepilco/optimiser/minimise.h"

namespace safepilco::gp {
namespace {

constexpr int kCurbPower = 30;  // hypCurb.m's penalty power

void validate_hyp(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& hyp) {
  validate_training_data(inputs, targets);
  if (hyp.rows() != inputs.cols() + 2 || hyp.cols() != targets.cols()) {
    throw InvalidOptionError("hyp must be (D+2) x E = " + std::to_string(inputs.cols() + 2) + "x" +
                             std::to_string(targets.cols()) + ", is " + std::to_string(hyp.rows()) + "x" +
                             std::to_string(hyp.cols()));
  }
  require_finite(hyp, "hyperparameters");
}

detail::FullGpEval gpr_column(const Eigen::MatrixXd& inputs, const Eigen::VectorXd& y, const Eigen::VectorXd& h,
                              Eigen::Index a) {
  detail::FullGpWorkspace ws;
  detail::FullGpEval e = detail::full_gp_nlml(inputs, y, h, nullptr, true, ws);
  if (!e.ok) {
    throw FactorisationError("gpr: K + sn^2 I of output " + std::to_string(a) + " is not positive definite");
  }
  return e;
}

// hypCurb penalty of one output; adds its gradient to dh.
double curb_penalty(const Eigen::VectorXd& h, const CurbSettings& curb, Eigen::Ref<Eigen::VectorXd> dh) {
  const Eigen::Index D = h.size() - 2;
  const double log_ls = std::log(curb.ls);
  const double log_snr = std::log(curb.snr);
  double f = 0.0;
  for (Eigen::Index d = 0; d < D; ++d) {
    const double r = (h(d) - std::log(curb.std(d))) / log_ls;
    f += std::pow(r, kCurbPower);
    dh(d) += kCurbPower * std::pow(r, kCurbPower - 1) / log_ls;
  }
  const double r = (h(D) - h(D + 1)) / log_snr;
  f += std::pow(r, kCurbPower);
  const double g = kCurbPower * std::pow(r, kCurbPower - 1) / log_snr;
  dh(D) += g;
  dh(D + 1) -= g;
  return f;
}

}  // namespace

MatlabNlml matlab_gpr(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& hyp) {
  validate_hyp(inputs, targets, hyp);
  MatlabNlml out{Eigen::RowVectorXd(targets.cols()), Eigen::MatrixXd(hyp.rows(), hyp.cols())};
  for (Eigen::Index a = 0; a < targets.cols(); ++a) {
    const detail::FullGpEval e = gpr_column(inputs, targets.col(a), hyp.col(a), a);
    out.nlml(a) = e.nlml;
    out.dnlml.col(a) = e.dnlml;
  }
  return out;
}

CurbSettings train_curb_settings(const Eigen::MatrixXd& inputs) {
  CurbSettings curb;
  curb.std = detail::column_std(inputs);
  return curb;
}

MatlabNlml matlab_hyp_curb(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets, const Eigen::MatrixXd& hyp,
                           const CurbSettings& curb) {
  if (curb.std.size() != inputs.cols() || !(curb.std.array() > 0).all() || !(curb.ls > 1) || !(curb.snr > 1)) {
    throw InvalidOptionError("hypCurb settings need std (1 x D, > 0), ls > 1 and snr > 1");
  }
  MatlabNlml out = matlab_gpr(inputs, targets, hyp);
  for (Eigen::Index a = 0; a < targets.cols(); ++a) {
    out.nlml(a) += curb_penalty(hyp.col(a), curb, out.dnlml.col(a));
  }
  return out;
}

Eigen::MatrixXd matlab_train_init(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets) {
  validate_training_data(inputs, targets);
  const Eigen::Index D = inputs.cols();
  Eigen::MatrixXd hyp(D + 2, targets.cols());
  const Eigen::RowVectorXd sy = detail::column_std(targets);
  hyp.topRows(D).colwise() = detail::column_std(inputs).transpose().array().log().matrix();
  hyp.row(D) = sy.array().log();
  hyp.row(D + 1) = (sy.array() / 10.0).log();
  return hyp;
}

MatlabTrainResult matlab_train(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                               const Eigen::MatrixXd& hyp_init, int max_evaluations) {
  validate_hyp(inputs, targets, hyp_init);
  if (max_evaluations < 1) throw InvalidOptionError("matlab_train: max_evaluations must be >= 1");
  const CurbSettings curb = train_curb_settings(inputs);
  MatlabTrainResult result{hyp_init, Eigen::RowVectorXd(targets.cols()), Eigen::RowVectorXi(targets.cols())};
  optimiser::Options settings;
  settings.max_iterations = max_evaluations;
  settings.max_evaluations = max_evaluations;
  settings.gradient_tolerance = 1e-8;
  settings.relative_ftol = 1e-14;
  settings.max_line_search = detail::kFitLineSearch;
  for (Eigen::Index a = 0; a < targets.cols(); ++a) {
    const Eigen::VectorXd y = targets.col(a);
    detail::FullGpWorkspace ws;
    const optimiser::LossFunction f = [&](const Eigen::VectorXd& h, Eigen::VectorXd& grad) {
      const detail::FullGpEval e = detail::full_gp_nlml(inputs, y, h, nullptr, true, ws);
      if (!e.ok) return std::numeric_limits<double>::infinity();
      grad = e.dnlml;
      return e.nlml + curb_penalty(h, curb, grad);
    };
    const optimiser::Result r = optimiser::minimise(f, hyp_init.col(a), {}, settings);
    if (!std::isfinite(r.loss)) {
      throw FactorisationError("matlab_train: hypCurb not finite at hyp_init of output " + std::to_string(a));
    }
    result.hyp.col(a) = r.x;
    result.nlml(a) = r.loss;
    result.evaluations(a) = r.evaluations;
  }
  return result;
}

core::GpPosterior matlab_fitc_posterior(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                        const Eigen::MatrixXd& hyp, const Eigen::MatrixXd& induce, double ridge) {
  validate_hyp(inputs, targets, hyp);
  if (induce.rows() < 1 || induce.cols() != inputs.cols()) {
    throw InvalidOptionError("induce must be M x " + std::to_string(inputs.cols()) + " with M >= 1");
  }
  require_finite(induce, "inducing inputs");
  if (!(std::isfinite(ridge) && ridge >= 0)) throw InvalidOptionError("ridge must be finite and >= 0");
  const Eigen::Index E = targets.cols();
  core::GpPosterior post{induce, hyp, Eigen::MatrixXd(induce.rows(), E), {}, Eigen::VectorXd::Zero(E)};
  for (Eigen::Index a = 0; a < E; ++a) {
    detail::FitcFactor f = detail::fitc_factorise(inputs, targets.col(a), induce, hyp.col(a), ridge, nullptr);
    if (!f.ok) {
      throw FactorisationError("gp1: FITC factorisation of output " + std::to_string(a) + " failed");
    }
    post.beta.col(a) = f.beta;
    post.iK.push_back(std::move(f.iK));
  }
  return post;
}

}  // namespace safepilco::gp
