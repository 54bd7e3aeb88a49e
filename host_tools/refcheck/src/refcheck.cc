// One checker per layout of ../shared/reference/octave (reference-vectors.md section 1).
#include "safepilco/refcheck/refcheck.h"

#include <cmath>
#include <functional>
#include <memory>

#include "safepilco/core/core.h"
#include "safepilco/gp/matlab_gp.h"

namespace safepilco::refcheck {

namespace {

using core::BlockGradient;
using core::BlockJacobians;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using Shapes = std::vector<std::pair<Index, Index>>;

// How a derivative with respect to a covariance is laid out (compared on its symmetric part).
enum class Sym { kNone, kRowBlocks, kWhole };

MatrixXd symmetrise(const MatrixXd& x, Sym sym) {
  if (sym == Sym::kNone) return x;
  MatrixXd out = x;
  const auto sym_block = [](Eigen::Ref<MatrixXd> block) {
    const MatrixXd t = block.transpose();
    block = 0.5 * (block + t);
  };
  if (sym == Sym::kWhole) {
    if (out.rows() == out.cols()) sym_block(out);
    return out;
  }
  const Index D = static_cast<Index>(std::lround(std::sqrt(static_cast<double>(out.cols()))));
  if (D * D != out.cols()) return out;
  for (Index r = 0; r < out.rows(); ++r) {
    MatrixXd b = out.row(r).reshaped(D, D);
    sym_block(b);
    out.row(r) = b.reshaped().transpose();
  }
  return out;
}

class Checker {
 public:
  Checker(FileReport* report, double tol) : report_(report), tol_(tol) {}

  void compare(const std::string& name, const MatrixXd& actual, const MatrixXd& expected, Sym sym = Sym::kNone) {
    QuantityResult q{name, 0.0, tol_, ""};
    if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
      q.error = "shape mismatch: computed " + std::to_string(actual.rows()) + "x" + std::to_string(actual.cols()) +
                ", reference " + std::to_string(expected.rows()) + "x" + std::to_string(expected.cols());
    } else if (!actual.allFinite()) {
      q.error = "computed value is not finite";
    } else {
      const MatrixXd a = symmetrise(actual, sym), r = symmetrise(expected, sym);
      const double scale = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
      for (Index i = 0; i < r.size(); ++i) {
        const double diff = std::abs(a(i) - r(i));
        const double e = scale > 0.0 ? diff / scale : (diff > 0.0 ? INFINITY : 0.0);
        if (!(e > q.max_rel_err)) continue;
        q.max_rel_err = e;
        q.worst_index = static_cast<long>(i);
        q.worst_computed = a(i);
        q.worst_reference = r(i);
      }
    }
    report_->quantities.push_back(q);
  }

  void compare(const std::string& name, const MatrixXd& actual, const RefNode& ref, Sym sym = Sym::kNone) {
    compare(name, actual, ref.matrix(), sym);
  }

  // Runs f; any exception becomes a failed quantity named `name`.
  void guarded(const std::string& name, const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      report_->quantities.push_back(QuantityResult{name, 0.0, tol_, e.what()});
    }
  }

 private:
  FileReport* report_;
  double tol_;
};

MatrixXd col(const VectorXd& v) { return v; }
MatrixXd scalar(double v) { return MatrixXd::Constant(1, 1, v); }
VectorXd as_vector(const MatrixXd& m) { return m.reshaped(); }

// Compares the values and all Jacobians of a block with outputs `names` (e.g. M, S, C).
void compare_block(Checker& c, const RefNode& node, const std::string& prefix, const std::vector<std::string>& names,
                   const std::vector<MatrixXd>& values, const BlockJacobians* J, const std::string& cov_name,
                   const std::string& param_name) {
  for (size_t k = 0; k < names.size(); ++k) {
    if (node.has(names[k])) c.compare(prefix + names[k], values[k], node[names[k]]);
    if (!J) continue;
    const std::string dm = "d" + names[k] + "dm", ds = "d" + names[k] + "d" + cov_name;
    const std::string dp = "d" + names[k] + "d" + param_name;
    if (node.has(dm)) c.compare(prefix + dm, J->dm[k], node[dm]);
    if (node.has(ds)) c.compare(prefix + ds, J->ds[k], node[ds], Sym::kRowBlocks);
    if (!param_name.empty() && node.has(dp)) c.compare(prefix + dp, J->dp[k], node[dp]);
  }
}

