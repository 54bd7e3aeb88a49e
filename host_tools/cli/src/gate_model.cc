#include "safepilco/cli/gate_model.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "safepilco/cli/exit_code.h"
#include "safepilco/config.h"
#include "safepilco/core/gp_factorisation.h"
#include "safepilco/gp/fit.h"
#include "safepilco/gp/matlab_gp.h"

namespace safepilco::cli {
namespace {

// The loader's bounds on a scale (blob_layout.h): a value the conversion makes smaller (a noise
// variance far below the signal's) is raised to the smallest one the device accepts.
constexpr double kMinScale = 1e-9;

// The compact model's ridge on K_mm, relative to each output's signal variance (float32).
constexpr double kFloatRidge = 1e-3;

float to_float_scale(double v) { return static_cast<float>(v < kMinScale ? kMinScale : v); }

// The FITC posterior on shared inducing inputs with a ridge of kFloatRidge * sf2_a on each
// output's K_mm: iK = K_mm^-1 - (...)^-1 has entries up to about 1 / ridge (in units of sf2), its
// factor G about their square root, and float32 keeps |G' k|^2 accurate only when they are
// moderate (gp1.m's 1e-6 is for double).
core::GpPosterior float_conditioned(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets,
                                    const Eigen::MatrixXd& hyp, const Eigen::MatrixXd& inducing, double ridge) {
  const Eigen::Index F = inputs.cols(), E = targets.cols();
  core::GpPosterior out;
  out.inputs = inducing;
  out.hyp = hyp;
  out.beta.resize(inducing.rows(), E);
  out.target_offset = Eigen::VectorXd::Zero(E);
  for (Eigen::Index a = 0; a < E; ++a) {
    const double sf2 = std::exp(2.0 * hyp(F, a));
    const core::GpPosterior one = gp::matlab_fitc_posterior(inputs, targets.col(a), hyp.col(a), inducing, ridge * sf2);
    out.beta.col(a) = one.beta.col(0);
    out.iK.push_back(one.iK[0]);
    out.target_offset(a) = one.target_offset.size() ? one.target_offset(0) : 0.0;
  }
  return out;
}

// G with G G' = iK (lower, positive diagonal). iK = K_mm^-1 - (K_mm + K_mn Lambda^-1 K_nm)^-1 is
// positive semi-definite, singular along inducing directions the data does not inform, so the
// factorisation gets the smallest jitter that works: it adds at most jitter * M to k' iK k
// (k_i <= sf2 = 1), far below float32's resolution of the variance.
Eigen::MatrixXd variance_factor(const Eigen::MatrixXd& iK, Eigen::Index output) {
  const Eigen::MatrixXd sym = 0.5 * (iK + iK.transpose());  // the two triangles agree only to rounding
  const Eigen::Index M = sym.rows();
  for (double jitter = 1e-10; jitter <= 1e-6; jitter *= 10.0) {
    const Eigen::LLT<Eigen::MatrixXd> llt(sym + jitter * Eigen::MatrixXd::Identity(M, M));
    if (llt.info() != Eigen::Success) continue;
    Eigen::MatrixXd G = llt.matrixL();
    if (G.allFinite() && (G.diagonal().array() >= kMinScale).all()) return G;
  }
  throw CliError(ExitCode::kInternal,
                 fmt::format("gate model: iK of output {} is not positive semi-definite (its Cholesky factor "
                             "failed with a jitter of up to 1e-6)",
                             output));
}

}  // namespace

ModelDescription CompactModel::description() const {
  ModelDescription d;
  d.point_count = static_cast<std::uint16_t>(points);
  d.input_mean = input_mean.data();
  d.input_scale = input_scale.data();
  d.target_mean = target_mean.data();
  d.target_scale = target_scale.data();
  d.inducing = inducing.data();
  d.lengthscales = lengthscales.data();
  d.signal_variance = signal_variance.data();
  d.noise_variance = noise_variance.data();
  d.beta = beta.data();
  d.variance_factor = variance_factor.data();
  return d;
}

// Planning inputs p = ([x, u] - pm) ./ ps with pm = [norm_mean, 0], ps = [norm_std, 1]; the device
// standardises once more, q = (p - c) ./ s with the data's column mean c and std s, so
// input_mean = pm + ps c and input_scale = ps s; lengthscales and inducing inputs follow q.
// Targets: x_{t+1} - x_t = norm_std_a (offset_a + k_a' beta_a) in raw units, with k_a = sf2_a k~_a.
// The device keeps sf2 = 1: target_scale_a = norm_std_a sqrt(sf2_a), beta' = sqrt(sf2_a) beta,
// iK' = sf2_a iK (stored as its factor G_a G_a' = iK'), sn2' = sn2_a / sf2_a (docs/blob-format.md's formulas then give
// the raw values).
CompactModel compact_model(const core::GpPosterior& sparse, const Eigen::VectorXd& norm_mean,
                           const Eigen::VectorXd& norm_std, const Eigen::MatrixXd& data_inputs) {
  const Eigen::Index F = sparse.input_dim(), E = sparse.output_dim(), M = sparse.size();
  const Eigen::Index D = E, U = F - E;
  CompactModel out;
  out.state_dim = static_cast<int>(D);
  out.action_dim = static_cast<int>(U);
  out.points = static_cast<int>(M);
  const bool normalised = norm_mean.size() == D;
  const Eigen::RowVectorXd c = data_inputs.colwise().mean();
  Eigen::RowVectorXd s(F);
  for (Eigen::Index f = 0; f < F; ++f) {
    const double var = data_inputs.rows() > 1 ? (data_inputs.col(f).array() - c(f)).square().sum() /
                                                    static_cast<double>(data_inputs.rows() - 1)
                                              : 0.0;
    s(f) = var > 0.0 ? std::sqrt(var) : 1.0;
  }
  for (Eigen::Index f = 0; f < F; ++f) {
    const double pm = normalised && f < D ? norm_mean(f) : 0.0, ps = normalised && f < D ? norm_std(f) : 1.0;
    out.input_mean.push_back(static_cast<float>(pm + ps * c(f)));
    out.input_scale.push_back(to_float_scale(ps * s(f)));
  }
  for (Eigen::Index i = 0; i < M; ++i) {
    for (Eigen::Index f = 0; f < F; ++f)
      out.inducing.push_back(static_cast<float>((sparse.inputs(i, f) - c(f)) / s(f)));
  }
  for (Eigen::Index a = 0; a < E; ++a) {
    const double ns = normalised ? norm_std(a) : 1.0;
    const double sf2 = std::exp(2.0 * sparse.hyp(F, a)), sn2 = std::exp(2.0 * sparse.hyp(F + 1, a));
    const double offset = sparse.target_offset.size() == E ? sparse.target_offset(a) : 0.0;
    for (Eigen::Index f = 0; f < F; ++f) out.lengthscales.push_back(to_float_scale(std::exp(sparse.hyp(f, a)) / s(f)));
    out.target_mean.push_back(static_cast<float>(ns * offset));
    out.target_scale.push_back(to_float_scale(ns * std::sqrt(sf2)));
    out.signal_variance.push_back(1.0f);
    out.noise_variance.push_back(to_float_scale(sn2 / sf2));
    for (Eigen::Index i = 0; i < M; ++i) out.beta.push_back(static_cast<float>(std::sqrt(sf2) * sparse.beta(i, a)));
    const Eigen::MatrixXd G = variance_factor(sparse.iK[static_cast<std::size_t>(a)] * sf2, a);
    for (Eigen::Index j = 0; j < M; ++j) {  // packed by columns, the diagonal first
      for (Eigen::Index i = j; i < M; ++i) out.variance_factor.push_back(static_cast<float>(G(i, j)));
    }
  }
  return out;
}

void compact_predict(const CompactModel& m, const double* x, const double* u, double* mean, double* variance) {
  const std::size_t D = static_cast<std::size_t>(m.state_dim), F = D + static_cast<std::size_t>(m.action_dim),
                    M = static_cast<std::size_t>(m.points), P = M * (M + 1) / 2;
  std::vector<double> z(F), k(M);
  for (std::size_t f = 0; f < F; ++f) z[f] = ((f < D ? x[f] : u[f - D]) - m.input_mean[f]) / m.input_scale[f];
  for (std::size_t a = 0; a < D; ++a) {
    double mk = 0.0;
    for (std::size_t i = 0; i < M; ++i) {
      double maha = 0.0;
      for (std::size_t f = 0; f < F; ++f) {
        const double t = (z[f] - m.inducing[i * F + f]) / m.lengthscales[a * F + f];
        maha += t * t;
      }
      k[i] = double{m.signal_variance[a]} * std::exp(-0.5 * maha);
      mk += double{m.beta[a * M + i]} * k[i];
    }
    const float* column = m.variance_factor.data() + a * P;  // G by columns: |G' k|^2
    double quad = 0.0;
    for (std::size_t j = 0; j < M; ++j) {
      double y = 0.0;
      for (std::size_t i = j; i < M; ++i) y += double{column[i - j]} * k[i];
      quad += y * y;
      column += M - j;
    }
    const double latent = std::max(0.0, double{m.signal_variance[a]} - quad);
    mean[a] = x[a] + m.target_mean[a] + double{m.target_scale[a]} * mk;
    variance[a] = double{m.target_scale[a]} * m.target_scale[a] * (latent + m.noise_variance[a]);
  }
}

nlohmann::json GateModelReport::json() const {
  return {{"points", points},        {"data_points", data_points},       {"reused_training_model", reused},
          {"mean_rmse", mean_rmse},  {"mean_max_error", mean_max_error}, {"std_rmse", std_rmse},
          {"target_std", target_std}};
}

ExportedGateModel build_gate_model(const learn::TrainingState& state, int points, std::uint64_t seed) {
  const Eigen::Index D = state.data.state_dim();
  if (state.model_hyp.size() == 0 || state.data.size() == 0) {
    throw CliError(ExitCode::kInputFile,
                   "the run has no dynamics model yet (no completed model fit in checkpoint.json)");
  }
  const Eigen::MatrixXd inputs = state.data.inputs(), targets = state.data.targets();
  const Eigen::Index n = inputs.rows();
  const int capacity = static_cast<int>(kMaxGatePoints);
  if (points < 1 || points > capacity || points > n) {
    throw CliError(
        ExitCode::kUsage,
        fmt::format("--gate-model-points {}: must be 1 .. {} (the runtime's SAFEPILCO_MAX_GATE_POINTS is {}, "
                    "the run has {} transitions)",
                    points, std::min<Eigen::Index>(capacity, n), capacity, n));
  }
  ExportedGateModel out;
  GateModelReport& r = out.report;
  r.points = points;
  r.data_points = static_cast<int>(n);
  core::GpPosterior sparse;
  if (state.model_inducing.rows() == points) {
    r.reused = true;
    sparse = gp::matlab_fitc_posterior(inputs, targets, state.model_hyp, state.model_inducing);
  } else {
    gp::SparseFitOptions options;
    options.base.restarts = 0;
    options.base.max_iterations = 100;
    options.base.seed = seed;
    options.base.start_hyp = {state.model_hyp};
    options.num_inducing = points;
    sparse = gp::fit_sparse_gp(inputs, targets, options).posterior;
  }
  sparse = float_conditioned(inputs, targets, sparse.hyp, sparse.inputs, kFloatRidge);
  // The reference: the full GP with the trainer's hyperparameters on all the run's data.
  const core::GpPosterior full = core::full_gp_posterior(inputs, targets, state.model_hyp);
  out.model = compact_model(sparse, state.norm_mean, state.norm_std, inputs);
  out.sparse = sparse;
  const gp::PointPrediction pc = gp::predict_points(sparse, inputs), pf = gp::predict_points(full, inputs);
  const Eigen::Index F = inputs.cols();
  for (Eigen::Index a = 0; a < D; ++a) {
    const double ns = state.norm_std.size() == D ? state.norm_std(a) : 1.0;
    const double sn2c = std::exp(2.0 * sparse.hyp(F + 1, a)), sn2f = std::exp(2.0 * full.hyp(F + 1, a));
    double se = 0.0, mx = 0.0, sse = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double e = ns * std::abs(pc.mean(i, a) - pf.mean(i, a));
      const double sc = ns * std::sqrt(std::max(0.0, pc.variance(i, a)) + sn2c);
      const double sf = ns * std::sqrt(std::max(0.0, pf.variance(i, a)) + sn2f);
      se += e * e, mx = std::max(mx, e), sse += (sc - sf) * (sc - sf);
    }
    r.mean_rmse.push_back(std::sqrt(se / static_cast<double>(n)));
    r.mean_max_error.push_back(mx);
    r.std_rmse.push_back(std::sqrt(sse / static_cast<double>(n)));
    const double mu = targets.col(a).mean();
    r.target_std.push_back(ns * std::sqrt((targets.col(a).array() - mu).square().sum() /
                                          static_cast<double>(std::max<Eigen::Index>(1, n - 1))));
  }
  return out;
}

}  // namespace safepilco::cli
