// Trainer numerical core on the Octave timing problem (bench_D10_E8_n300_H15.json: dynamics GP
// D = 10, E = 8, n = 300; H = 15; RBF policy with 30 centres, 320 parameters), plus scaling in n
// and a FITC sparse GP. host_tools/bench/compare-octave times MATLAB PILCO's value.m under
// Octave beside BM_ObjectiveRbf on the same machine. The last argument of every benchmark is the
// number of OpenMP threads.
#include <benchmark/benchmark.h>
#include <hwy/targets.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include <cstdio>
#include <string_view>

#include "safepilco/core/core.h"
#include "safepilco/envs/random.h"
#include "safepilco/gp/matlab_gp.h"
#include "safepilco/refcheck/reference_file.h"

namespace {

using namespace safepilco;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

void set_threads(int64_t threads) {
#ifdef _OPENMP
  omp_set_num_threads(static_cast<int>(threads));
#else
  (void)threads;
#endif
}

struct Problem {
  MatrixXd inputs, targets, hyp;
  VectorXd m, m0;
  MatrixXd s, S0;
  refcheck::ReferenceFile file;
};

const Problem& problem() {
  static const Problem p = [] {
    Problem q;
    q.file = refcheck::ReferenceFile::load(SAFEPILCO_BENCH_PROBLEM);
    const refcheck::RefNode d = q.file.data();
    q.inputs = d["inputs"].matrix();
    q.targets = d["targets"].matrix();
    q.hyp = d["hyp"].matrix();
    q.m = d["m"].vector();
    q.s = d["s"].matrix();
    q.m0 = d["m0"].vector();
    q.S0 = d["S0"].matrix();
    return q;
  }();
  return p;
}

// The bench problem's dynamics GP (gp0.m's factorisation), built once, outside every timing.
const core::GpPosterior& problem_model() {
  static const core::GpPosterior gp = core::full_gp_posterior(problem().inputs, problem().targets, problem().hyp);
  return gp;
}

std::unique_ptr<core::PolicyBlock> rbf_policy() {
  const refcheck::RefNode p = problem().file.data()["rbf"];
  const MatrixXd inputs = p["inputs"].matrix();
  return std::make_unique<core::SquashedPolicyBlock>(
      std::make_unique<core::RbfPolicyBlock>(inputs, p["targets"].matrix(), p["hyp"].matrix().topRows(inputs.cols())),
      p["maxU"].vector());
}

std::unique_ptr<core::PolicyBlock> linear_policy() {
  const refcheck::RefNode p = problem().file.data()["lin"];
  return std::make_unique<core::SquashedPolicyBlock>(
      std::make_unique<core::LinearPolicyBlock>(p["w"].matrix(), p["b"].vector()), p["maxU"].vector());
}

void BM_Gp0(benchmark::State& state) {
  set_threads(state.range(0));
  const Problem& p = problem();
  const core::GpPosterior& gp = problem_model();
  const core::GpMomentMatcher mm(gp, core::GpMomentKind::kFull);
  for (auto _ : state) benchmark::DoNotOptimize(mm.forward(p.m, p.s, nullptr));
}

// gp0 plus one reverse pass (what the objective gradient needs per step: adjoints of M, S, V in,
// adjoints of m, s out).
void BM_Gp0Reverse(benchmark::State& state) {
  set_threads(state.range(0));
  const Problem& p = problem();
  const core::GpPosterior& gp = problem_model();
  const core::GpMomentMatcher mm(gp, core::GpMomentKind::kFull);
  const Index D = p.m.size(), E = gp.output_dim();
  const VectorXd dM = VectorXd::Ones(E);
  const MatrixXd dS = MatrixXd::Ones(E, E), dV = MatrixXd::Ones(D, E);
  core::GpMomentTape tape;
  for (auto _ : state) {
    mm.forward(p.m, p.s, &tape);
    VectorXd dm = VectorXd::Zero(D);
    MatrixXd ds = MatrixXd::Zero(D, D);
    mm.backward(tape, dM, dS, dV, dm, ds, nullptr);
    benchmark::DoNotOptimize(dm.data());
  }
}

// MATLAB gp0d's nine outputs as dense Jacobians, one reverse pass per output element (152).
void BM_Gp0dFullJacobians(benchmark::State& state) {
  set_threads(state.range(0));
  const Problem& p = problem();
  const core::GpPosterior& gp = problem_model();
  const core::GpMomentMatcher mm(gp, core::GpMomentKind::kFull);
  const Index D = p.m.size(), E = gp.output_dim();
  core::GpMomentTape tape;
  for (auto _ : state) {
    mm.forward(p.m, p.s, &tape);
    const core::BlockJacobians J =
        core::block_jacobians({{E, 1}, {E, E}, {D, E}}, [&](const std::vector<MatrixXd>& adj) {
          core::BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd()};
          mm.backward(tape, adj[0].reshaped(), adj[1], adj[2], g.dm, g.ds, nullptr);
          return g;
        });
    benchmark::DoNotOptimize(J.dm[0].data());
  }
}