// ---- GP moment matching (gp0, gp2, gp1 via a FITC posterior) ----

struct GpBlock {
  core::GpMoments moments;
  BlockJacobians J;  // dp = [vec(inputs); vec(targets); vec(hyp)] for gp2 with model derivatives
};

GpBlock gp_block(const core::GpPosterior& gp, core::GpMomentKind kind, const VectorXd& m, const MatrixXd& s,
                 bool jacobians, bool model_derivatives) {
  const core::GpMomentMatcher matcher(gp, kind);
  core::GpMomentTape tape;
  GpBlock out{matcher.forward(m, s, &tape), {}};
  if (!jacobians) return out;
  const Index D = gp.input_dim(), E = gp.output_dim(), n = gp.size();
  out.J = core::block_jacobians({{E, 1}, {E, E}, {D, E}}, [&](const std::vector<MatrixXd>& adj) {
    BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd()};
    core::GpModelAdjoint model;
    matcher.backward(tape, as_vector(adj[0]), adj[1], adj[2], g.dm, g.ds, model_derivatives ? &model : nullptr);
    if (model_derivatives) {
      MatrixXd d_targets = MatrixXd::Zero(n, E);
      core::full_gp_beta_backward(gp, model.beta, model.inputs, d_targets, model.hyp);
      g.dp.resize(n * D + n * E + (D + 2) * E);
      g.dp << model.inputs.reshaped(), d_targets.reshaped(), model.hyp.reshaped();
    }
    return g;
  });
  return out;
}

void check_gp_moments(Checker& c, const RefNode& d, const std::string& name, const core::GpPosterior& gp,
                      core::GpMomentKind kind, const VectorXd& m, const MatrixXd& s, bool model_derivatives) {
  if (!d.has(name)) return;
  c.guarded(name, [&] {
    const RefNode node = d[name];
    const bool jac = node.has("dMdm");
    const GpBlock b = gp_block(gp, kind, m, s, jac, model_derivatives);
    compare_block(c, node, name + ".", {"M", "S", "V"}, {col(b.moments.M), b.moments.S, b.moments.V},
                  jac ? &b.J : nullptr, "s", "");
    if (!model_derivatives) return;
    const Index D = gp.input_dim(), E = gp.output_dim(), n = gp.size();
    const std::vector<std::string> out = {"M", "S", "V"};
    for (size_t k = 0; k < out.size(); ++k) {
      const MatrixXd& dp = b.J.dp[k];
      const std::pair<const char*, std::pair<Index, Index>> parts[] = {
          {"i", {0, n * D}}, {"t", {n * D, n * E}}, {"X", {n * D + n * E, (D + 2) * E}}};
      for (const auto& [suffix, range] : parts) {
        const std::string f = "d" + out[k] + "d" + suffix;
        if (node.has(f)) c.compare(name + "." + f, dp.middleCols(range.first, range.second), node[f]);
      }
    }
  });
}

