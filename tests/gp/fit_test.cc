// Behaviour of the MAP fits: restarts keep the best run, jitter escalation, bad data, fixed
// noise, normalisation, FITC against the full GP, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "safepilco/core/gp_factorisation.h"
#include "safepilco/gp/errors.h"
#include "safepilco/gp/fit.h"
#include "safepilco/gp/matlab_gp.h"
#include "jitter.h"
#include "safepilco/gp/training_data.h"
#include "test_data.h"

namespace safepilco::gp {
namespace {

struct Data {
  Eigen::MatrixXd X;
  Eigen::MatrixXd Y;
};

Data smooth_data(Eigen::Index n, Eigen::Index D, Eigen::Index E, unsigned seed) {
  Data d;
  d.X = testing::uniform_matrix(n, D, seed, -2.0, 2.0);
  d.Y = testing::smooth_targets(d.X, E, seed + 100);
  return d;
}

bool same_bytes(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

bool same_posterior(const core::GpPosterior& a, const core::GpPosterior& b) {
  if (!same_bytes(a.inputs, b.inputs) || !same_bytes(a.hyp, b.hyp) || !same_bytes(a.beta, b.beta) ||
      !same_bytes(a.target_offset, b.target_offset) || a.iK.size() != b.iK.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.iK.size(); ++i) {
    if (!same_bytes(a.iK[i], b.iK[i])) return false;
  }
  return true;
}

bool all_finite(const core::GpPosterior& p) {
  bool ok = p.inputs.allFinite() && p.hyp.allFinite() && p.beta.allFinite() && p.target_offset.allFinite();
  for (const auto& m : p.iK) ok = ok && m.allFinite();
  return ok;
}

TEST(DynamicsData, InputsAreStateAndControlTargetsAreDifferences) {
  const Eigen::MatrixXd x = testing::uniform_matrix(5, 3, 1);
  const Eigen::MatrixXd u = testing::uniform_matrix(5, 2, 2);
  const Eigen::MatrixXd xn = testing::uniform_matrix(5, 3, 3);
  const TrainingData d = make_dynamics_data(x, u, xn);
  ASSERT_EQ(d.inputs.cols(), 5);
  EXPECT_EQ(d.inputs.leftCols(3), x);
  EXPECT_EQ(d.inputs.rightCols(2), u);
  EXPECT_EQ(d.targets, xn - x);
  EXPECT_THROW(make_dynamics_data(x, u.topRows(4), xn), InvalidDataError);
}

// fn() must throw InvalidDataError whose message contains `text`.
template <typename F>
void expect_data_error(const F& fn, const std::string& text) {
  try {
    fn();
    ADD_FAILURE() << "no error for: " << text;
  } catch (const InvalidDataError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(BadData, NonFiniteEntriesAreNamed) {
  Data d = smooth_data(20, 2, 1, 5);
  d.X(3, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_data_error([&] { fit_gp(d.X, d.Y); }, "inputs contain NaN at row 3, column 1");
  d = smooth_data(20, 2, 1, 5);
  d.Y(7, 0) = std::numeric_limits<double>::infinity();
  expect_data_error([&] { fit_sparse_gp(d.X, d.Y); }, "targets contain Inf at row 7, column 0");
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(20, 1);
  u(2, 0) = std::numeric_limits<double>::quiet_NaN();
  expect_data_error([&] { make_dynamics_data(d.X, u, d.X); }, "controls contain NaN at row 2");
  expect_data_error([&] { predict_points(fit_gp(d.X.topRows(5), d.X.topRows(5)).posterior, u); },
                    "test inputs have 1 columns");
}

TEST(BadOptions, AreRejectedWithTheirName) {
  const Data d = smooth_data(20, 2, 2, 5);
  FitOptions o;
  o.fixed_noise_variance = {0.1};
  EXPECT_THROW(fit_gp(d.X, d.Y, o), InvalidOptionError);
  o.fixed_noise_variance = {0.0, std::nullopt};
  EXPECT_THROW(fit_gp(d.X, d.Y, o), InvalidOptionError);
  SparseFitOptions s;
  s.num_inducing = 0;
  EXPECT_THROW(fit_sparse_gp(d.X, d.Y, s), InvalidOptionError);
}

TEST(FullGpFit, FitsASmoothFunction) {
  const Data d = smooth_data(80, 3, 2, 21);
  const FittedGp fit = fit_gp(d.X, d.Y);
  const Data test = smooth_data(50, 3, 2, 21);  // same function (same seed), new inputs below
  const Eigen::MatrixXd Xt = testing::uniform_matrix(50, 3, 999, -1.5, 1.5);
  const Eigen::MatrixXd truth = testing::smooth_targets(Xt, 2, 121, 0.0);
  const PointPrediction p = predict_points(fit.posterior, Xt);
  EXPECT_LT((p.mean - truth).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_TRUE((p.variance.array() >= -1e-9).all());
  for (const OutputFitReport& r : fit.report.outputs) {
    EXPECT_GT(r.iterations, 0);
    EXPECT_TRUE(std::isfinite(r.nlml));
    EXPECT_EQ(r.run_objectives.size(), 2u);
  }
  (void)test;
}

// A run that ends worse than an earlier one must not replace it (the reference keeps the last).
TEST(FullGpFit, RestartsKeepTheBestRun) {
  const Data d = smooth_data(40, 2, 1, 31);
  FitOptions o;
  o.max_iterations = 4;
  o.restarts = 0;
  const FittedGp single = fit_gp(d.X, d.Y, o);
  Eigen::MatrixXd bad(4, 1);
  bad << 6.0, 6.0, -4.0, 1.0;  // huge lengthscales, tiny signal, large noise: a poor start
  o.restarts = 1;
  o.start_hyp = {matlab_train_init(d.X, d.Y), bad};
  const FittedGp both = fit_gp(d.X, d.Y, o);
  const OutputFitReport& r = both.report.outputs[0];
  ASSERT_EQ(r.run_objectives.size(), 2u);
  EXPECT_GT(r.run_objectives[1], r.run_objectives[0] + 1.0);  // the last run is worse
  EXPECT_EQ(r.best_run, 0);
  EXPECT_EQ(r.objective, r.run_objectives[0]);
  EXPECT_TRUE(same_posterior(both.posterior, single.posterior));
}

TEST(FullGpFit, DuplicatedInputsWithoutNoiseEscalateJitter) {
  Data d = smooth_data(15, 2, 1, 41);
  Data dup;
  dup.X.resize(45, 2);
  dup.Y.resize(45, 1);
  dup.X << d.X, d.X, d.X;
  dup.Y << d.Y, d.Y, d.Y;
  FitOptions o;
  o.fixed_noise_variance = {1e-300};  // noise-free: K is singular
  const FittedGp fit = fit_gp(dup.X, dup.Y, o);
  const OutputFitReport& r = fit.report.outputs[0];
  EXPECT_GT(r.jitter, 0.0);
  EXPECT_GT(r.cholesky_failures, 0);
  EXPECT_TRUE(std::isfinite(r.nlml));
  EXPECT_TRUE(all_finite(fit.posterior));
  // The reported noise is the jitter the posterior actually carries.
  EXPECT_NEAR(std::exp(2.0 * fit.posterior.hyp(3, 0)), r.jitter, 1e-12 * r.jitter);
  EXPECT_TRUE(predict_points(fit.posterior, d.X).mean.allFinite());
}

// A kernel matrix or shift that is not finite fails once, with no jitter attempts after it (no
// jitter makes it factorisable); a finite one that needs jitter gets it.
TEST(JitteredCholesky, NonFiniteInputFailsAtOnce) {
  JitterPolicy policy;
  Eigen::MatrixXd factor;
  const Eigen::MatrixXd K = Eigen::MatrixXd::Identity(4, 4);
  for (const double bad : {std::nan(""), HUGE_VAL}) {
    Eigen::MatrixXd k = K;
    k(0, 3) = bad;  // the upper triangle, which the factorisation itself never reads
    const detail::CholeskyOutcome a = detail::jittered_cholesky(k, 0.0, &policy, factor);
    EXPECT_FALSE(a.ok);
    EXPECT_EQ(a.failures, 1);
    const detail::CholeskyOutcome b = detail::jittered_cholesky(K, bad, &policy, factor);
    EXPECT_FALSE(b.ok);
    EXPECT_EQ(b.failures, 1);
  }
  const detail::CholeskyOutcome singular = detail::jittered_cholesky(Eigen::MatrixXd::Ones(4, 4), 0.0, &policy, factor);
  EXPECT_TRUE(singular.ok);
  EXPECT_GT(singular.jitter, 0.0);
  EXPECT_GT(singular.failures, 0);
}

// One posterior: a fit's beta and iK are core::full_gp_posterior's at the fitted hyperparameters,
// to the last bit without normalisation (what the trainer fits, and rebuilds on --resume), also
// when jitter was needed (the reported noise 0.5 log(sn^2 + jitter) may be an ulp off sn^2 +
// jitter after exp, but jitter is far below the kernel's diagonal, so K + noise I rounds to the
// same matrix); with normalisation the folding into raw coordinates rounds differently, within
// 1e-9 relative.
TEST(FullGpFit, PosteriorIsCoresFullGpPosteriorAtTheFittedHyperparameters) {
  const Data d = smooth_data(40, 3, 2, 45);
  const FittedGp fit = fit_gp(d.X, d.Y);
  ASSERT_EQ(fit.report.outputs[0].jitter, 0.0);
  const core::GpPosterior rebuilt = core::full_gp_posterior(d.X, d.Y, fit.posterior.hyp);
  EXPECT_TRUE(same_posterior(fit.posterior, rebuilt));

  Data dup;
  dup.X.resize(30, 3);
  dup.Y.resize(30, 2);
  dup.X << d.X.topRows(15), d.X.topRows(15);
  dup.Y << d.Y.topRows(15), d.Y.topRows(15);
  FitOptions o;
  o.fixed_noise_variance = {1e-300, 1e-300};  // K is singular: jitter is needed
  const FittedGp jittered = fit_gp(dup.X, dup.Y, o);
  ASSERT_GT(jittered.report.outputs[0].jitter, 0.0);
  EXPECT_TRUE(same_posterior(jittered.posterior, core::full_gp_posterior(dup.X, dup.Y, jittered.posterior.hyp)));

  FitOptions n;
  n.normalise_inputs = n.normalise_targets = true;
  const FittedGp normalised = fit_gp(d.X, 3.0 * d.Y, n);
  // The fit centres the targets (target_offset); so does this rebuild.
  const core::GpPosterior centred = core::full_gp_posterior(
      d.X, (3.0 * d.Y).rowwise() - normalised.posterior.target_offset.transpose(), normalised.posterior.hyp);
  for (Eigen::Index a = 0; a < 2; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const Eigen::VectorXd beta = normalised.posterior.beta.col(a);
    EXPECT_LT((beta - centred.beta.col(a)).cwiseAbs().maxCoeff(), 1e-9 * beta.cwiseAbs().maxCoeff()) << a;
    EXPECT_LT((normalised.posterior.iK[i] - centred.iK[i]).cwiseAbs().maxCoeff(),
              1e-9 * centred.iK[i].cwiseAbs().maxCoeff())
        << a;
  }
}

TEST(FullGpFit, FixedNoiseIsHonouredInRawUnits) {
  const Data d = smooth_data(40, 2, 2, 51);
  FitOptions o;
  o.normalise_targets = true;
  o.fixed_noise_variance = {0.0123, std::nullopt};
  const FittedGp fit = fit_gp(d.X, 7.0 * d.Y, o);
  ASSERT_EQ(fit.report.outputs[0].jitter, 0.0);
  EXPECT_NEAR(std::exp(2.0 * fit.posterior.hyp(3, 0)), 0.0123, 1e-14);
  EXPECT_GE(std::exp(2.0 * fit.posterior.hyp(3, 1)), 1e-6);
}

// Fitting with normalisation is the same problem as fitting pre-standardised data: the raw
// posterior must predict the de-standardised function.
TEST(FullGpFit, NormalisationFoldsIntoRawCoordinates) {
  Data d = smooth_data(50, 2, 2, 61);
  const Eigen::RowVectorXd x_mean(Eigen::RowVector2d(5.0, -300.0));
  const Eigen::RowVectorXd x_scale(Eigen::RowVector2d(100.0, 0.01));
  const Eigen::RowVectorXd y_mean(Eigen::RowVector2d(0.5, 1e3));
  const Eigen::RowVectorXd y_scale(Eigen::RowVector2d(1e-3, 40.0));
  const auto raw = [](const Eigen::MatrixXd& A, const Eigen::RowVectorXd& m, const Eigen::RowVectorXd& s) {
    return ((A.array().rowwise() * s.array()).matrix().rowwise() + m).eval();
  };
  const Eigen::MatrixXd Xr = raw(d.X, x_mean, x_scale);
  const Eigen::MatrixXd Yr = raw(d.Y, y_mean, y_scale);
  FitOptions o;
  o.normalise_inputs = o.normalise_targets = true;
  const FittedGp normalised = fit_gp(Xr, Yr, o);

  // The same standardisation by hand, then a plain fit.
  const auto standardise = [](const Eigen::MatrixXd& A) {
    const Eigen::RowVectorXd m = A.colwise().mean();
    const Eigen::RowVectorXd s = ((A.rowwise() - m).array().square().colwise().sum() / double(A.rows() - 1)).sqrt();
    return std::tuple(((A.rowwise() - m).array().rowwise() / s.array()).matrix().eval(), m, s);
  };
  const auto [Xs, xm, xs] = standardise(Xr);
  const auto [Ys, ym, ys] = standardise(Yr);
  const FittedGp manual = fit_gp(Xs, Ys);

  const Eigen::MatrixXd Xt = raw(testing::uniform_matrix(30, 2, 62, -2.0, 2.0), x_mean, x_scale);
  const PointPrediction pn = predict_points(normalised.posterior, Xt);
  const PointPrediction pm =
      predict_points(manual.posterior, ((Xt.rowwise() - xm).array().rowwise() / xs.array()).matrix());
  for (Eigen::Index a = 0; a < 2; ++a) {
    const Eigen::VectorXd mean = pm.mean.col(a) * ys(a) + Eigen::VectorXd::Constant(30, ym(a));
    EXPECT_LT((pn.mean.col(a) - mean).cwiseAbs().maxCoeff(), 1e-6 * y_scale(a)) << a;
    EXPECT_LT((pn.variance.col(a) - pm.variance.col(a) * ys(a) * ys(a)).cwiseAbs().maxCoeff(), 1e-6 * ys(a) * ys(a))
        << a;
  }
}

TEST(SparseGp, InducingAtTheTrainingInputsMatchesTheFullGp) {
  const Data d = smooth_data(40, 2, 2, 71);
  const Eigen::MatrixXd hyp = matlab_train_init(d.X, d.Y);
  const core::GpPosterior full = core::full_gp_posterior(d.X, d.Y, hyp);
  const core::GpPosterior fitc = matlab_fitc_posterior(d.X, d.Y, hyp, d.X, 1e-6);
  const Eigen::MatrixXd Xt = testing::uniform_matrix(25, 2, 72, -2.0, 2.0);
  const PointPrediction pf = predict_points(full, Xt);
  const PointPrediction ps = predict_points(fitc, Xt);
  // The ridge on K_mm is the only difference; it shrinks with the ridge.
  EXPECT_LT((pf.mean - ps.mean).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_LT((pf.variance - ps.variance).cwiseAbs().maxCoeff(), 1e-3);
  const PointPrediction pt = predict_points(matlab_fitc_posterior(d.X, d.Y, hyp, d.X, 1e-10), Xt);
  EXPECT_LT((pf.mean - pt.mean).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((pf.variance - pt.variance).cwiseAbs().maxCoeff(), 1e-6);

  // And through the fits, with the inducing inputs held at the training inputs.
  SparseFitOptions so;
  so.inducing = d.X;
  so.optimise_inducing = false;
  so.ridge = 1e-10;
  const FittedGp sparse = fit_sparse_gp(d.X, d.Y, so);
  const FittedGp dense = fit_gp(d.X, d.Y);
  for (Eigen::Index a = 0; a < 2; ++a) {
    EXPECT_NEAR(sparse.report.outputs[a].nlml, dense.report.outputs[a].nlml, 1e-4);
  }
  EXPECT_LT(
      (predict_points(sparse.posterior, Xt).mean - predict_points(dense.posterior, Xt).mean).cwiseAbs().maxCoeff(),
      1e-4);
}

TEST(SparseGp, SharedInducingInputsAreOptimised) {
  const Data d = smooth_data(150, 2, 2, 81);
  SparseFitOptions so;
  so.num_inducing = 12;
  so.base.normalise_inputs = so.base.normalise_targets = true;
  const FittedGp fit = fit_sparse_gp(d.X, d.Y, so);
  EXPECT_EQ(fit.posterior.size(), 12);
  EXPECT_EQ(fit.posterior.iK.size(), 2u);
  EXPECT_TRUE(all_finite(fit.posterior));
  SparseFitOptions fixed = so;
  fixed.optimise_inducing = false;
  const FittedGp held = fit_sparse_gp(d.X, d.Y, fixed);
  double joint = 0, hyp_only = 0;
  for (Eigen::Index a = 0; a < 2; ++a) {
    joint += fit.report.outputs[a].objective;
    hyp_only += held.report.outputs[a].objective;
  }
  EXPECT_LT(joint, hyp_only);  // moving the inducing inputs helps
  const Eigen::MatrixXd Xt = testing::uniform_matrix(40, 2, 82, -1.8, 1.8);
  const Eigen::MatrixXd truth = testing::smooth_targets(Xt, 2, 181, 0.0);
  EXPECT_LT((predict_points(fit.posterior, Xt).mean - truth).cwiseAbs().maxCoeff(), 0.15);
}

TEST(Determinism, SameSeedSameBytesAnyThreadCount) {
  const Data d = smooth_data(120, 3, 3, 91);
  SparseFitOptions so;
  so.num_inducing = 15;
  so.base.seed = 7;
  so.base.restarts = 1;
  so.base.max_iterations = 40;
  so.base.threads = 2;
  const FittedGp a = fit_sparse_gp(d.X, d.Y, so);
  const FittedGp b = fit_sparse_gp(d.X, d.Y, so);
  EXPECT_TRUE(same_posterior(a.posterior, b.posterior));
  so.base.threads = 1;
  EXPECT_TRUE(same_posterior(a.posterior, fit_sparse_gp(d.X, d.Y, so).posterior));
  so.base.seed = 8;
  EXPECT_FALSE(same_posterior(a.posterior, fit_sparse_gp(d.X, d.Y, so).posterior));

  FitOptions o;
  o.seed = 3;
  o.restarts = 2;
  o.threads = 2;
  const FittedGp f1 = fit_gp(d.X, d.Y, o);
  o.threads = 1;
  EXPECT_TRUE(same_posterior(f1.posterior, fit_gp(d.X, d.Y, o).posterior));
}

}  // namespace
}  // namespace safepilco::gp
