// Moments of amplitude-scaled sines and cosines of Gaussian inputs: MATLAB gSin (squashing,
// e .* sin(x_i)) and gTrig (angle augmentation, [e sin x_i; e cos x_i] per angle).
#ifndef SAFEPILCO_CORE_TRIG_MOMENTS_H_
#define SAFEPILCO_CORE_TRIG_MOMENTS_H_

#include <Eigen/Dense>
#include <vector>

namespace safepilco::core {

// One output y = amplitude * sin(x[index] + quarter_turns * pi/2) (0: sin, 1: cos).
struct TrigTerm {
  Eigen::Index index;
  double amplitude;
  int quarter_turns;
};

std::vector<TrigTerm> gsin_terms(const std::vector<Eigen::Index>& indices,
                                 const Eigen::VectorXd& amplitudes);  // MATLAB gSin
std::vector<TrigTerm> gtrig_terms(const std::vector<Eigen::Index>& indices,
                                  const Eigen::VectorXd& amplitudes);  // MATLAB gTrig order

// M (k), S (k x k), C (d x k) = v^-1 cov(x, y).
struct TrigMoments {
  Eigen::VectorXd M;
  Eigen::MatrixXd S;
  Eigen::MatrixXd C;
};

TrigMoments trig_moments(const Eigen::VectorXd& m, const Eigen::MatrixXd& v, const std::vector<TrigTerm>& terms);

// Reverse pass: adds the contributions of dM, dS, dC (empty = zero) to dm and dv.
void trig_moments_backward(const Eigen::VectorXd& m, const Eigen::MatrixXd& v, const std::vector<TrigTerm>& terms,
                           const Eigen::VectorXd& dM, const Eigen::MatrixXd& dS, const Eigen::MatrixXd& dC,
                           Eigen::Ref<Eigen::VectorXd> dm, Eigen::Ref<Eigen::MatrixXd> dv);

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_TRIG_MOMENTS_H_