void check_gp_file(Checker& c, const RefNode& d) {
  const MatrixXd X = d["inputs"].matrix(), Y = d["targets"].matrix(), hyp = d["hyp"].matrix();
  const VectorXd m = d["m"].vector();
  const MatrixXd s = d["s"].matrix();
  const core::GpPosterior gp = core::full_gp_posterior(X, Y, hyp);
  if (d.has("beta")) c.compare("beta", gp.beta, d["beta"]);
  check_gp_moments(c, d, "gp0", gp, core::GpMomentKind::kFull, m, s, false);
  check_gp_moments(c, d, "gp0d", gp, core::GpMomentKind::kFull, m, s, false);
  check_gp_moments(c, d, "gp2", gp, core::GpMomentKind::kMeanOnly, m, s, false);
  check_gp_moments(c, d, "gp2d", gp, core::GpMomentKind::kMeanOnly, m, s, true);
  check_gp_moments(c, d, "gp0_point", gp, core::GpMomentKind::kFull, m, MatrixXd::Zero(s.rows(), s.cols()), false);
  if (d.has("gpr")) {
    c.guarded("gpr", [&] {
      const gp::MatlabNlml r = gp::matlab_gpr(X, Y, hyp);
      c.compare("gpr.nlml", r.nlml, d["gpr"]["nlml"]);
      c.compare("gpr.dnlml", r.dnlml, d["gpr"]["dnlml"]);
    });
  }
  if (d.has("hypCurb")) {
    c.guarded("hypCurb", [&] {
      const RefNode h = d["hypCurb"];
      gp::CurbSettings curb;
      curb.snr = h["snr"].scalar();
      curb.ls = h["ls"].scalar();
      curb.std = h["std"].vector().transpose();
      const gp::MatlabNlml r = gp::matlab_hyp_curb(X, Y, hyp, curb);
      c.compare("hypCurb.f", r.nlml, h["f"]);
      c.compare("hypCurb.df", r.dnlml, h["df"]);
    });
  }
}

void check_fitc_file(Checker& c, const RefNode& d) {
  const MatrixXd X = d["inputs"].matrix(), Y = d["targets"].matrix(), hyp = d["hyp"].matrix();
  const core::GpPosterior gp = gp::matlab_fitc_posterior(X, Y, hyp, d["induce"].matrix());
  const VectorXd m = d["m"].vector();
  const MatrixXd s = d["s"].matrix();
  check_gp_moments(c, d, "gp1", gp, core::GpMomentKind::kFull, m, s, false);
  check_gp_moments(c, d, "gp1d", gp, core::GpMomentKind::kFull, m, s, false);
}

void check_train_file(Checker& c, const RefNode& d) {
  const MatrixXd X = d["inputs"].matrix(), Y = d["targets"].matrix();
  c.guarded("hyp_init", [&] { c.compare("hyp_init", gp::matlab_train_init(X, Y), d["hyp_init"]); });
  c.guarded("nlml", [&] {
    const gp::MatlabNlml r = gp::matlab_hyp_curb(X, Y, d["hyp"].matrix(), gp::train_curb_settings(X));
    c.compare("nlml", r.nlml, d["nlml"]);
  });
}

// ---- gTrig / gSin ----

void check_trig(Checker& c, const RefNode& d, const std::string& name, const std::string& values_name,
                const std::vector<core::TrigTerm>& terms) {
  if (!d.has(name)) return;
  c.guarded(name, [&] {
    const VectorXd m = d["m"].vector();
    const MatrixXd v = d["s"].matrix();
    const core::TrigMoments t = core::trig_moments(m, v, terms);
    const Index k = t.M.size(), D = m.size();
    const BlockJacobians J = core::block_jacobians({{k, 1}, {k, k}, {D, k}}, [&](const std::vector<MatrixXd>& adj) {
      BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd()};
      core::trig_moments_backward(m, v, terms, as_vector(adj[0]), adj[1], adj[2], g.dm, g.ds);
      return g;
    });
    compare_block(c, d[name], values_name + ".", {"M", "V", "C"}, {col(t.M), t.S, t.C}, &J, "v", "");
  });
}

void check_trig_file(Checker& c, const RefNode& d) {
  if (d.has("gTrig")) {
    const std::vector<Index> i = d["gTrig_i"].indices();
    check_trig(c, d, "gTrig", "gTrig", core::gtrig_terms(i, d["gTrig_e"].vector()));
    check_trig(c, d, "gTrig_unit", "gTrig_unit", core::gtrig_terms(i, VectorXd::Ones(static_cast<Index>(i.size()))));
  }
  if (d.has("gSin")) check_trig(c, d, "gSin", "gSin", core::gsin_terms(d["gSin_i"].indices(), d["gSin_e"].vector()));
}

