#include "safepilco/blob_loader.h"

#include "byte_io.h"
#include "safepilco/crc32.h"

namespace safepilco {
namespace {

using namespace byte_io;
namespace layout = blob;

constexpr LoadResult fail(BlobError error, BlobField field, std::size_t offset, std::size_t index = 0) {
  return LoadResult{error, field, static_cast<std::uint16_t>(index), static_cast<std::uint32_t>(offset)};
}

#define SAFEPILCO_TRY(expr)            \
  do {                                 \
    const LoadResult result_ = (expr); \
    if (!result_.ok()) return result_; \
  } while (false)

// Reader over one section [begin, end) of a blob whose sizes are already validated against the
// buffer; the variable-length gate section asks has() before every read.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t begin, std::size_t end) : data_(data), pos_(begin), end_(end) {}

  bool has(std::size_t n) const { return n <= end_ - pos_; }
  bool at_end() const { return pos_ == end_; }
  std::size_t pos() const { return pos_; }
  std::uint8_t u8() { return data_[pos_++]; }
  std::uint16_t u16() { return load_u16(advance(2)); }
  std::uint32_t u32() { return load_u32(advance(4)); }
  std::uint64_t u64() { return load_u64(advance(8)); }
  const std::uint8_t* advance(std::size_t n) {
    const std::uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }

 private:
  const std::uint8_t* data_;
  std::size_t pos_;
  std::size_t end_;
};

// What a float array must satisfy (the policy bounds: blob_layout.h, docs/blob-format.md).
enum class Rule : std::uint8_t {
  kFinite,       // any finite value (gate bounds)
  kPositive,     // finite and > 0 (slew limit)
  kPolicyValue,  // |v| <= kMaxMagnitude
  kPolicyScale,  // kMinScale <= v <= kMaxMagnitude (sigma, amplitude, lengthscale)
};
constexpr float kMaxMagnitude = blob::kMaxPolicyMagnitude;
constexpr float kMinScale = blob::kMinPolicyScale;

// Reads count float32 values under `rule` into dest (when not null).
LoadResult read_floats(Cursor& in, std::size_t count, BlobField field, Rule rule, float* dest) {
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t offset = in.pos();
    const std::uint32_t bits = in.u32();
    if (!is_finite_bits(bits)) return fail(BlobError::kNonFinite, field, offset, i);
    const float value = float_from_bits(bits);
    const bool positive = rule == Rule::kPositive || rule == Rule::kPolicyScale;
    if (positive && !(value > 0.0f)) return fail(BlobError::kNonPositive, field, offset, i);
    if ((rule == Rule::kPolicyValue && !(value <= kMaxMagnitude && value >= -kMaxMagnitude)) ||
        (rule == Rule::kPolicyScale && !(value <= kMaxMagnitude && value >= kMinScale))) {
      return fail(BlobError::kValueOutOfRange, field, offset, i);
    }
    if (dest != nullptr) dest[i] = value;
  }
  return {};
}

// Fields that a flag switches off must be all zero bits.
LoadResult read_zeros(Cursor& in, std::size_t count, BlobField field) {
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t offset = in.pos();
    if (in.u32() != 0) return fail(BlobError::kReservedNonZero, field, offset, i);
  }
  return {};
}

// Storage of an Eigen destination resized to rows x cols.
template <typename Matrix>
float* sized(Matrix& m, std::size_t rows, std::size_t cols = 1) {
  if constexpr (Matrix::ColsAtCompileTime == 1) {
    m.resize(static_cast<Eigen::Index>(rows));
  } else {
    m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  }
  return m.data();
}

struct Dims {
  std::size_t state = 0;
  std::size_t action = 0;
};

// W' = W diag(1 / sigma) (policy.h).
void fold_linear(float* w, const float* sigma, std::size_t D, std::size_t U) {
  for (std::size_t a = 0; a < U; ++a) {
    for (std::size_t d = 0; d < D; ++d) w[a * D + d] /= sigma[d];
  }
}

