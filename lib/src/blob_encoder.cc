#include "safepilco/blob_encoder.h"

#include <cstring>

#include "byte_io.h"
#include "safepilco/blob_loader.h"
#include "safepilco/crc32.h"

namespace safepilco {
namespace {

using namespace byte_io;
namespace layout = blob;

// Sequential little-endian writer; the caller checked the capacity up front.
class Writer {
 public:
  explicit Writer(std::uint8_t* out) : out_(out) {}
  std::size_t pos() const { return pos_; }
  void u8(std::uint8_t v) { out_[pos_++] = v; }
  void u16(std::uint16_t v) { store_u16(out_ + advance(2), v); }
  void u32(std::uint32_t v) { store_u32(out_ + advance(4), v); }
  void u64(std::uint64_t v) { store_u64(out_ + advance(8), v); }
  void f32(float v) { u32(bits_from_float(v)); }
  // values == nullptr writes zeros (the format's "unused" encoding).
  void floats(const float* values, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) f32(values != nullptr ? values[i] : 0.0f);
  }
  void text(const char* s, std::size_t field_size) {
    std::size_t i = 0;
    for (; s[i] != '\0'; ++i) u8(static_cast<std::uint8_t>(s[i]));
    for (; i < field_size; ++i) u8(0);
  }

 private:
  std::size_t advance(std::size_t n) {
    const std::size_t at = pos_;
    pos_ += n;
    return at;
  }
  std::uint8_t* out_;
  std::size_t pos_ = 0;
};

std::size_t text_length(const char* s, std::size_t limit) {
  std::size_t n = 0;
  while (n <= limit && s[n] != '\0') ++n;
  return n;
}

bool dims_valid(const PolicyDescription& p) {
  const bool rbf = p.kind == layout::PolicyKind::kRbf;
  if (!rbf && p.kind != layout::PolicyKind::kLinear) return false;
  return p.state_dim > 0 && p.action_dim > 0 && (rbf ? p.basis_count > 0 : p.basis_count == 0);
}

std::size_t literal_total(const SafeSet& set) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < set.count; ++c) n += set.clauses[c].count;
  return n;
}

EncodeError check(const BlobContents& b) {
  const PolicyDescription& p = b.policy;
  const GateDescription& g = b.gate;
  if (!dims_valid(p)) return EncodeError::kBadDims;
  if (p.input_mean == nullptr || p.input_scale == nullptr || p.amplitude == nullptr) return EncodeError::kMissingArray;
  if (p.kind == layout::PolicyKind::kLinear
          ? (p.linear_weights == nullptr || p.linear_bias == nullptr)
          : (p.rbf_centres == nullptr || p.rbf_lengthscales == nullptr || p.rbf_weights == nullptr)) {
    return EncodeError::kMissingArray;
  }
  if ((g.action_lo == nullptr) != (g.action_hi == nullptr)) return EncodeError::kMissingArray;
  if (g.fallback_kind == layout::FallbackKind::kConstant && g.fallback_action == nullptr)
    return EncodeError::kMissingArray;
  if (g.safe_set.count > kMaxClauses) return EncodeError::kInvalidContents;
  for (std::size_t c = 0; c < g.safe_set.count; ++c) {
    if (g.safe_set.clauses[c].count > kMaxLiteralsPerClause) return EncodeError::kInvalidContents;
  }
  const ModelDescription& model = b.model;
  if (model.point_count != 0 &&
      (model.input_mean == nullptr || model.input_scale == nullptr || model.target_mean == nullptr ||
       model.target_scale == nullptr || model.inducing == nullptr || model.lengthscales == nullptr ||
       model.signal_variance == nullptr || model.noise_variance == nullptr || model.beta == nullptr ||
       model.variance_factor == nullptr)) {
    return EncodeError::kMissingArray;
  }
  const MetadataDescription& m = b.metadata;
  if (m.task_name == nullptr || m.trainer_version == nullptr) return EncodeError::kMissingArray;
  if (text_length(m.task_name, layout::metadata::kTaskNameSize) >= layout::metadata::kTaskNameSize ||
      text_length(m.trainer_version, layout::metadata::kTrainerVersionSize) >= layout::metadata::kTrainerVersionSize) {
    return EncodeError::kStringTooLong;
  }
  return EncodeError::kOk;
}

std::size_t policy_size(const PolicyDescription& p) {
  return layout::policy_section_size(p.kind, p.state_dim, p.action_dim, p.basis_count);
}

std::size_t gate_size(const BlobContents& b) {
  return layout::gate_fixed_size(b.policy.action_dim) + b.gate.safe_set.count * layout::gate::clause::kSize +
         literal_total(b.gate.safe_set) * layout::gate::literal::kSize;
}

// The model section's dims follow from the policy's: F = D + U inputs, E = D outputs.
std::size_t model_size(const BlobContents& b) {
  if (b.model.point_count == 0) return 0;
  return layout::model_section_size(std::size_t{b.policy.state_dim} + b.policy.action_dim, b.policy.state_dim,
                                    b.model.point_count);
}

void write_model(Writer& w, const ModelDescription& m, std::size_t D, std::size_t U) {
  const std::size_t F = D + U, E = D, M = m.point_count;
  w.u8(static_cast<std::uint8_t>(F));
  w.u8(static_cast<std::uint8_t>(E));
  w.u16(m.point_count);
  w.u32(0);
  w.floats(m.input_mean, F);
  w.floats(m.input_scale, F);
  w.floats(m.target_mean, E);
  w.floats(m.target_scale, E);
  w.floats(m.inducing, M * F);
  w.floats(m.lengthscales, E * F);
  w.floats(m.signal_variance, E);
  w.floats(m.noise_variance, E);
  w.floats(m.beta, E * M);
  w.floats(m.variance_factor, E * layout::model_packed_size(M));
}

