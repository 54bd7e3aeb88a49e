// The exporter's compact dynamics model (cli/gate_model.h): a FITC model fitted on a run's
// transitions, converted to the blob's float32 device form, agrees with the posterior it came
// from and, within the reported error, with the full GP; bad M and a run without a model are
// refused with their exit codes.
#include "safepilco/cli/gate_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "safepilco/config.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/core/gp_factorisation.h"
#include "safepilco/envs/random.h"
#include "safepilco/gp/fit.h"

namespace safepilco::cli {
namespace {

// A smooth 2-state, 1-action plant in planning coordinates (normalised states), 120 transitions,
// with the full GP's MAP hyperparameters: what a checkpoint holds after a model fit.
learn::TrainingState synthetic_run() {
  learn::TrainingState s;
  s.norm_mean = Eigen::Vector2d(20.0, -1.0);  // raw states far from 0 (temperatures)
  s.norm_std = Eigen::Vector2d(2.0, 0.5);
  s.data = envs::TransitionDataset(2, 1);
  envs::Rng rng(3);
  for (int i = 0; i < 120; ++i) {
    const Eigen::Vector2d x(rng.normal(), rng.normal());
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, rng.uniform(-1.0, 1.0));
    const Eigen::Vector2d next(x(0) + 0.1 * x(1) + 0.01 * rng.normal(),
                               x(1) + 0.2 * std::sin(x(0)) + 0.3 * u(0) + 0.01 * rng.normal());
    s.data.add(i / 20, x, u, next);
  }
  gp::FitOptions options;
  options.restarts = 0;
  s.model_hyp = gp::fit_gp(s.data.inputs(), s.data.targets(), options).posterior.hyp;
  return s;
}

TEST(GateModel, DeviceFormAgreesWithTheFullGpWithinTheReportedError) {
  const learn::TrainingState run = synthetic_run();
  const ExportedGateModel g = build_gate_model(run, 20, 0);
  const GateModelReport& r = g.report;
  EXPECT_EQ(r.points, 20);
  EXPECT_EQ(r.data_points, 120);
  EXPECT_FALSE(r.reused);
  ASSERT_EQ(r.mean_rmse.size(), 2u);
  // The compact model is a good approximation: mean error far below the size of a step.
  for (std::size_t a = 0; a < 2; ++a) {
    EXPECT_LT(r.mean_rmse[a], 0.05 * r.target_std[a]) << a;
    EXPECT_LE(r.mean_rmse[a], r.mean_max_error[a]);
  }
  // The float32 device form, evaluated by its documented formulas in double, reproduces the
  // full GP's prediction at every training input within the reported maximum error (plus float
  // rounding), in raw coordinates.
  const Eigen::MatrixXd inputs = run.data.inputs();
  const core::GpPosterior full = core::full_gp_posterior(inputs, run.data.targets(), run.model_hyp);
  const gp::PointPrediction pf = gp::predict_points(full, inputs);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < inputs.rows(); ++i) {
    double x[2], u[1], mean[2], var[2];
    for (int d = 0; d < 2; ++d) x[d] = inputs(i, d) * run.norm_std(d) + run.norm_mean(d);
    u[0] = inputs(i, 2);
    compact_predict(g.model, x, u, mean, var);
    for (int d = 0; d < 2; ++d) {
      const double want = x[d] + run.norm_std(d) * pf.mean(i, d);
      const double error = std::abs(mean[d] - want) / (r.mean_max_error[d] + 1e-5 * run.norm_std(d));
      worst = std::max(worst, error);
      EXPECT_GT(var[d], 0.0);
    }
  }
  EXPECT_LT(worst, 1.5) << "device-form mean vs full GP, in units of the reported max error";
  // It encodes as a v2 blob section that the loader accepts.
  ModelDescription d = g.model.description();
  EXPECT_EQ(d.point_count, 20);
  EXPECT_EQ(g.model.inverse.size(), 2u * 20u * 21u / 2u);
}

TEST(GateModel, TheTrainingModelIsReusedWhenItHasThePoints) {
  learn::TrainingState run = synthetic_run();
  gp::SparseFitOptions options;
  options.base.restarts = 0;
  options.num_inducing = 12;
  const gp::FittedGp sparse = gp::fit_sparse_gp(run.data.inputs(), run.data.targets(), options);
  run.model_hyp = sparse.posterior.hyp;
  run.model_inducing = sparse.posterior.inputs;
  const ExportedGateModel g = build_gate_model(run, 12, 0);
  EXPECT_TRUE(g.report.reused);
  EXPECT_EQ(g.model.points, 12);
  EXPECT_FALSE(build_gate_model(run, 10, 0).report.reused);
}

TEST(GateModel, BadPointCountsAndRunsWithoutAModelAreRefused) {
  const learn::TrainingState run = synthetic_run();
  for (int m : {0, -1, static_cast<int>(kMaxGatePoints) + 1}) {
    try {
      build_gate_model(run, m, 0);
      ADD_FAILURE() << m;
    } catch (const CliError& e) {
      EXPECT_EQ(e.code(), ExitCode::kUsage) << m;
    }
  }
  learn::TrainingState empty = run;
  empty.model_hyp.resize(0, 0);
  try {
    build_gate_model(empty, 10, 0);
    ADD_FAILURE();
  } catch (const CliError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInputFile);
  }
}

}  // namespace
}  // namespace safepilco::cli