// centres: row 0 holds the raw c (N x D); scale holds the raw lengthscales l (U x D). Leaves
// centres row a = c * s_a and scale row a = s_a / sigma, with s_ad = sqrt(log2(e) / 2) / l_ad.
void fold_rbf(float* centres, float* scale, const float* sigma, std::size_t D, std::size_t U, std::size_t N) {
  constexpr float kHalfLog2eSqrt = 8.493217826e-01f;
  for (std::size_t a = U; a-- > 0;) {  // row 0 last: it is the source of the others
    float* s = scale + a * D;
    for (std::size_t d = 0; d < D; ++d) s[d] = kHalfLog2eSqrt / s[d];
    float* row = centres + a * N * D;
    for (std::size_t j = 0; j < N * D; ++j) row[j] = centres[j] * s[j % D];
    for (std::size_t d = 0; d < D; ++d) s[d] /= sigma[d];
  }
}

LoadResult read_policy(const std::uint8_t* data, std::size_t begin, std::size_t size, Policy* p, Dims& dims) {
  namespace at = layout::policy;
  if (size < at::kArrays) return fail(BlobError::kBadSectionSize, BlobField::kPolicySize, layout::header::kPolicySize);
  Cursor in(data, begin, begin + size);
  const std::uint8_t kind = in.u8();
  const std::uint8_t state_dim = in.u8();
  const std::uint8_t action_dim = in.u8();
  const std::uint8_t reserved0 = in.u8();
  const std::uint16_t basis = in.u16();
  const std::uint16_t reserved1 = in.u16();
  const bool linear = kind == static_cast<std::uint8_t>(layout::PolicyKind::kLinear);
  const bool rbf = kind == static_cast<std::uint8_t>(layout::PolicyKind::kRbf);
  if (!linear && !rbf) return fail(BlobError::kUnknownPolicyKind, BlobField::kPolicyKind, begin + at::kKind);
  if (reserved0 != 0) return fail(BlobError::kReservedNonZero, BlobField::kPolicyReserved, begin + at::kReserved0);
  if (reserved1 != 0) return fail(BlobError::kReservedNonZero, BlobField::kPolicyReserved, begin + at::kReserved1);
  if (state_dim == 0) return fail(BlobError::kBadDims, BlobField::kStateDim, begin + at::kStateDim);
  if (action_dim == 0) return fail(BlobError::kBadDims, BlobField::kActionDim, begin + at::kActionDim);
  if (rbf ? basis == 0 : basis != 0) return fail(BlobError::kBadDims, BlobField::kBasisCount, begin + at::kBasisCount);
  if (state_dim > kMaxStateDim) return fail(BlobError::kDimsTooLarge, BlobField::kStateDim, begin + at::kStateDim);
  if (action_dim > kMaxActionDim) return fail(BlobError::kDimsTooLarge, BlobField::kActionDim, begin + at::kActionDim);
  if (basis > kMaxBasis) return fail(BlobError::kDimsTooLarge, BlobField::kBasisCount, begin + at::kBasisCount);
  const auto policy_kind = static_cast<layout::PolicyKind>(kind);
  if (size != layout::policy_section_size(policy_kind, state_dim, action_dim, basis)) {
    return fail(BlobError::kBadSectionSize, BlobField::kPolicySize, layout::header::kPolicySize);
  }
  dims = Dims{state_dim, action_dim};
  const std::size_t D = state_dim, U = action_dim, N = basis;
  const bool store = p != nullptr;
  if (store) {
    p->kind = policy_kind;
    p->state_dim = state_dim;
    p->action_dim = action_dim;
    p->basis_count = basis;
  }
  float mean[kMaxStateDim];
  float sigma[kMaxStateDim];
  SAFEPILCO_TRY(read_floats(in, D, BlobField::kInputMean, Rule::kPolicyValue, mean));
  SAFEPILCO_TRY(read_floats(in, D, BlobField::kInputScale, Rule::kPolicyScale, sigma));
  SAFEPILCO_TRY(
      read_floats(in, U, BlobField::kAmplitude, Rule::kPolicyScale, store ? sized(p->amplitude, U) : nullptr));
  if (linear) {
    float* w = store ? sized(p->linear.weights, U, D) : nullptr;
    float* b = store ? sized(p->linear.bias, U) : nullptr;
    SAFEPILCO_TRY(read_floats(in, U * D, BlobField::kLinearWeights, Rule::kPolicyValue, w));
    SAFEPILCO_TRY(read_floats(in, U, BlobField::kLinearBias, Rule::kPolicyValue, b));
    if (store) {
      std::memcpy(sized(p->linear.mean, D), mean, D * sizeof(float));
      fold_linear(w, sigma, D, U);
    }
    return {};
  }
  // Raw centres go to row 0 of the per-output scaled centres; raw lengthscales to input_scale.
  float* centres = store ? sized(p->rbf.centres, U, N * D) : nullptr;
  float* scale = store ? sized(p->rbf.input_scale, U, D) : nullptr;
  SAFEPILCO_TRY(read_floats(in, N * D, BlobField::kRbfCentres, Rule::kPolicyValue, centres));
  SAFEPILCO_TRY(read_floats(in, U * D, BlobField::kRbfLengthscales, Rule::kPolicyScale, scale));
  SAFEPILCO_TRY(read_floats(in, U * N, BlobField::kRbfWeights, Rule::kPolicyValue,
                            store ? sized(p->rbf.weights, U, N) : nullptr));
  if (store) {
    std::memcpy(sized(p->rbf.mean, D), mean, D * sizeof(float));
    fold_rbf(centres, scale, sigma, D, U, N);
  }
  return {};
}