void write_policy(Writer& w, const PolicyDescription& p) {
  const std::size_t D = p.state_dim, U = p.action_dim, N = p.basis_count;
  w.u8(static_cast<std::uint8_t>(p.kind));
  w.u8(p.state_dim);
  w.u8(p.action_dim);
  w.u8(0);
  w.u16(p.basis_count);
  w.u16(0);
  w.floats(p.input_mean, D);
  w.floats(p.input_scale, D);
  w.floats(p.amplitude, U);
  if (p.kind == layout::PolicyKind::kLinear) {
    w.floats(p.linear_weights, U * D);
    w.floats(p.linear_bias, U);
  } else {
    w.floats(p.rbf_centres, N * D);
    w.floats(p.rbf_lengthscales, U * D);
    w.floats(p.rbf_weights, U * N);
  }
}

void write_gate(Writer& w, const GateDescription& g, std::size_t U) {
  const bool bounded = g.action_lo != nullptr;
  const bool slew = g.slew_limit != nullptr;
  const bool constant = g.fallback_kind == layout::FallbackKind::kConstant;
  w.u8(static_cast<std::uint8_t>(g.fallback_kind));
  w.u8(static_cast<std::uint8_t>((bounded ? layout::gate::kFlagActionBounds : 0) |
                                 (slew ? layout::gate::kFlagSlewLimit : 0)));
  w.u8(g.safe_set.count);
  w.u8(0);
  w.floats(g.action_lo, U);
  w.floats(g.action_hi, U);
  w.floats(g.slew_limit, U);
  w.floats(constant ? g.fallback_action : nullptr, U);
  for (std::size_t c = 0; c < g.safe_set.count; ++c) {
    const Clause& clause = g.safe_set.clauses[c];
    w.u8(clause.count);
    w.u8(0);
    w.u16(0);
    for (std::size_t l = 0; l < clause.count; ++l) {
      const Literal& literal = clause.literals[l];
      w.u8(literal.dim);
      w.u8(static_cast<std::uint8_t>(literal.relation));
      w.u16(0);
      // The unused bound of a one-sided literal is encoded as 0, as the format requires.
      w.f32(literal.relation == Relation::kAtMost ? 0.0f : literal.lo);
      w.f32(literal.relation == Relation::kAtLeast ? 0.0f : literal.hi);
    }
  }
}

}  // namespace

std::size_t encoded_blob_size(const BlobContents& contents) {
  if (!dims_valid(contents.policy) || contents.gate.safe_set.count > kMaxClauses) return 0;
  // F = D + U must fit the model section's u8.
  if (contents.model.point_count != 0 && std::size_t{contents.policy.state_dim} + contents.policy.action_dim > 255) {
    return 0;
  }
  return layout::header::kSize + policy_size(contents.policy) + gate_size(contents) + model_size(contents) +
         layout::metadata::kSize + layout::kCrcSize;
}

EncodeResult encode_blob(const BlobContents& contents, std::uint8_t* out, std::size_t capacity) {
  EncodeResult result;
  result.error = check(contents);
  if (result.error != EncodeError::kOk) return result;
  const std::size_t total = encoded_blob_size(contents);
  if (total == 0) {
    result.error = EncodeError::kBadDims;
    return result;
  }
  if (out == nullptr || capacity < total) {
    result.error = EncodeError::kBufferTooSmall;
    return result;
  }
  Writer w(out);
  w.u8(layout::kMagic[0]);
  w.u8(layout::kMagic[1]);
  w.u8(layout::kMagic[2]);
  w.u8(layout::kMagic[3]);
  const bool with_model = contents.model.point_count != 0;
  w.u16(with_model ? layout::kFormatMajorModel : layout::kFormatMajor);
  w.u16(with_model ? layout::kFormatMinorModel : layout::kFormatMinor);
  w.u32(static_cast<std::uint32_t>(total));
  w.u32(layout::header::kSize);
  w.u32(static_cast<std::uint32_t>(policy_size(contents.policy)));
  w.u32(static_cast<std::uint32_t>(gate_size(contents)));
  w.u32(layout::metadata::kSize);
  w.u32(static_cast<std::uint32_t>(model_size(contents)));  // v1: the reserved 0
  const std::size_t policy_begin = w.pos();
  write_policy(w, contents.policy);
  write_gate(w, contents.gate, contents.policy.action_dim);
  if (with_model) write_model(w, contents.model, contents.policy.state_dim, contents.policy.action_dim);
  const std::size_t metadata_begin = w.pos();
  const MetadataDescription& m = contents.metadata;
  w.text(m.task_name, layout::metadata::kTaskNameSize);
  w.text(m.trainer_version, layout::metadata::kTrainerVersionSize);
  w.u64(m.seed);
  w.f32(m.predicted_risk);
  w.f32(m.risk_threshold);
  w.u8(m.export_forced ? layout::metadata::kFlagExportForced : 0);
  w.u8(0);
  w.u16(0);
  w.u64(fnv1a64(out + policy_begin, metadata_begin - policy_begin, layout::kFnvOffsetBasis));
  w.u32(crc32(out, w.pos()));

  result.validation = load_blob(out, total, nullptr);
  if (!result.validation.ok()) {
    result.error = EncodeError::kInvalidContents;
    return result;
  }
  result.size = total;
  return result;
}

}  // namespace safepilco
