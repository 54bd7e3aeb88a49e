// Test-side description of a blob's content, with its own storage, plus the table of policy
// sizes the runtime must support (issue 2) and a double-precision reference evaluation.
#ifndef SAFEPILCO_TESTS_RUNTIME_SPEC_H_
#define SAFEPILCO_TESTS_RUNTIME_SPEC_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_arrays.h"
#include "safepilco/blob_contents.h"
#include "safepilco/config.h"

// A blob v2 model section's content, with its own storage (large: keep it static, never on a
// board's stack). F = D + U inputs, E = D outputs, M points.
struct ModelSpec : safepilco::ModelArrays {
  std::size_t M = 0;
};

// A blob's content with its own storage: the policy's arrays (safepilco::PolicyArrays), a
// linear policy when N is 0.
struct Spec : safepilco::PolicyArrays {
  std::size_t D = 0, U = 0, N = 0;
  bool linear() const { return N == 0; }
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
  // Model section (blob v2); nullptr: a v1 blob.
  const ModelSpec* model = nullptr;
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

// Plausible model values for a D-state, U-action plant with M points; iK is Kmm^-1 of the
// normalised inducing inputs' kernel minus a small multiple of the identity.
void make_model_spec(ModelSpec& out, std::size_t D, std::size_t U, std::size_t M, std::uint32_t seed);

// The lib encoder's view of a Spec (pointers into it).
safepilco::BlobContents contents_of(const Spec& spec);

// The policy evaluated in double precision from the same float32 parameters.
void reference_action(const Spec& spec, const float* state, double* action);

#endif  // SAFEPILCO_TESTS_RUNTIME_SPEC_H_