// ---- Controllers ----

std::unique_ptr<core::PolicyBlock> unsquashed_policy(const RefNode& p) {
  if (p.has("hyp")) {
    const MatrixXd hyp = p["hyp"].matrix();
    const MatrixXd inputs = p["inputs"].matrix();
    return std::make_unique<core::RbfPolicyBlock>(inputs, p["targets"].matrix(), hyp.topRows(inputs.cols()));
  }
  if (p.has("w")) return std::make_unique<core::LinearPolicyBlock>(p["w"].matrix(), p["b"].vector());
  throw ReferenceError("policy '" + p.path() + "' has neither hyp (RBF) nor w (linear)");
}

std::unique_ptr<core::PolicyBlock> squashed_policy(const RefNode& p) {
  return std::make_unique<core::SquashedPolicyBlock>(unsquashed_policy(p), p["maxU"].vector());
}

void check_controller(Checker& c, const RefNode& d, const std::string& name, const core::PolicyBlock& con) {
  if (!d.has(name)) return;
  c.guarded(name, [&] {
    const VectorXd m = d["m"].vector();
    const MatrixXd s = d["s"].matrix();
    auto tape = con.make_tape();
    const core::ControlMoments u = con.moments(m, s, tape.get());
    const Index U = u.M.size(), D = m.size();
    const RefNode node = d[name];
    const bool jac = node.has("dMdm");
    BlockJacobians J;
    if (jac) {
      J = core::block_jacobians({{U, 1}, {U, U}, {D, U}}, [&](const std::vector<MatrixXd>& adj) {
        BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd::Zero(con.num_params())};
        con.backward(*tape, core::ControlMoments{as_vector(adj[0]), adj[1], adj[2]}, g.dm, g.ds, g.dp);
        return g;
      });
    }
    compare_block(c, node, name + ".", {"M", "S", "C"}, {col(u.M), u.S, u.C}, jac ? &J : nullptr, "s", "p");
  });
}

void check_controller_file(Checker& c, const RefNode& d) {
  const std::unique_ptr<core::PolicyBlock> inner = unsquashed_policy(d);
  const core::SquashedPolicyBlock squashed(inner->clone(), d["maxU"].vector());
  check_controller(c, d, "congp", *inner);
  check_controller(c, d, "congp_d", *inner);
  check_controller(c, d, "conlin", *inner);
  check_controller(c, d, "conCat", squashed);
  check_controller(c, d, "conCat_d", squashed);
}

// ---- lossSat ----

void check_losssat_file(Checker& c, const RefNode& d) {
  const RefNode cases = d["cases"];
  for (size_t k = 0; k < cases.array_size(); ++k) {
    const RefNode cs = cases.at(k);
    c.guarded(cs.path(), [&] {
      const core::SaturatingCost cost(cs["W"].matrix(), cs["z"].vector());
      const VectorXd m = cs["m"].vector();
      const MatrixXd s = cs["s"].matrix();
      const core::CostMoments v = cost.moments(m, s);
      const Index D = m.size();
      const BlockJacobians J = core::block_jacobians({{1, 1}, {1, 1}, {D, 1}}, [&](const std::vector<MatrixXd>& adj) {
        BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd()};
        cost.backward(m, s, adj[0](0), adj[1](0), as_vector(adj[2]), g.dm, g.ds);
        return g;
      });
      const std::string p = cs.path() + ".";
      c.compare(p + "L", scalar(v.mean), cs["L"]);
      c.compare(p + "S", scalar(v.variance), cs["S"]);
      c.compare(p + "C", col(v.C), cs["C"]);
      c.compare(p + "dLdm", J.dm[0], cs["dLdm"]);
      c.compare(p + "dSdm", J.dm[1], cs["dSdm"]);
      c.compare(p + "dCdm", J.dm[2], cs["dCdm"]);
      c.compare(p + "dLds", J.ds[0].reshaped(D, D), cs["dLds"], Sym::kWhole);
      c.compare(p + "dSds", J.ds[1].reshaped(D, D), cs["dSds"], Sym::kWhole);
      c.compare(p + "dCds", J.ds[2], cs["dCds"], Sym::kRowBlocks);
    });
  }
}

