// Blob format v1 and v2: the one definition of the byte layout, shared by the device loader, the
// lib encoder and the host exporter. docs/blob-format.md explains every byte; keep them in step.
//
// A blob is, in this order, all little-endian, no padding between parts:
//   v1.0: header (32 B) | policy section | gate section | metadata section (76 B) | CRC-32 (4 B)
//   v2.1: header (32 B) | policy section | gate section | model section | metadata | CRC-32
// v2.1 is v1.0 plus the dynamics-model section of the predictive gate; the header's reserved
// u32 of v1 is its size. A blob without a model is written as v1.0, byte for byte as before.
// The CRC-32 (zlib polynomial, = zlib.crc32) covers every byte before it.
#ifndef SAFEPILCO_BLOB_LAYOUT_H_
#define SAFEPILCO_BLOB_LAYOUT_H_

#include <cstddef>
#include <cstdint>

namespace safepilco::blob {

inline constexpr std::uint8_t kMagic[4] = {'S', 'P', 'C', 'B'};
inline constexpr std::uint16_t kFormatMajor = 1;  // a blob without a model section
inline constexpr std::uint16_t kFormatMinor = 0;
inline constexpr std::uint16_t kFormatMajorModel = 2;  // a blob with a model section
inline constexpr std::uint16_t kFormatMinorModel = 1;
// 2.0 stored iK itself where 2.1 stores its Cholesky factor (same layout and size): a 2.0 blob
// would be misread, so it is refused (docs/blob-format.md, "Compatibility").
inline constexpr std::uint16_t kOldestMinorModel = 1;
inline constexpr std::size_t kFloatSize = 4;
inline constexpr std::size_t kCrcSize = 4;

// Header: byte offsets.
namespace header {
inline constexpr std::size_t kMagic = 0;          // u8[4] "SPCB"
inline constexpr std::size_t kVersionMajor = 4;   // u16, kFormatMajor or kFormatMajorModel
inline constexpr std::size_t kVersionMinor = 6;   // u16, must be <= that major's minor
inline constexpr std::size_t kTotalSize = 8;      // u32, whole blob including the CRC
inline constexpr std::size_t kHeaderSize = 12;    // u32, must be header::kSize
inline constexpr std::size_t kPolicySize = 16;    // u32, policy section bytes
inline constexpr std::size_t kGateSize = 20;      // u32, gate section bytes
inline constexpr std::size_t kMetadataSize = 24;  // u32, must be metadata::kSize
inline constexpr std::size_t kReserved = 28;      // v1: u32, must be 0
inline constexpr std::size_t kModelSize = 28;     // v2: u32, model section bytes (> 0)
inline constexpr std::size_t kSize = 32;
}  // namespace header

enum class PolicyKind : std::uint8_t {
  kLinear = 1,  // u = e .* sin(W x~ + b)
  kRbf = 2,     // u_a = e_a sin(sum_i beta_ai exp(-1/2 |(x~ - c_i) ./ l_a|^2))
};

// Policy section: a fixed 8-byte head, then float32 arrays, each row-major, in this order:
//   input_mean[D], input_scale[D], amplitude[U] (squash bound e), then
//   linear: weights[U*D], bias[U]
//   rbf:    centres[N*D], lengthscales[U*D], weights[U*N]
// where x~ = (x - input_mean) / input_scale.
namespace policy {
inline constexpr std::size_t kKind = 0;        // u8 PolicyKind
inline constexpr std::size_t kStateDim = 1;    // u8 D >= 1
inline constexpr std::size_t kActionDim = 2;   // u8 U >= 1
inline constexpr std::size_t kReserved0 = 3;   // u8, must be 0
inline constexpr std::size_t kBasisCount = 4;  // u16 N: >= 1 for rbf, 0 for linear
inline constexpr std::size_t kReserved1 = 6;   // u16, must be 0
inline constexpr std::size_t kArrays = 8;      // first float
}  // namespace policy

// Number of float32 values in the policy section's arrays.
constexpr std::size_t policy_float_count(PolicyKind kind, std::size_t state_dim, std::size_t action_dim,
                                         std::size_t basis_count) {
  const std::size_t common = 2 * state_dim + action_dim;
  return kind == PolicyKind::kLinear
             ? common + action_dim * state_dim + action_dim
             : common + basis_count * state_dim + action_dim * state_dim + action_dim * basis_count;
}
constexpr std::size_t policy_section_size(PolicyKind kind, std::size_t state_dim, std::size_t action_dim,
                                          std::size_t basis_count) {
  return policy::kArrays + kFloatSize * policy_float_count(kind, state_dim, action_dim, basis_count);
}

enum class FallbackKind : std::uint8_t {
  kFirmware = 0,  // run the firmware's compiled-in fallback controller
  kConstant = 1,  // hold the blob's fallback_action (must lie inside the action bounds)
};

// Gate section: a fixed 4-byte head, four float32 arrays of length U, then the clauses:
//   action_lo[U], action_hi[U]   tighter action bounds (flag kGateFlagActionBounds), else all 0
//   slew_limit[U]                max |u_t - u_{t-1}| per step, > 0 (flag kGateFlagSlewLimit), else all 0
//   fallback_action[U]           used when fallback_kind == kConstant, else all 0
//   clause_count x { clause head (4 B), literal_count x literal (12 B) }
namespace gate {
inline constexpr std::size_t kFallbackKind = 0;  // u8 FallbackKind
inline constexpr std::size_t kFlags = 1;         // u8 kGateFlag* bits, others 0
inline constexpr std::size_t kClauseCount = 2;   // u8 <= kMaxClauses
inline constexpr std::size_t kReserved = 3;      // u8, must be 0
inline constexpr std::size_t kArrays = 4;
inline constexpr std::uint8_t kFlagActionBounds = 0x01;
inline constexpr std::uint8_t kFlagSlewLimit = 0x02;
inline constexpr std::uint8_t kKnownFlags = kFlagActionBounds | kFlagSlewLimit;
inline constexpr std::size_t kArrayCount = 4;  // action_lo, action_hi, slew_limit, fallback_action

namespace clause {
inline constexpr std::size_t kLiteralCount = 0;  // u8, 1 .. kMaxLiteralsPerClause
inline constexpr std::size_t kReserved = 1;      // u8[3], must be 0
inline constexpr std::size_t kSize = 4;
}  // namespace clause

namespace literal {
inline constexpr std::size_t kDim = 0;       // u8 < D
inline constexpr std::size_t kRelation = 1;  // u8 Relation (safe_set.h)
inline constexpr std::size_t kReserved = 2;  // u16, must be 0
inline constexpr std::size_t kLo = 4;        // f32 (0 for kAtMost)
inline constexpr std::size_t kHi = 8;        // f32 (0 for kAtLeast)
inline constexpr std::size_t kSize = 12;
}  // namespace literal
}  // namespace gate

// Gate section size up to the first clause, and the size of one clause.
constexpr std::size_t gate_fixed_size(std::size_t action_dim) {
  return gate::kArrays + gate::kArrayCount * kFloatSize * action_dim;
}
constexpr std::size_t gate_clause_size(std::size_t literal_count) {
  return gate::clause::kSize + literal_count * gate::literal::kSize;
}

// Model section (v2): the predictive gate's compact dynamics model, a sparse GP with M inducing
// inputs shared by the E = D outputs, on the F = D + U inputs [x, u], predicting x_{t+1} - x_t.
// A fixed 8-byte head, then float32 arrays, row-major, in this order:
//   input_mean[F], input_scale[F]   z = ([x, u] - input_mean) / input_scale
//   target_mean[E], target_scale[E] delta_a = target_mean_a + target_scale_a * (k_a . beta_a)
//   inducing[M*F]                   z_i, normalised input coordinates
//   lengthscales[E*F]               l_af > 0, normalised input units (not squared, not log)
//   signal_variance[E]              sf2_a > 0: k_a(z, z_i) = sf2_a exp(-1/2 |(z - z_i) ./ l_a|^2)
//   noise_variance[E]               sn2_a > 0, normalised target units
//   beta[E*M]                       the mean weights, normalised target units
//   variance_factor[E * M(M+1)/2]   G_a, lower, packed by columns (column j: rows j..M-1, the
//                                   diagonal first, > 0): the Cholesky factor of iK_a = G_a G_a',
//                                   so that (G_a' k)_j is one contiguous dot product and
//                                   var_a = target_scale_a^2 (max(0, sf2_a - |G_a' k_a|^2) + sn2_a)
//                                   (a sum of squares: k' iK k on an explicit iK cancels terms of
//                                   size |iK| ~ 1/ridge and loses the variance in float32)
namespace model {
inline constexpr std::size_t kInputDim = 0;    // u8 F, must be D + U
inline constexpr std::size_t kOutputDim = 1;   // u8 E, must be D
inline constexpr std::size_t kPointCount = 2;  // u16 M, 1 .. kMaxGatePoints
inline constexpr std::size_t kReserved = 4;    // u32, must be 0
inline constexpr std::size_t kArrays = 8;      // first float
}  // namespace model

// Number of float32 values of the model section's arrays, and its size.
constexpr std::size_t model_packed_size(std::size_t points) { return points * (points + 1) / 2; }
constexpr std::size_t model_float_count(std::size_t input_dim, std::size_t output_dim, std::size_t points) {
  return 2 * input_dim + 2 * output_dim + points * input_dim + output_dim * input_dim + 2 * output_dim +
         output_dim * points + output_dim * model_packed_size(points);
}
constexpr std::size_t model_section_size(std::size_t input_dim, std::size_t output_dim, std::size_t points) {
  return model::kArrays + kFloatSize * model_float_count(input_dim, output_dim, points);
}

// Metadata section: fixed size.
namespace metadata {
inline constexpr std::size_t kTaskName = 0;  // char[32], NUL-terminated printable ASCII, NUL-padded
inline constexpr std::size_t kTaskNameSize = 32;
inline constexpr std::size_t kTrainerVersion = 32;  // char[16], same rules
inline constexpr std::size_t kTrainerVersionSize = 16;
inline constexpr std::size_t kSeed = 48;           // u64
inline constexpr std::size_t kPredictedRisk = 56;  // f32 in [0, 1]
inline constexpr std::size_t kRiskThreshold = 60;  // f32 in [0, 1]
inline constexpr std::size_t kFlags = 64;          // u8 kFlag* bits, others 0
inline constexpr std::size_t kReserved = 65;       // u8[3], must be 0
inline constexpr std::size_t kContentId = 68;      // u64 FNV-1a 64 of the policy, gate (and model) sections
inline constexpr std::size_t kSize = 76;
inline constexpr std::uint8_t kFlagExportForced = 0x01;  // exported although risk > threshold
inline constexpr std::uint8_t kKnownFlags = kFlagExportForced;
}  // namespace metadata

inline constexpr std::uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ull;
inline constexpr std::uint64_t kFnvPrime = 0x00000100000001b3ull;

// Largest blob the default capacity can produce is far below this; a header claiming more is refused.
inline constexpr std::size_t kMaxTotalSize = 1u << 20;

// Policy values are bounded so that every value the loader derives from them (W / sigma, c * s,
// s / sigma with s ~ 1 / l) is finite and non-zero where it must be: |v| <= kMaxPolicyMagnitude,
// scales (sigma, amplitude, lengthscale) in [kMinPolicyScale, kMaxPolicyMagnitude].
inline constexpr float kMaxPolicyMagnitude = 1e9f;
inline constexpr float kMinPolicyScale = 1e-9f;

}  // namespace safepilco::blob

#endif  // SAFEPILCO_BLOB_LAYOUT_H_