LoadResult read_literal(Cursor& in, std::size_t index, std::size_t state_dim, Literal* dest) {
  namespace at = layout::gate::literal;
  const std::size_t begin = in.pos();
  const std::uint8_t dim = in.u8();
  const std::uint8_t relation = in.u8();
  const std::uint16_t reserved = in.u16();
  const std::uint32_t lo_bits = in.u32();
  const std::uint32_t hi_bits = in.u32();
  if (dim >= state_dim) return fail(BlobError::kLiteralDimOutOfRange, BlobField::kLiteralDim, begin + at::kDim, index);
  if (relation < static_cast<std::uint8_t>(Relation::kInside) ||
      relation > static_cast<std::uint8_t>(Relation::kAtLeast)) {
    return fail(BlobError::kUnknownRelation, BlobField::kLiteralRelation, begin + at::kRelation, index);
  }
  if (reserved != 0)
    return fail(BlobError::kReservedNonZero, BlobField::kLiteralReserved, begin + at::kReserved, index);
  if (!is_finite_bits(lo_bits)) return fail(BlobError::kNonFinite, BlobField::kLiteralLo, begin + at::kLo, index);
  if (!is_finite_bits(hi_bits)) return fail(BlobError::kNonFinite, BlobField::kLiteralHi, begin + at::kHi, index);
  const auto rel = static_cast<Relation>(relation);
  const float lo = float_from_bits(lo_bits);
  const float hi = float_from_bits(hi_bits);
  if (rel == Relation::kAtMost && lo_bits != 0) {
    return fail(BlobError::kReservedNonZero, BlobField::kLiteralLo, begin + at::kLo, index);
  }
  if (rel == Relation::kAtLeast && hi_bits != 0) {
    return fail(BlobError::kReservedNonZero, BlobField::kLiteralHi, begin + at::kHi, index);
  }
  if ((rel == Relation::kInside || rel == Relation::kOutside) && lo > hi) {
    return fail(BlobError::kBoundsNotOrdered, BlobField::kLiteralHi, begin + at::kHi, index);
  }
  if (dest != nullptr) *dest = Literal{dim, rel, lo, hi};
  return {};
}