// ---- propagate / pred / value ----

struct System {
  core::GpPosterior dynamics;
  std::unique_ptr<core::PolicyBlock> policy;
  std::unique_ptr<core::Propagator> propagator;
  std::unique_ptr<core::SaturatingCost> cost;
  VectorXd m0;
  MatrixXd S0;
  int H = 0;
  double gamma = 1.0;
};

std::vector<Index> plant_indices(const RefNode& plant, const std::string& key) {
  return plant.has(key) ? plant[key].indices() : std::vector<Index>{};
}

void build_system(System* sys, const RefNode& d, const RefNode& dynmodel, const RefNode& policy) {
  sys->dynamics =
      core::full_gp_posterior(dynmodel["inputs"].matrix(), dynmodel["targets"].matrix(), dynmodel["hyp"].matrix());
  sys->policy = squashed_policy(policy);
  const RefNode plant = d["plant"];
  core::PlantStructure ps;
  ps.angi = plant_indices(plant, "angi");
  ps.poli = plant_indices(plant, "poli");
  ps.dyni = plant_indices(plant, "dyni");
  ps.difi = plant_indices(plant, "difi");
  sys->propagator = std::make_unique<core::Propagator>(sys->dynamics, *sys->policy, ps);
  sys->cost = std::make_unique<core::SaturatingCost>(d["cost"]["W"].matrix(), d["cost"]["z"].vector());
  sys->gamma = d["cost"]["gamma"].scalar();
  sys->m0 = d["m0"].vector();
  sys->S0 = d["S0"].matrix();
  sys->H = static_cast<int>(d["H"].scalar());
}

void check_rollout(Checker& c, System& sys, const std::string& prefix, const RefNode& M_ref, const RefNode& S_ref,
                   const RefNode* L_ref, const RefNode* sL_ref) {
  core::Rollout rollout(*sys.propagator);
  rollout.forward(sys.m0, sys.S0, sys.H);
  const Index D = sys.m0.size();
  MatrixXd M(D, sys.H + 1);
  std::vector<MatrixXd> S_ref_slices = S_ref.slices();
  MatrixXd L(1, sys.H), sL(1, sys.H);
  MatrixXd S_all(D, D * (sys.H + 1)), S_ref_all(D, D * (sys.H + 1));
  for (int t = 0; t <= sys.H; ++t) {
    M.col(t) = rollout.mean(t);
    S_all.middleCols(t * D, D) = rollout.covariance(t);
    if (static_cast<size_t>(t) < S_ref_slices.size())
      S_ref_all.middleCols(t * D, D) = S_ref_slices[static_cast<size_t>(t)];
    if (t > 0) {
      const core::CostMoments cm = sys.cost->moments(rollout.mean(t), rollout.covariance(t));
      L(0, t - 1) = cm.mean;
      sL(0, t - 1) = std::sqrt(cm.variance);
    }
  }
  c.compare(prefix + "M", M, M_ref);
  if (static_cast<int>(S_ref_slices.size()) != sys.H + 1) {
    c.compare(prefix + "S", MatrixXd(D, D * (sys.H + 1)), MatrixXd(D, D * static_cast<Index>(S_ref_slices.size())));
  } else {
    c.compare(prefix + "S", S_all, S_ref_all);
  }
  if (L_ref) c.compare(prefix + "L", L, *L_ref);
  if (sL_ref) c.compare(prefix + "sL", sL, *sL_ref);
}