// value.m: J = sum_{t=1..H} E[lossSat(x_t)], with or without dJ/dtheta.
void run_objective(benchmark::State& state, const core::GpPosterior& gp, core::PolicyBlock& policy, bool gradient) {
  const Problem& p = problem();
  const refcheck::RefNode d = p.file.data();
  const core::Propagator prop(gp, policy, core::PlantStructure::all_delta(p.m0.size()));
  const core::SaturatingCost cost(d["cost"]["W"].matrix(), d["cost"]["z"].vector());
  core::Objective obj(prop, cost, core::ObjectiveOptions{15, 1.0, core::ScoredSteps::kMatlab});
  for (auto _ : state) {
    const core::ObjectiveValue v = obj.evaluate(p.m0, p.S0, gradient);
    benchmark::DoNotOptimize(v.value);
  }
}

void BM_ObjectiveRbf(benchmark::State& state) {
  set_threads(state.range(1));
  auto policy = rbf_policy();
  run_objective(state, problem_model(), *policy, state.range(0) != 0);
}

void BM_ObjectiveLinear(benchmark::State& state) {
  set_threads(state.range(1));
  auto policy = linear_policy();
  run_objective(state, problem_model(), *policy, state.range(0) != 0);
}

// A synthetic dynamics data set of the bench problem's shape and scale with n points (the bench
// hyperparameters; inputs drawn around the bench inputs' mean and spread, smooth targets).
std::pair<MatrixXd, MatrixXd> synthetic_data(Index n) {
  const Problem& p = problem();
  envs::Rng rng(2027);
  const VectorXd mean = p.inputs.colwise().mean();
  const VectorXd sd = ((p.inputs.rowwise() - mean.transpose()).cwiseAbs2().colwise().mean()).cwiseSqrt();
  MatrixXd X(n, p.inputs.cols());
  for (Index i = 0; i < X.size(); ++i) X(i) = rng.normal();
  X = (X * sd.asDiagonal()).rowwise() + mean.transpose();
  MatrixXd A(p.inputs.cols(), p.targets.cols());
  for (Index i = 0; i < A.size(); ++i) A(i) = 0.3 * rng.normal();
  MatrixXd Y = 0.1 * ((X.rowwise() - mean.transpose()) * A).array().sin().matrix();
  for (Index i = 0; i < Y.size(); ++i) Y(i) += 0.01 * rng.normal();
  return {X, Y};
}

void BM_ObjectiveRbfScalingN(benchmark::State& state) {
  set_threads(state.range(1));
  const auto [X, Y] = synthetic_data(state.range(0));
  const core::GpPosterior gp = core::full_gp_posterior(X, Y, problem().hyp);
  auto policy = rbf_policy();
  run_objective(state, gp, *policy, true);
}

// FITC with M inducing inputs (a random subset of the data) on n points; the
// factorisation is done once per policy optimisation and is not timed.
void BM_ObjectiveRbfSparse(benchmark::State& state) {
  set_threads(state.range(2));
  const Index n = state.range(0), M = state.range(1);
  const auto [X, Y] = synthetic_data(n);
  const MatrixXd induce = X.topRows(M);
  const core::GpPosterior gp = gp::matlab_fitc_posterior(X, Y, problem().hyp, induce);
  auto policy = rbf_policy();
  run_objective(state, gp, *policy, true);
}

// Arguments: (gradient?, threads) or (n, threads) or (n, M, threads).
BENCHMARK(BM_Gp0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Gp0Reverse)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Gp0dFullJacobians)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ObjectiveRbf)->Args({1, 1})->Args({1, 2})->Args({0, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ObjectiveLinear)->Args({1, 2})->Args({0, 2})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ObjectiveRbfScalingN)
    ->Args({100, 2})
    ->Args({300, 2})
    ->Args({1000, 2})
    ->Args({3000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ObjectiveRbfSparse)
    ->Args({5000, 50, 2})
    ->Args({5000, 200, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// --instruction_set=NAME (AVX3, AVX2, SSE4, SCALAR): the kernel runs with at most that
// instruction set, to measure on one CPU what the run-time choice gains. Removed from argv.
bool cap_instruction_set(int* argc, char** argv) {
  constexpr std::string_view kFlag = "--instruction_set=";
  for (int i = 1; i < *argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.substr(0, kFlag.size()) != kFlag) continue;
    const std::string_view name = arg.substr(kFlag.size());
    int64_t bit = 1;
    while (bit != 0 && name != hwy::TargetName(bit)) bit = static_cast<int64_t>(static_cast<uint64_t>(bit) << 1);
    if (bit == 0) {
      std::fprintf(stderr, "unknown instruction set '%.*s'\n", static_cast<int>(name.size()), name.data());
      return false;
    }
    hwy::DisableTargets(bit - 1);  // on x86 a lower bit is a better target
    for (int j = i; j + 1 < *argc; ++j) argv[j] = argv[j + 1];
    --*argc;
    return true;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (!cap_instruction_set(&argc, argv)) return 1;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // Which of the kernel's compiled instruction sets this CPU ran (docs/BENCHMARKS.md).
  benchmark::AddCustomContext("vector_instruction_set", safepilco::core::moment_matching_instruction_set());
  benchmark::AddCustomContext("dense_instruction_set", safepilco::core::dense_instruction_set());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