LoadResult read_gate(const std::uint8_t* data, std::size_t begin, std::size_t size, const Dims& dims, GateSettings* g) {
  namespace at = layout::gate;
  const std::size_t U = dims.action;
  if (size < layout::gate_fixed_size(U))
    return fail(BlobError::kBadSectionSize, BlobField::kGateSize, layout::header::kGateSize);
  Cursor in(data, begin, begin + size);
  const std::uint8_t fallback_kind = in.u8();
  const std::uint8_t flags = in.u8();
  const std::uint8_t clause_count = in.u8();
  const std::uint8_t reserved = in.u8();
  const bool constant = fallback_kind == static_cast<std::uint8_t>(layout::FallbackKind::kConstant);
  if (!constant && fallback_kind != static_cast<std::uint8_t>(layout::FallbackKind::kFirmware)) {
    return fail(BlobError::kUnknownFallbackKind, BlobField::kFallbackKind, begin + at::kFallbackKind);
  }
  if ((flags & ~at::kKnownFlags) != 0)
    return fail(BlobError::kReservedNonZero, BlobField::kGateFlags, begin + at::kFlags);
  if (clause_count > kMaxClauses)
    return fail(BlobError::kTooManyClauses, BlobField::kClauseCount, begin + at::kClauseCount);
  if (reserved != 0) return fail(BlobError::kReservedNonZero, BlobField::kGateReserved, begin + at::kReserved);
  const bool store = g != nullptr;
  const bool bounded = (flags & at::kFlagActionBounds) != 0;
  const bool slew = (flags & at::kFlagSlewLimit) != 0;
  // Values are validated into locals so that the ordering checks work without a destination.
  float lo[kMaxActionDim];
  float hi[kMaxActionDim];
  float fallback[kMaxActionDim];
  const std::size_t lo_offset = in.pos();
  if (bounded) {
    SAFEPILCO_TRY(read_floats(in, U, BlobField::kActionLo, Rule::kFinite, lo));
    SAFEPILCO_TRY(read_floats(in, U, BlobField::kActionHi, Rule::kFinite, hi));
    for (std::size_t a = 0; a < U; ++a) {
      if (lo[a] > hi[a]) return fail(BlobError::kBoundsNotOrdered, BlobField::kActionHi, lo_offset + 4 * (U + a), a);
    }
  } else {
    SAFEPILCO_TRY(read_zeros(in, U, BlobField::kActionLo));
    SAFEPILCO_TRY(read_zeros(in, U, BlobField::kActionHi));
  }
  if (slew) {
    SAFEPILCO_TRY(
        read_floats(in, U, BlobField::kSlewLimit, Rule::kPositive, store ? sized(g->slew_limit, U) : nullptr));
  } else {
    SAFEPILCO_TRY(read_zeros(in, U, BlobField::kSlewLimit));
  }
  const std::size_t fallback_offset = in.pos();
  if (constant) {
    SAFEPILCO_TRY(read_floats(in, U, BlobField::kFallbackAction, Rule::kFinite, fallback));
    for (std::size_t a = 0; a < U && bounded; ++a) {
      if (fallback[a] < lo[a] || fallback[a] > hi[a]) {
        return fail(BlobError::kFallbackOutsideBounds, BlobField::kFallbackAction, fallback_offset + 4 * a, a);
      }
    }
  } else {
    SAFEPILCO_TRY(read_zeros(in, U, BlobField::kFallbackAction));
  }
  SafeSet* set = store ? &g->safe_set : nullptr;
  for (std::size_t c = 0; c < clause_count; ++c) {
    const std::size_t clause_begin = in.pos();
    if (!in.has(at::clause::kSize))
      return fail(BlobError::kBadSectionSize, BlobField::kGateSize, layout::header::kGateSize);
    const std::uint8_t literal_count = in.u8();
    const std::uint8_t* clause_reserved = in.advance(3);
    if (literal_count == 0 || literal_count > kMaxLiteralsPerClause) {
      return fail(BlobError::kBadLiteralCount, BlobField::kLiteralCount, clause_begin, c);
    }
    if ((clause_reserved[0] | clause_reserved[1] | clause_reserved[2]) != 0) {
      return fail(BlobError::kReservedNonZero, BlobField::kClauseReserved, clause_begin + at::clause::kReserved, c);
    }
    if (!in.has(literal_count * at::literal::kSize)) {
      return fail(BlobError::kBadSectionSize, BlobField::kGateSize, layout::header::kGateSize);
    }
    for (std::size_t l = 0; l < literal_count; ++l) {
      SAFEPILCO_TRY(read_literal(in, (c << 8) | l, dims.state, set ? &set->clauses[c].literals[l] : nullptr));
    }
    if (set != nullptr) set->clauses[c].count = literal_count;
  }
  if (!in.at_end()) return fail(BlobError::kBadSectionSize, BlobField::kGateSize, layout::header::kGateSize);
  if (store) {
    g->flags = flags;
    g->fallback_kind = static_cast<layout::FallbackKind>(fallback_kind);
    set->count = clause_count;
    if (bounded) {
      std::memcpy(sized(g->action_lo, U), lo, U * sizeof(float));
      std::memcpy(sized(g->action_hi, U), hi, U * sizeof(float));
    }
    if (constant) std::memcpy(sized(g->fallback_action, U), fallback, U * sizeof(float));
  }
  return {};
}