void check_value(Checker& c, System& sys, const std::string& prefix, const RefNode& node, bool has_noderiv) {
  int H = sys.H;
  double gamma = sys.gamma;
  if (node.has("H")) H = static_cast<int>(node["H"].scalar());
  if (node.has("gamma")) gamma = node["gamma"].scalar();
  core::Objective obj(*sys.propagator, *sys.cost, core::ObjectiveOptions{H, gamma, core::ScoredSteps::kMatlab});
  const core::ObjectiveValue v = obj.evaluate(sys.m0, sys.S0, true);
  c.compare(prefix + "J", scalar(v.value), node["J"]);
  if (has_noderiv && node.has("J_noderiv")) {
    c.compare(prefix + "J_noderiv", scalar(obj.evaluate(sys.m0, sys.S0, false).value), node["J_noderiv"]);
  }
  c.compare(prefix + "dJdp", col(v.gradient), node["dJdp"]);
}

void check_propagate_file(Checker& c, const RefNode& d) {
  System sys;
  build_system(&sys, d, d["dynmodel"], d["policy"]);
  const Index D = sys.m0.size();
  if (d.has("step1")) {
    c.guarded("step1", [&] {
      VectorXd mn;
      MatrixXd sn;
      sys.propagator->forward(sys.m0, sys.S0, nullptr, &mn, &sn);
      c.compare("step1.Mnext", col(mn), d["step1"]["Mnext"]);
      c.compare("step1.Snext", sn, d["step1"]["Snext"]);
    });
  }
  if (d.has("step1_d") || d.has("inter")) {
    c.guarded("step1_d", [&] {
      auto tape = sys.propagator->make_tape();
      VectorXd mn;
      MatrixXd sn;
      sys.propagator->forward(sys.m0, sys.S0, tape.get(), &mn, &sn);
      if (d.has("inter")) {
        const RefNode in = d["inter"];
        const Index D2 = in["aug_M"].matrix().rows();
        c.compare("inter.aug_M", col(tape->joint_M.head(D2)), in["aug_M"]);
        c.compare("inter.aug_S", tape->joint_S.topLeftCorner(D2, D2), in["aug_S"]);
        c.compare("inter.delta_M", col(tape->gp.M), in["delta_M"]);
        c.compare("inter.delta_S", tape->gp.S, in["delta_S"]);
        c.compare("inter.delta_C", tape->gp.V, in["delta_C"]);
      }
      if (!d.has("step1_d")) return;
      const Index P = sys.policy->num_params();
      const BlockJacobians J = core::block_jacobians({{D, 1}, {D, D}}, [&](const std::vector<MatrixXd>& adj) {
        BlockGradient g{VectorXd::Zero(D), MatrixXd::Zero(D, D), VectorXd::Zero(P)};
        sys.propagator->backward(*tape, as_vector(adj[0]), adj[1], g.dm, g.ds, g.dp);
        return g;
      });
      const RefNode n = d["step1_d"];
      c.compare("step1_d.Mnext", col(mn), n["Mnext"]);
      c.compare("step1_d.Snext", sn, n["Snext"]);
      c.compare("step1_d.dMdm", J.dm[0], n["dMdm"]);
      c.compare("step1_d.dSdm", J.dm[1], n["dSdm"]);
      c.compare("step1_d.dMds", J.ds[0], n["dMds"], Sym::kRowBlocks);
      c.compare("step1_d.dSds", J.ds[1], n["dSds"], Sym::kRowBlocks);
      c.compare("step1_d.dMdp", J.dp[0], n["dMdp"]);
      c.compare("step1_d.dSdp", J.dp[1], n["dSdp"]);
    });
  }
  if (d.has("rollout")) {
    c.guarded("rollout", [&] {
      const RefNode r = d["rollout"];
      const RefNode L = r["L"], sL = r["sL"];
      check_rollout(c, sys, "rollout.", r["M"], r["S"], &L, &sL);
    });
  }
  if (d.has("value")) c.guarded("value", [&] { check_value(c, sys, "value.", d["value"], true); });
}

