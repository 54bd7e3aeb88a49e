// Google Benchmark of GP fitting: one nlml+gradient evaluation and complete MAP fits, full GP
// (n = 300, 1000) and FITC (n = 5000, M = 200), on a swimmer-size problem (10 inputs).
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include "fitc.h"
#include "full_gp.h"
#include "safepilco/envs/random.h"
#include "safepilco/gp/fit.h"

namespace safepilco::gp {
namespace {

constexpr Eigen::Index kInputs = 10;

Eigen::MatrixXd uniform(Eigen::Index rows, Eigen::Index cols, unsigned seed) {
  envs::Rng rng(seed);
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m(i) = rng.uniform(-2.0, 2.0);
  return m;
}

// Smooth dynamics-like targets: E outputs, each a different sine of a random projection.
Eigen::MatrixXd targets(const Eigen::MatrixXd& X, Eigen::Index E) {
  const Eigen::MatrixXd A = uniform(X.cols(), E, 99) * 0.5;
  return (X * A).array().sin().matrix() + 0.01 * uniform(X.rows(), E, 98);
}

Eigen::VectorXd log_hyp() {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(kInputs + 2);
  h(kInputs + 1) = -2.0;
  return h;
}

void BM_FullNlmlGradient(benchmark::State& state) {
  const Eigen::MatrixXd X = uniform(state.range(0), kInputs, 1);
  const Eigen::VectorXd y = targets(X, 1).col(0);
  const Eigen::VectorXd h = log_hyp();
  const JitterPolicy jitter;
  detail::FullGpWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(detail::full_gp_nlml(X, y, h, &jitter, true, ws).nlml);
}
BENCHMARK(BM_FullNlmlGradient)->Arg(300)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_FitcNlmlGradient(benchmark::State& state) {
  const Eigen::MatrixXd X = uniform(state.range(0), kInputs, 1);
  const Eigen::VectorXd y = targets(X, 1).col(0);
  const Eigen::MatrixXd Z = uniform(state.range(1), kInputs, 2);
  const Eigen::VectorXd h = log_hyp();
  const JitterPolicy jitter;
  detail::FitcWorkspace ws;
  for (auto _ : state) {
    benchmark::DoNotOptimize(detail::fitc_nlml(X, y, Z, h, 1e-6, &jitter, true, true, ws).nlml);
  }
}
BENCHMARK(BM_FitcNlmlGradient)->Args({5000, 200})->Unit(benchmark::kMillisecond);

// Complete fits, E = 8 outputs, 1 + 1 restarts, both cores. CPU time is the whole process's.
void BM_FitFullGp(benchmark::State& state) {
  const Eigen::MatrixXd X = uniform(state.range(0), kInputs, 1);
  const Eigen::MatrixXd Y = targets(X, 8);
  FitOptions o;
  o.normalise_inputs = o.normalise_targets = true;
  for (auto _ : state) {
    const FittedGp fit = fit_gp(X, Y, o);
    int evaluations = 0;
    for (const auto& r : fit.report.outputs) evaluations += r.evaluations;
    state.counters["evaluations"] = evaluations;
  }
}
BENCHMARK(BM_FitFullGp)
    ->Arg(300)
    ->Arg(1000)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_FitSparseGp(benchmark::State& state) {
  const Eigen::MatrixXd X = uniform(state.range(0), kInputs, 1);
  const Eigen::MatrixXd Y = targets(X, 8);
  SparseFitOptions o;
  o.num_inducing = state.range(1);
  o.base.normalise_inputs = o.base.normalise_targets = true;
  o.optimise_inducing = state.range(2) != 0;
  for (auto _ : state) {
    const FittedGp fit = fit_sparse_gp(X, Y, o);
    state.counters["evaluations"] = fit.report.outputs[0].evaluations;
  }
}
BENCHMARK(BM_FitSparseGp)
    ->Args({5000, 200, 0})
    ->Args({5000, 200, 1})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace safepilco::gp

BENCHMARK_MAIN();