// `count` lower triangles of M rows packed by columns (the diagonal first), Cholesky factors: the
// diagonal positive (kPolicyScale), the rest bounded. The index of an error counts across them.
LoadResult read_factors(Cursor& in, std::size_t count, std::size_t M, BlobField field, float* dest) {
  std::size_t index = 0;
  for (std::size_t a = 0; a < count; ++a) {
    for (std::size_t j = 0; j < M; ++j) {
      for (std::size_t i = j; i < M; ++i, ++index) {
        LoadResult r = read_floats(in, 1, field, i == j ? Rule::kPolicyScale : Rule::kPolicyValue,
                                   dest != nullptr ? dest + index : nullptr);
        if (!r.ok()) {
          r.index = static_cast<std::uint16_t>(index);
          return r;
        }
      }
    }
  }
  return {};
}

LoadResult read_model(const std::uint8_t* data, std::size_t begin, std::size_t size, const Dims& dims, GateModel* m) {
  namespace at = layout::model;
  if (size < at::kArrays) return fail(BlobError::kBadSectionSize, BlobField::kModelSize, layout::header::kModelSize);
  Cursor in(data, begin, begin + size);
  const std::uint8_t input_dim = in.u8();
  const std::uint8_t output_dim = in.u8();
  const std::uint16_t points = in.u16();
  const std::uint32_t reserved = in.u32();
  if (input_dim != dims.state + dims.action) {
    return fail(BlobError::kModelDimsMismatch, BlobField::kModelInputDim, begin + at::kInputDim);
  }
  if (output_dim != dims.state) {
    return fail(BlobError::kModelDimsMismatch, BlobField::kModelOutputDim, begin + at::kOutputDim);
  }
  if (points == 0) return fail(BlobError::kBadDims, BlobField::kModelPointCount, begin + at::kPointCount);
  if (points > kMaxGatePoints)
    return fail(BlobError::kDimsTooLarge, BlobField::kModelPointCount, begin + at::kPointCount);
  if (reserved != 0) return fail(BlobError::kReservedNonZero, BlobField::kModelReserved, begin + at::kReserved);
  const std::size_t F = input_dim, E = output_dim, M = points;
  if (size != layout::model_section_size(F, E, M)) {
    return fail(BlobError::kBadSectionSize, BlobField::kModelSize, layout::header::kModelSize);
  }
  const bool store = m != nullptr;
  SAFEPILCO_TRY(read_floats(in, F, BlobField::kModelInputMean, Rule::kPolicyValue, store ? m->input_mean : nullptr));
  SAFEPILCO_TRY(read_floats(in, F, BlobField::kModelInputScale, Rule::kPolicyScale, store ? m->input_scale : nullptr));
  SAFEPILCO_TRY(read_floats(in, E, BlobField::kModelTargetMean, Rule::kPolicyValue, store ? m->target_mean : nullptr));
  SAFEPILCO_TRY(
      read_floats(in, E, BlobField::kModelTargetScale, Rule::kPolicyScale, store ? m->target_scale : nullptr));
  SAFEPILCO_TRY(read_floats(in, M * F, BlobField::kModelInducing, Rule::kPolicyValue, store ? m->inducing : nullptr));
  SAFEPILCO_TRY(
      read_floats(in, E * F, BlobField::kModelLengthscales, Rule::kPolicyScale, store ? m->lengthscales : nullptr));
  SAFEPILCO_TRY(
      read_floats(in, E, BlobField::kModelSignalVariance, Rule::kPolicyScale, store ? m->signal_variance : nullptr));
  SAFEPILCO_TRY(
      read_floats(in, E, BlobField::kModelNoiseVariance, Rule::kPolicyScale, store ? m->noise_variance : nullptr));
  SAFEPILCO_TRY(read_floats(in, E * M, BlobField::kModelBeta, Rule::kPolicyValue, store ? m->beta : nullptr));
  SAFEPILCO_TRY(read_factors(in, E, M, BlobField::kModelVarianceFactor, store ? m->variance_factor : nullptr));
  if (store) {
    m->input_dim = input_dim;
    m->output_dim = output_dim;
    m->point_count = points;
  }
  return {};
}

