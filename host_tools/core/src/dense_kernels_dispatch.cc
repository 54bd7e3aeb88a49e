// dense_kernels(): the AVX2 + FMA build where Highway's dispatch picks AVX2 or better. Highway
// compiles this file once per instruction set (foreach_target.h re-includes it) and caches its
// choice, which hwy::SetSupportedTargetsForTest resets.
#include "dense_kernels.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/dense_kernels_dispatch.cc"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace safepilco::core::dense {
namespace HWY_NAMESPACE {

// On x86 a lower bit is a better target; HWY_AVX2 needs AVX2, FMA, BMI2 and F16C. Elsewhere there
// is no AVX2 build (CMakeLists.txt compiles it for x86-64 only).
const DenseKernels* KernelsForTarget() {
#if HWY_ARCH_X86_64
  if (HWY_TARGET <= HWY_AVX2) return &kAvx2FmaDenseKernels;
#endif
  return &kBaselineDenseKernels;
}

}  // namespace HWY_NAMESPACE
}  // namespace safepilco::core::dense
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace safepilco::core::dense {

HWY_EXPORT(KernelsForTarget);

const DenseKernels& dense_kernels() { return *HWY_DYNAMIC_DISPATCH(KernelsForTarget)(); }

}  // namespace safepilco::core::dense
#endif
