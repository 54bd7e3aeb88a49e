// Parity with MATLAB PILCO under Octave (reference-vectors.md): gpr, hypCurb, train, gp0's
// factorisation and gp1's FITC factorisation (through gp0 moment matching).
#include <gtest/gtest.h>

#include "reference_data.h"
#include "safepilco/core/gp_factorisation.h"
#include "safepilco/core/jacobian.h"
#include "safepilco/core/moment_matching.h"
#include "safepilco/gp/matlab_gp.h"

namespace safepilco::gp {
namespace {

using testing::max_relative_error;
using testing::ReferenceFile;

constexpr double kTol = 1e-9;

// max |a - b| / max |b|: the normwise error used for derivative blocks, whose entries can be 0.
double normwise_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return std::numeric_limits<double>::infinity();
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// gp0 moment matching (safepilco::core) of a posterior, and its Jacobians in MATLAB's layout.
struct Gp0 {
  core::GpMoments moments;
  core::BlockJacobians J;
};

Gp0 gp0(const core::GpPosterior& gp, const Eigen::VectorXd& m, const Eigen::MatrixXd& s) {
  const core::GpMomentMatcher matcher(gp, core::GpMomentKind::kFull);
  core::GpMomentTape tape;
  Gp0 out{matcher.forward(m, s, &tape), {}};
  const Eigen::Index D = gp.input_dim(), E = gp.output_dim();
  out.J = core::block_jacobians({{E, 1}, {E, E}, {D, E}}, [&](const std::vector<Eigen::MatrixXd>& adj) {
    core::BlockGradient g{Eigen::VectorXd::Zero(D), Eigen::MatrixXd::Zero(D, D), Eigen::VectorXd()};
    matcher.backward(tape, adj[0].reshaped(), adj[1], adj[2], g.dm, g.ds, nullptr);
    return g;
  });
  return out;
}

class GprParity : public ::testing::TestWithParam<const char*> {};

TEST_P(GprParity, NlmlAndGradient) {
  const ReferenceFile f(GetParam());
  const MatlabNlml r = matlab_gpr(f.matrix("inputs"), f.matrix("targets"), f.matrix("hyp"));
  EXPECT_LT(max_relative_error(r.nlml, f.matrix("gpr/nlml")), kTol);
  EXPECT_LT(max_relative_error(r.dnlml, f.matrix("gpr/dnlml")), kTol);
}

TEST_P(GprParity, HypCurb) {
  const ReferenceFile f(GetParam());
  const Eigen::MatrixXd inputs = f.matrix("inputs");
  CurbSettings curb = train_curb_settings(inputs);
  EXPECT_LT(max_relative_error(curb.std, f.matrix("hypCurb/std")), kTol);
  curb.snr = f.scalar("hypCurb/snr");
  curb.ls = f.scalar("hypCurb/ls");
  const MatlabNlml r = matlab_hyp_curb(inputs, f.matrix("targets"), f.matrix("hyp"), curb);
  EXPECT_LT(max_relative_error(r.nlml, f.matrix("hypCurb/f")), kTol);
  EXPECT_LT(max_relative_error(r.dnlml, f.matrix("hypCurb/df")), kTol);
}

TEST_P(GprParity, FullPosteriorReproducesGp0) {
  const ReferenceFile f(GetParam());
  const core::GpPosterior gp = core::full_gp_posterior(f.matrix("inputs"), f.matrix("targets"), f.matrix("hyp"));
  EXPECT_LT(max_relative_error(gp.beta, f.matrix("beta")), kTol);
  const core::GpMoments mm = gp0(gp, f.matrix("m"), f.matrix("s")).moments;
  EXPECT_LT(max_relative_error(mm.M, f.matrix("gp0/M")), kTol);
  EXPECT_LT(max_relative_error(mm.S, f.matrix("gp0/S")), kTol);
  EXPECT_LT(max_relative_error(mm.V, f.matrix("gp0/V")), kTol);
}

INSTANTIATE_TEST_SUITE_P(Octave, GprParity, ::testing::Values("gp_D3_E2_n20.json", "gp_D5_E4_n50.json"));

// gp1 = gp0's moment matching on the FITC posterior: values and all six derivative blocks.
TEST(FitcParity, Gp1AndGp1dThroughGp0) {
  const ReferenceFile f("gp1_D4_E3_n60_M15.json");
  const core::GpPosterior gp =
      matlab_fitc_posterior(f.matrix("inputs"), f.matrix("targets"), f.matrix("hyp"), f.matrix("induce"), 1e-6);
  ASSERT_EQ(gp.size(), 15);
  const Gp0 r = gp0(gp, f.matrix("m"), f.matrix("s"));
  const std::vector<Eigen::MatrixXd> values = {r.moments.M, r.moments.S, r.moments.V};
  const char* names[] = {"M", "S", "V"};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string name = names[k];
    EXPECT_LT(max_relative_error(values[k], f.matrix("gp1/" + name)), kTol) << name;
    EXPECT_LT(max_relative_error(values[k], f.matrix("gp1d/" + name)), kTol) << name;
    EXPECT_LT(normwise_error(r.J.dm[k], f.matrix("gp1d/d" + name + "dm")), kTol) << name;
    // Both sides give symmetric D x D blocks per output element (reference-vectors.md 4.4).
    EXPECT_LT(normwise_error(r.J.ds[k], f.matrix("gp1d/d" + name + "ds")), kTol) << name;
  }
}

// train.m is a loose anchor: a different optimiser (LBFGSpp, not minimize.m) on the same objective
// from the same start within the same 300 evaluations. On this file both reach the same minimum
// (measured: nlml within 1.4e-13, hyp within 2.8e-7, in 23 and 29 evaluations); the tolerances
// below leave room for another optimiser version without admitting a different optimum.
TEST(TrainParity, ReachesMatlabsMinimum) {
  const ReferenceFile f("train_D3_E2_n30.json");
  const Eigen::MatrixXd inputs = f.matrix("inputs");
  const Eigen::MatrixXd targets = f.matrix("targets");
  const Eigen::MatrixXd init = matlab_train_init(inputs, targets);
  EXPECT_LT(max_relative_error(init, f.matrix("hyp_init")), kTol);
  const MatlabTrainResult r = matlab_train(inputs, targets, init, 300);
  EXPECT_LT(max_relative_error(r.nlml, f.matrix("nlml")), 1e-8);
  EXPECT_LT((r.hyp - f.matrix("hyp")).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LE(r.evaluations.maxCoeff(), 300);
  // The objective at MATLAB's end point, evaluated here, is MATLAB's reported nlml.
  const MatlabNlml at_ref = matlab_hyp_curb(inputs, targets, f.matrix("hyp"), train_curb_settings(inputs));
  EXPECT_LT(max_relative_error(at_ref.nlml, f.matrix("nlml")), kTol);
}

}  // namespace
}  // namespace safepilco::gp