// A fixed-size text field: printable ASCII, then NUL padding to the end (at least one NUL).
LoadResult read_string(Cursor& in, std::size_t size, BlobField field, char* dest) {
  const std::size_t begin = in.pos();
  const std::uint8_t* text = in.advance(size);
  bool ended = false;
  for (std::size_t i = 0; i < size; ++i) {
    const std::uint8_t c = text[i];
    if (c == 0) {
      ended = true;
    } else if (ended || c < 0x20 || c > 0x7e) {
      return fail(BlobError::kBadString, field, begin + i, i);
    }
    if (dest != nullptr) dest[i] = static_cast<char>(c);
  }
  if (!ended) return fail(BlobError::kBadString, field, begin + size - 1, size - 1);
  return {};
}

LoadResult read_metadata(const std::uint8_t* data, std::size_t begin, std::uint64_t content_id, BlobMetadata* m) {
  namespace at = layout::metadata;
  Cursor in(data, begin, begin + at::kSize);
  SAFEPILCO_TRY(read_string(in, at::kTaskNameSize, BlobField::kTaskName, m ? m->task_name : nullptr));
  SAFEPILCO_TRY(read_string(in, at::kTrainerVersionSize, BlobField::kTrainerVersion, m ? m->trainer_version : nullptr));
  const std::uint64_t seed = in.u64();
  float risk[2];
  SAFEPILCO_TRY(read_floats(in, 1, BlobField::kPredictedRisk, Rule::kFinite, &risk[0]));
  SAFEPILCO_TRY(read_floats(in, 1, BlobField::kRiskThreshold, Rule::kFinite, &risk[1]));
  if (!(risk[0] >= 0.0f && risk[0] <= 1.0f))
    return fail(BlobError::kRiskOutOfRange, BlobField::kPredictedRisk, begin + at::kPredictedRisk);
  if (!(risk[1] >= 0.0f && risk[1] <= 1.0f))
    return fail(BlobError::kRiskOutOfRange, BlobField::kRiskThreshold, begin + at::kRiskThreshold);
  const std::uint8_t flags = in.u8();
  if ((flags & ~at::kKnownFlags) != 0)
    return fail(BlobError::kReservedNonZero, BlobField::kMetadataFlags, begin + at::kFlags);
  const std::uint8_t* reserved = in.advance(3);
  if ((reserved[0] | reserved[1] | reserved[2]) != 0) {
    return fail(BlobError::kReservedNonZero, BlobField::kMetadataReserved, begin + at::kReserved);
  }
  const bool forced = (flags & at::kFlagExportForced) != 0;
  if (risk[0] > risk[1] && !forced)
    return fail(BlobError::kRiskAboveThreshold, BlobField::kPredictedRisk, begin + at::kPredictedRisk);
  if (in.u64() != content_id) return fail(BlobError::kContentIdMismatch, BlobField::kContentId, begin + at::kContentId);
  if (m != nullptr) {
    m->seed = seed;
    m->predicted_risk = risk[0];
    m->risk_threshold = risk[1];
    m->export_forced = forced;
    m->content_id = content_id;
  }
  return {};
}

}  // namespace

