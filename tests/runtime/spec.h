// Test-side description of a blob's content, with its own storage, plus the table of policy
// sizes the runtime must support (issue 2) and a double-precision reference evaluation.
#ifndef SAFEPILCO_TESTS_RUNTIME_SPEC_H_
#define SAFEPILCO_TESTS_RUNTIME_SPEC_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_contents.h"
#include "safepilco/config.h"

struct Spec {
  safepilco::blob::PolicyKind kind = safepilco::blob::PolicyKind::kRbf;
  std::size_t D = 0, U = 0, N = 0;
  float mean[safepilco::kMaxStateDim] = {};
  float scale[safepilco::kMaxStateDim] = {};
  float amplitude[safepilco::kMaxActionDim] = {};
  float weights[safepilco::kMaxActionDim * safepilco::kMaxBasis] = {};  // linear W (U x D) or rbf beta (U x N)
  float bias[safepilco::kMaxActionDim] = {};
  float centres[safepilco::kMaxBasis * safepilco::kMaxStateDim] = {};
  float lengthscales[safepilco::kMaxActionDim * safepilco::kMaxStateDim] = {};
  // Gate.
  safepilco::blob::FallbackKind fallback_kind = safepilco::blob::FallbackKind::kFirmware;
  bool has_bounds = false, has_slew = false;
  float action_lo[safepilco::kMaxActionDim] = {};
  float action_hi[safepilco::kMaxActionDim] = {};
  float slew[safepilco::kMaxActionDim] = {};
  float fallback[safepilco::kMaxActionDim] = {};
  safepilco::SafeSet safe_set;
  // Metadata.
  char task[32] = {};
  char trainer[16] = "0.1.0";
  std::uint64_t seed = 0;
  float risk = 0.0f, threshold = 0.05f;
  bool forced = false;
};

struct SizeCase {
  const char* task;
  std::size_t state, action, basis;  // basis 0: linear policy
};

// The policy sizes of issue 2's table.
inline constexpr SizeCase kSizeCases[] = {
    {"MountainCar", 2, 1, 25}, {"InvertedPendulum", 4, 1, 5}, {"Pendulum", 3, 1, 30}, {"DoublePendulum", 6, 1, 40},
    {"Swimmer", 8, 2, 40},     {"SafeCars", 4, 1, 40},        {"BAS", 7, 1, 0},       {"SafeSwimmer", 9, 2, 30},
};

// Plausible trained parameters (PILCO's initialisation statistics, widened) for a size case.
Spec make_spec(const SizeCase& size, std::uint32_t seed);

// The lib encoder's view of a Spec (pointers into it).
safepilco::BlobContents contents_of(const Spec& spec);

// The policy evaluated in double precision from the same float32 parameters.
void reference_action(const Spec& spec, const float* state, double* action);

#endif  // SAFEPILCO_TESTS_RUNTIME_SPEC_H_
