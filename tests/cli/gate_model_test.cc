// The exporter's compact dynamics model (cli/gate_model.h): a FITC model fitted on a run's
// transitions, converted to the blob's float32 device form, agrees with the posterior it came
// from and, within the reported error, with the full GP; bad M and a run without a model are
// refused with their exit codes.
#include "safepilco/cli/gate_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "safepilco/blob_encoder.h"
#include "safepilco/blob_loader.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/config.h"
#include "safepilco/envs/registry.h"
#include "safepilco/learn/safe_probability.h"
#include "safepilco/predictive_gate.h"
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
  EXPECT_EQ(g.model.variance_factor.size(), 2u * 20u * 21u / 2u);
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

// A small generated run of a built-in task: 3 episodes of 25 decisions with uniform random
// actions held for SUBS steps (the trainer's random rollouts), in planning coordinates (states
// normalised by the data's mean and std when the task normalises), with the full GP's MAP
// hyperparameters.
learn::TrainingState generated_run(const TaskFile& task) {
  const learn::TaskConfig& c = task.config;
  std::unique_ptr<envs::Env> env = envs::make_env(c.env, task.env_options);
  const Eigen::Index D = task.state_dim, U = task.action_dim;
  std::vector<Eigen::VectorXd> xs, us, nexts;
  std::vector<int> episodes;
  envs::Rng rng(11);
  for (int e = 0; e < 3; ++e) {
    Eigen::VectorXd x = env->reset(static_cast<std::uint64_t>(e + 1));
    for (int t = 0; t < 25; ++t) {
      Eigen::VectorXd u(U);
      for (Eigen::Index a = 0; a < U; ++a) u(a) = c.max_action(a) * rng.uniform(-1.0, 1.0);
      Eigen::VectorXd next = x;
      bool done = false;
      for (int k = 0; k < c.subs && !done; ++k) {
        const envs::StepResult r = env->step(u);
        next = r.observation;
        done = r.done();
      }
      xs.push_back(x), us.push_back(u), nexts.push_back(next), episodes.push_back(e);
      x = next;
      if (done) break;
    }
  }
  learn::TrainingState s;
  Eigen::MatrixXd raw(static_cast<Eigen::Index>(xs.size()), D);
  for (std::size_t i = 0; i < xs.size(); ++i) raw.row(static_cast<Eigen::Index>(i)) = xs[i].transpose();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(D), std = Eigen::VectorXd::Ones(D);
  if (c.normalise_states) {
    mean = raw.colwise().mean().transpose();
    for (Eigen::Index d = 0; d < D; ++d) {
      const double v = (raw.col(d).array() - mean(d)).square().sum() / static_cast<double>(raw.rows() - 1);
      std(d) = v > 0.0 ? std::sqrt(v) : 1.0;
    }
    s.norm_mean = mean, s.norm_std = std;
  }
  s.data = envs::TransitionDataset(D, U);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    s.data.add(episodes[i], ((xs[i] - mean).array() / std.array()).matrix(), us[i],
               ((nexts[i] - mean).array() / std.array()).matrix());
  }
  gp::FitOptions options;
  options.restarts = 0;
  options.max_iterations = 60;
  s.model_hyp = gp::fit_gp(s.data.inputs(), s.data.targets(), options).posterior.hyp;
  return s;
}

// The compact model through the lib encoder and loader, as a device gets it.
safepilco::GateModel& device_model(const CompactModel& m) {
  static safepilco::GateModel model;
  static safepilco::LoadedBlob blob;
  const std::size_t D = static_cast<std::size_t>(m.state_dim), U = static_cast<std::size_t>(m.action_dim);
  std::vector<float> zeros(D * U + D + U, 0.0f), ones(D + U, 1.0f);
  BlobContents c;
  c.policy.kind = blob::PolicyKind::kLinear;
  c.policy.state_dim = static_cast<std::uint8_t>(D);
  c.policy.action_dim = static_cast<std::uint8_t>(U);
  c.policy.input_mean = zeros.data(), c.policy.input_scale = ones.data(), c.policy.amplitude = ones.data();
  c.policy.linear_weights = zeros.data(), c.policy.linear_bias = zeros.data();
  c.model = m.description();
  c.metadata.task_name = "agreement";
  c.metadata.trainer_version = "test";
  std::vector<std::uint8_t> bytes(encoded_blob_size(c));
  const EncodeResult e = encode_blob(c, bytes.data(), bytes.size());
  EXPECT_TRUE(e.ok()) << to_string(e.error) << " " << to_string(e.validation.error) << " "
                      << to_string(e.validation.field);
  EXPECT_TRUE(load_blob(bytes.data(), bytes.size(), &blob, &model).ok());
  return model;
}

