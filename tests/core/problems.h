// Small random, well-conditioned problems for the finite-difference tests (seeded: the same
// numbers on every run).
#ifndef SAFEPILCO_TESTS_CORE_PROBLEMS_H_
#define SAFEPILCO_TESTS_CORE_PROBLEMS_H_

#include <Eigen/Dense>

#include "fd_check.h"
#include "safepilco/core/gp_factorisation.h"

namespace safepilco::core::testing {

struct GpData {
  Eigen::MatrixXd inputs, targets, hyp;
};

inline GpData random_gp_data(Eigen::Index n, Eigen::Index D, Eigen::Index E, envs::Rng& rng) {
  GpData g;
  g.inputs = random_matrix(n, D, rng);
  g.targets = (g.inputs * random_matrix(D, E, rng, 0.7)).array().sin().matrix() + random_matrix(n, E, rng, 0.05);
  g.hyp.resize(D + 2, E);
  for (Eigen::Index a = 0; a < E; ++a) {
    for (Eigen::Index d = 0; d < D; ++d) g.hyp(d, a) = std::log(0.8 + 1.5 * rng.uniform());
    g.hyp(D, a) = std::log(0.5 + rng.uniform());
    g.hyp(D + 1, a) = std::log(0.05 + 0.1 * rng.uniform());
  }
  return g;
}

}  // namespace safepilco::core::testing

#endif  // SAFEPILCO_TESTS_CORE_PROBLEMS_H_
