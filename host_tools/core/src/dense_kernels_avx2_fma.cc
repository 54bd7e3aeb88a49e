// dense_kernels.cc compiled with AVX2 + FMA (CMakeLists.txt sets the flags on this file only).
// Eigen's templates instantiated here are AVX2 code under the same names as the baseline's, and
// the linker keeps one copy of each name: renaming Eigen's namespace for this file keeps the two
// apart, and the test core.DenseKernels.Avx2BuildSharesNoSymbols checks that nothing else this
// file defines could be merged with baseline code.
#define Eigen SafepilcoEigenAvx2Fma
#define SAFEPILCO_DENSE_KERNELS_AVX2_FMA
#include "dense_kernels.cc"  // NOLINT(bugprone-suspicious-include)