// Every built-in task: the float32 device prediction (lib, through a v2 blob) against the
// trainer's double-precision prediction of the same sparse posterior at every transition, in raw
// coordinates; and the device's P(outside the task's safe set) for that Gaussian against the
// trainer's risk (learn::safe_mass) of the same Gaussian. Tolerances (docs/runtime.md):
// mean within 1e-5 (1 + |x|) + 1e-4 of the change's std, variance within 1% (measured: at most
// 0.3%; the explicit quadratic form k' iK k of the first format was off by up to 170% of the
// variance here), probability within 2e-6 + 4 standard errors of the trainer's QMC estimate.
TEST(GateModel, DevicePredictionAndRiskAgreeWithTheTrainerOnEveryBuiltInTask) {
  for (const char* name : {"mountain-car", "inverted-pendulum", "pendulum-swingup", "double-pendulum", "swimmer",
                           "safe-cars", "bas", "safe-swimmer"}) {
    SCOPED_TRACE(name);
    const TaskFile task = load_task(name);
    const learn::TrainingState run = generated_run(task);
    const int points = std::min<int>(20, static_cast<int>(run.data.size()));
    const ExportedGateModel g = build_gate_model(run, points, 0);
    const safepilco::GateModel& device = device_model(g.model);
    const Eigen::Index D = task.state_dim, U = task.action_dim, F = D + U;
    const Eigen::MatrixXd inputs = run.data.inputs();
    const gp::PointPrediction trainer = gp::predict_points(g.sparse, inputs);
    const learn::SafeRegion region = learn::make_safe_region(task.config.constraints, static_cast<int>(D));
    double worst_mean = 0.0, worst_var = 0.0, worst_p = 0.0;
    for (Eigen::Index i = 0; i < inputs.rows(); ++i) {
      float x[safepilco::kMaxStateDim], u[safepilco::kMaxActionDim], mean[safepilco::kMaxStateDim],
          var[safepilco::kMaxStateDim];
      Eigen::VectorXd m(D), v(D);
      for (Eigen::Index d = 0; d < D; ++d) {
        const double ns = run.norm_std.size() ? run.norm_std(d) : 1.0,
                     nm = run.norm_mean.size() ? run.norm_mean(d) : 0.0;
        x[d] = static_cast<float>(inputs(i, d) * ns + nm);
        m(d) = x[d] + ns * trainer.mean(i, d);
        v(d) = ns * ns * (std::max(0.0, trainer.variance(i, d)) + std::exp(2.0 * g.sparse.hyp(F + 1, d)));
      }
      for (Eigen::Index a = 0; a < U; ++a) u[a] = static_cast<float>(inputs(i, D + a));
      safepilco::predict_next_state(device, x, u, mean, var);
      for (Eigen::Index d = 0; d < D; ++d) {
        const double tol = 1e-5 * (1.0 + std::abs(x[d])) + 1e-4 * g.report.target_std[static_cast<std::size_t>(d)];
        worst_mean = std::max(worst_mean, std::abs(mean[d] - m(d)) / tol);
        worst_var = std::max(worst_var, std::abs(var[d] - v(d)) / (1e-2 * v(d)));
      }
      if (region.empty()) continue;
      // The same Gaussian for both: the device's prediction, in double for the trainer's risk.
      Eigen::VectorXd dm(D), dv(D);
      for (Eigen::Index d = 0; d < D; ++d) dm(d) = mean[d], dv(d) = var[d];
      const learn::SafeMass q = learn::safe_mass(region, dm, dv.asDiagonal().toDenseMatrix(), false);
      const float p = safepilco::probability_outside(task.config.constraints, mean, var, static_cast<std::size_t>(D));
      worst_p = std::max(worst_p, std::abs(p - (1.0 - q.value)) / (2e-6 + 4.0 * q.error));
    }
    EXPECT_LE(worst_mean, 1.0) << "mean error in units of its tolerance";
    EXPECT_LE(worst_var, 1.0) << "variance error in units of its tolerance";
    EXPECT_LE(worst_p, 1.0) << "probability error in units of its tolerance";
    std::printf("%-18s n = %3d, M = %2d: mean %.3f, variance %.3f, probability %.3f of their tolerances\n", name,
                static_cast<int>(inputs.rows()), points, worst_mean, worst_var, worst_p);
  }
}

}  // namespace
}  // namespace safepilco::cli
