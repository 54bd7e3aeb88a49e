// The one way lib/ includes Eigen: eigen_assert goes to a tiny handler instead of assert()
// (which would pull printf and malloc into the image through newlib's __assert_func), and stays
// active in release builds so that EIGEN_RUNTIME_NO_MALLOC checks keep working in tests.
#ifndef SAFEPILCO_EIGEN_H_
#define SAFEPILCO_EIGEN_H_

#if defined(SAFEPILCO_BUILDING_RUNTIME) && defined(EIGEN_CORE_H)
#error "lib/ must include safepilco/eigen.h before any Eigen header"
#endif

// Called when an Eigen precondition or a runtime invariant fails. The library's default is a
// trap (weak symbol); a firmware or test defines its own to log, reset or exit. Never returns.
extern "C" [[noreturn]] void safepilco_assert_failed(void);

#ifndef eigen_assert
#define eigen_assert(x) ((x) ? static_cast<void>(0) : safepilco_assert_failed())
#endif

#include <Eigen/Core>

#include "safepilco/config.h"

namespace safepilco {
using StateVector = Eigen::Matrix<float, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using ActionVector = Eigen::Matrix<float, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxActionDim, 1>;
using ActionStateMatrix =
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxActionDim, kMaxStateDim>;
using BasisStateMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxBasis, kMaxStateDim>;
using ActionBasisMatrix =
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxActionDim, kMaxBasis>;
}  // namespace safepilco

#endif  // SAFEPILCO_EIGEN_H_