void check_bench_file(Checker& c, const RefNode& d) {
  const MatrixXd X = d["inputs"].matrix(), Y = d["targets"].matrix(), hyp = d["hyp"].matrix();
  const core::GpPosterior gp = core::full_gp_posterior(X, Y, hyp);
  check_gp_moments(c, d, "gp0", gp, core::GpMomentKind::kFull, d["m"].vector(), d["s"].matrix(), false);
  check_gp_moments(c, d, "gp0d", gp, core::GpMomentKind::kFull, d["m"].vector(), d["s"].matrix(), false);
  for (const char* name : {"rbf", "lin"}) {
    if (!d.has(name)) continue;
    c.guarded(name, [&] {
      System sys;
      build_system(&sys, d, d, d[name]);  // the bench file keeps the dynamics GP at the top level
      const RefNode p = d[name];
      check_rollout(c, sys, std::string(name) + ".rollout_", p["rollout_M"], p["rollout_S"], nullptr, nullptr);
      check_value(c, sys, std::string(name) + ".", p, false);
    });
  }
}

bool has_any(const RefNode& d, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    if (d.has(k)) return true;
  }
  return false;
}

}  // namespace

bool FileReport::ok() const {
  for (const QuantityResult& q : quantities) {
    if (!q.ok()) return false;
  }
  return true;
}

double default_tolerance(const std::string& filename) {
  return filename.find("trainedhyp") != std::string::npos ? 1e-7 : 1e-9;
}

FileReport check_reference_file(const std::string& filename, double tolerance) {
  const ReferenceFile file = ReferenceFile::load(filename);
  FileReport report;
  const nlohmann::json& root = file.json();
  if (root.contains("runs") && root.contains("median_over_runs")) {
    report.layout = "timings";
    report.note = "Octave timing table: no reference quantities to recompute";
    return report;
  }
  const RefNode d = file.data();
  Checker c(&report, tolerance > 0.0 ? tolerance : default_tolerance(filename));
  try {
    if (d.has("cases")) {
      report.layout = "lossSat";
      check_losssat_file(c, d);
    } else if (has_any(d, {"gTrig", "gSin"})) {
      report.layout = "gTrig/gSin";
      check_trig_file(c, d);
    } else if (has_any(d, {"congp", "congp_d", "conlin", "conCat", "conCat_d"})) {
      report.layout = "controller";
      check_controller_file(c, d);
    } else if (d.has("dynmodel") && has_any(d, {"step1", "step1_d", "inter", "rollout", "value"})) {
      report.layout = "propagate";
      check_propagate_file(c, d);
    } else if (d.has("plant") && has_any(d, {"rbf", "lin"})) {
      report.layout = "bench";
      check_bench_file(c, d);
    } else if (has_any(d, {"gp1", "gp1d"})) {
      report.layout = "gp1 (FITC)";
      check_fitc_file(c, d);
    } else if (d.has("hyp_init")) {
      report.layout = "train";
      check_train_file(c, d);
    } else if (has_any(d, {"gp0", "gp0d", "gp2", "gp2d", "gp0_point", "gpr", "hypCurb"})) {
      report.layout = "gp";
      check_gp_file(c, d);
    } else {
      throw ReferenceError(filename + ": unknown layout (no known reference quantity in data)");
    }
  } catch (const ReferenceError& e) {
    if (report.layout.empty()) throw;
    report.quantities.push_back(QuantityResult{"<file>", 0.0, 0.0, e.what()});
  } catch (const std::exception& e) {
    report.quantities.push_back(QuantityResult{"<file>", 0.0, 0.0, e.what()});
  }
  if (report.quantities.empty()) {
    report.quantities.push_back(QuantityResult{"<file>", 0.0, 0.0, "no quantity could be checked"});
  }
  return report;
}

}  // namespace safepilco::refcheck
