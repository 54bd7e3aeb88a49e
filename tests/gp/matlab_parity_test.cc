// Parity with MATLAB PILCO under Octave (reference-vectors.md): gpr, hypCurb, train, gp0's
// factorisation and gp1's FITC factorisation (through gp0 moment matching).
#include <gtest/gtest.h>

#include "moment_match_reference.h"
#include "reference_data.h"
#include "safepilco/gp/matlab_gp.h"

namespace safepilco::gp {
namespace {

using testing::max_relative_error;
using testing::ReferenceFile;

constexpr double kTol = 1e-9;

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
  const core::GpPosterior gp =
      matlab_full_posterior(f.matrix("inputs"), f.matrix("targets"), f.matrix("hyp"));
  EXPECT_LT(max_relative_error(gp.beta, f.matrix("beta")), kTol);
  const testing::Moments mm = testing::gp0_moments(gp, f.matrix("m"), f.matrix("s"));
  EXPECT_LT(max_relative_error(mm.M, f.matrix("gp0/M")), kTol);
  EXPECT_LT(max_relative_error(mm.S, f.matrix("gp0/S")), kTol);
  EXPECT_LT(max_relative_error(mm.V, f.matrix("gp0/V")), kTol);
}

INSTANTIATE_TEST_SUITE_P(Octave, GprParity,
                         ::testing::Values("gp_D3_E2_n20.json", "gp_D5_E4_n50.json"));

TEST(FitcParity, Gp1MomentsThroughGp0) {
  const ReferenceFile f("gp1_D4_E3_n60_M15.json");
  const core::GpPosterior gp = matlab_fitc_posterior(f.matrix("inputs"), f.matrix("targets"),
                                                     f.matrix("hyp"), f.matrix("induce"), 1e-6);
  ASSERT_EQ(gp.size(), 15);
  const testing::Moments mm = testing::gp0_moments(gp, f.matrix("m"), f.matrix("s"));
  EXPECT_LT(max_relative_error(mm.M, f.matrix("gp1/M")), kTol);
  EXPECT_LT(max_relative_error(mm.S, f.matrix("gp1/S")), kTol);
  EXPECT_LT(max_relative_error(mm.V, f.matrix("gp1/V")), kTol);
  // gp1d's values are the same moments.
  EXPECT_LT(max_relative_error(mm.M, f.matrix("gp1d/M")), kTol);
  EXPECT_LT(max_relative_error(mm.S, f.matrix("gp1d/S")), kTol);
}

// train.m is a loose anchor: a different optimiser (LBFGSpp vs minimize.m), same objective,
// same start and evaluation budget. The penalised nlml we reach must be at least as good as
// MATLAB's up to 1e-3 relative, and not implausibly better (which would mean a different
// objective): within 2% of it.
TEST(TrainParity, PenalisedNlmlMatchesLoosely) {
  const ReferenceFile f("train_D3_E2_n30.json");
  const Eigen::MatrixXd inputs = f.matrix("inputs");
  const Eigen::MatrixXd targets = f.matrix("targets");
  const Eigen::MatrixXd init = matlab_train_init(inputs, targets);
  EXPECT_LT(max_relative_error(init, f.matrix("hyp_init")), kTol);
  const MatlabTrainResult r = matlab_train(inputs, targets, init, 300);
  const Eigen::RowVectorXd ref = f.matrix("nlml");
  for (Eigen::Index a = 0; a < ref.size(); ++a) {
    EXPECT_LE(r.nlml(a), ref(a) + 1e-3 * std::abs(ref(a))) << "output " << a;
    EXPECT_GE(r.nlml(a), ref(a) - 2e-2 * std::abs(ref(a))) << "output " << a;
    EXPECT_LE(r.evaluations(a), 300);
  }
  // The objective at MATLAB's end point, evaluated here, is MATLAB's reported nlml.
  const MatlabNlml at_ref =
      matlab_hyp_curb(inputs, targets, f.matrix("hyp"), train_curb_settings(inputs));
  EXPECT_LT(max_relative_error(at_ref.nlml, ref), 1e-9);
}

}  // namespace
}  // namespace safepilco::gp