LoadResult load_blob(const std::uint8_t* data, std::size_t size, LoadedBlob* out, GateModel* model) {
  namespace at = layout::header;
  if (model != nullptr) model->point_count = 0;
  if (data == nullptr) return fail(BlobError::kNullBuffer, BlobField::kNone, 0);
  if (size < at::kSize) return fail(BlobError::kTruncated, BlobField::kTotalSize, size);
  for (std::size_t i = 0; i < 4; ++i) {
    if (data[at::kMagic + i] != layout::kMagic[i]) return fail(BlobError::kBadMagic, BlobField::kMagic, at::kMagic + i);
  }
  const std::uint16_t major = load_u16(data + at::kVersionMajor);
  const bool v2 = major == layout::kFormatMajorModel;
  if (major != layout::kFormatMajor && !v2) {
    return fail(BlobError::kUnsupportedVersion, BlobField::kVersion, at::kVersionMajor);
  }
  const std::uint16_t minor = load_u16(data + at::kVersionMinor);
  if (minor > (v2 ? layout::kFormatMinorModel : layout::kFormatMinor) || (v2 && minor < layout::kOldestMinorModel)) {
    return fail(BlobError::kUnsupportedVersion, BlobField::kVersion, at::kVersionMinor);
  }
  if (load_u32(data + at::kHeaderSize) != at::kSize)
    return fail(BlobError::kBadHeaderSize, BlobField::kHeaderSize, at::kHeaderSize);
  const std::uint32_t total = load_u32(data + at::kTotalSize);
  if (total > layout::kMaxTotalSize) return fail(BlobError::kBadTotalSize, BlobField::kTotalSize, at::kTotalSize);
  if (total > size) return fail(BlobError::kTruncated, BlobField::kTotalSize, at::kTotalSize);
  const std::uint32_t policy_size = load_u32(data + at::kPolicySize);
  const std::uint32_t gate_size = load_u32(data + at::kGateSize);
  const std::uint32_t metadata_size = load_u32(data + at::kMetadataSize);
  // v1: the reserved u32 (checked below); v2: the model section's size.
  const std::uint32_t model_size = v2 ? load_u32(data + at::kModelSize) : 0;
  // 64-bit sum of 32-bit sizes: cannot overflow.
  const std::uint64_t parts =
      std::uint64_t{at::kSize} + policy_size + gate_size + model_size + metadata_size + layout::kCrcSize;
  if (parts != total) return fail(BlobError::kBadTotalSize, BlobField::kTotalSize, at::kTotalSize);
  if (metadata_size != layout::metadata::kSize) {
    return fail(BlobError::kBadSectionSize, BlobField::kMetadataSize, at::kMetadataSize);
  }
  if (!v2 && load_u32(data + at::kReserved) != 0)
    return fail(BlobError::kReservedNonZero, BlobField::kHeaderReserved, at::kReserved);
  // A v2 blob always carries a model: one encoding per content (without a model it is v1.0).
  if (v2 && model_size < layout::model::kArrays)
    return fail(BlobError::kBadSectionSize, BlobField::kModelSize, at::kModelSize);
  const std::size_t crc_offset = total - layout::kCrcSize;
  if (crc32(data, crc_offset) != load_u32(data + crc_offset))
    return fail(BlobError::kCrcMismatch, BlobField::kCrc, crc_offset);

  const std::size_t policy_begin = at::kSize;
  const std::size_t gate_begin = policy_begin + policy_size;
  const std::size_t model_begin = gate_begin + gate_size;
  const std::size_t metadata_begin = model_begin + model_size;
  Dims dims;
  SAFEPILCO_TRY(read_policy(data, policy_begin, policy_size, out ? &out->policy : nullptr, dims));
  SAFEPILCO_TRY(read_gate(data, gate_begin, gate_size, dims, out ? &out->gate : nullptr));
  if (v2) SAFEPILCO_TRY(read_model(data, model_begin, model_size, dims, model));
  const std::uint64_t content_id =
      fnv1a64(data + policy_begin, std::size_t{policy_size} + gate_size + model_size, layout::kFnvOffsetBasis);
  SAFEPILCO_TRY(read_metadata(data, metadata_begin, content_id, out ? &out->metadata : nullptr));
  if (out != nullptr) {
    out->metadata.format_major = major;
    out->metadata.model_points = v2 ? load_u16(data + model_begin + layout::model::kPointCount) : 0;
  }
  return {};
}

}  // namespace safepilco
