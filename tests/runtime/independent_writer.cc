#include "independent_writer.h"

#include <cstring>

namespace independent_writer {
namespace {

class Out {
 public:
  Out(std::uint8_t* p, std::size_t capacity) : p_(p), capacity_(capacity) {}
  void u8(std::uint32_t v) {
    if (n_ < capacity_) p_[n_] = static_cast<std::uint8_t>(v);
    ++n_;
  }
  void u16(std::uint32_t v) { u8(v), u8(v >> 8); }
  void u32(std::uint32_t v) { u16(v), u16(v >> 16); }
  void u64(std::uint64_t v) { u32(static_cast<std::uint32_t>(v)), u32(static_cast<std::uint32_t>(v >> 32)); }
  void f32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  }
  void floats(const float* v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) f32(v[i]);
  }
  void zeros(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) u8(0);
  }
  void text(const char* s, std::size_t field) {
    const std::size_t n = std::strlen(s);
    for (std::size_t i = 0; i < field; ++i) u8(i < n ? static_cast<std::uint8_t>(s[i]) : 0);
  }
  std::size_t size() const { return n_; }
  bool fits() const { return n_ <= capacity_; }

 private:
  std::uint8_t* p_;
  std::size_t capacity_;
  std::size_t n_ = 0;
};

std::uint64_t fnv1a(const std::uint8_t* p, std::size_t n) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

}  // namespace

std::uint32_t crc32_bitwise(const std::uint8_t* data, std::size_t size) {
  std::uint32_t crc = 0xffffffffu;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = (crc & 1u) ? (crc >> 1) ^ 0xedb88320u : crc >> 1;
  }
  return ~crc;
}

std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  put_u16(p, static_cast<std::uint16_t>(v));
  put_u16(p + 2, static_cast<std::uint16_t>(v >> 16));
}
void put_f32(std::uint8_t* p, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  put_u32(p, bits);
}

void reseal(std::uint8_t* blob, std::size_t size) {
  // Section sizes as the (possibly patched) header states them, where they fit the blob. Version
  // 2 has the model section's size at offset 28 (version 1's reserved word).
  const std::uint64_t policy = get_u32(blob + 16);
  const std::uint64_t gate = get_u32(blob + 20);
  const std::uint64_t model = (blob[4] | blob[5] << 8) == 2 ? get_u32(blob + 28) : 0;
  if (32 + policy + gate + model + 76 + 4 <= size) {
    const std::uint64_t id = fnv1a(blob + 32, static_cast<std::size_t>(policy + gate + model));
    std::uint8_t* meta = blob + 32 + policy + gate + model;
    put_u32(meta + 68, static_cast<std::uint32_t>(id));
    put_u32(meta + 72, static_cast<std::uint32_t>(id >> 32));
  }
  put_u32(blob + size - 4, crc32_bitwise(blob, size - 4));
}

std::size_t write(const Spec& s, std::uint8_t* out, std::size_t capacity) {
  const bool linear = s.linear();
  const std::size_t policy = 8 + 4 * (2 * s.D + s.U + (linear ? s.U * s.D + s.U : s.N * s.D + s.U * s.D + s.U * s.N));
  std::size_t literals = 0;
  for (std::size_t c = 0; c < s.safe_set.count; ++c) literals += s.safe_set.clauses[c].count;
  const std::size_t gate = 4 + 16 * s.U + 4 * s.safe_set.count + 12 * literals;
  // Model section (version 2.1): an 8-byte head and the float arrays of docs/blob-format.md.
  const ModelSpec* m = s.model;
  const std::size_t F = s.D + s.U, E = s.D, M = m != nullptr ? m->M : 0, P = M * (M + 1) / 2;
  const std::size_t model = m == nullptr ? 0 : 8 + 4 * (2 * F + 2 * E + M * F + E * F + 2 * E + E * M + E * P);
  const std::size_t total = 32 + policy + gate + model + 76 + 4;
  Out o(out, capacity);
  // Header.
  o.u8('S'), o.u8('P'), o.u8('C'), o.u8('B');
  o.u16(m != nullptr ? 2 : 1), o.u16(m != nullptr ? 1 : 0);  // 2.1 with a model, 1.0 without
  o.u32(static_cast<std::uint32_t>(total));
  o.u32(32);
  o.u32(static_cast<std::uint32_t>(policy));
  o.u32(static_cast<std::uint32_t>(gate));
  o.u32(76);
  o.u32(static_cast<std::uint32_t>(model));  // version 1: reserved, 0
  // Policy.
  o.u8(linear ? 1 : 2), o.u8(static_cast<std::uint32_t>(s.D)), o.u8(static_cast<std::uint32_t>(s.U)), o.u8(0);
  o.u16(static_cast<std::uint32_t>(s.N)), o.u16(0);
  o.floats(s.input_mean, s.D);
  o.floats(s.input_scale, s.D);
  o.floats(s.amplitude, s.U);
  if (linear) {
    o.floats(s.weights, s.U * s.D);
    o.floats(s.bias, s.U);
  } else {
    o.floats(s.centres, s.N * s.D);
    o.floats(s.lengthscales, s.U * s.D);
    o.floats(s.weights, s.U * s.N);
  }
  // Gate.
  const bool constant = s.fallback_kind == safepilco::blob::FallbackKind::kConstant;
  o.u8(constant ? 1 : 0);
  o.u8((s.has_bounds ? 1 : 0) | (s.has_slew ? 2 : 0));
  o.u8(s.safe_set.count);
  o.u8(0);
  if (s.has_bounds) {
    o.floats(s.action_lo, s.U);
    o.floats(s.action_hi, s.U);
  } else {
    o.zeros(8 * s.U);
  }
  if (s.has_slew)
    o.floats(s.slew, s.U);
  else
    o.zeros(4 * s.U);
  if (constant)
    o.floats(s.fallback, s.U);
  else
    o.zeros(4 * s.U);
  for (std::size_t c = 0; c < s.safe_set.count; ++c) {
    const safepilco::Clause& clause = s.safe_set.clauses[c];
    o.u8(clause.count), o.u8(0), o.u16(0);
    for (std::size_t l = 0; l < clause.count; ++l) {
      const safepilco::Literal& lit = clause.literals[l];
      o.u8(lit.dim), o.u8(static_cast<std::uint32_t>(lit.relation)), o.u16(0);
      o.f32(lit.relation == safepilco::Relation::kAtMost ? 0.0f : lit.lo);
      o.f32(lit.relation == safepilco::Relation::kAtLeast ? 0.0f : lit.hi);
    }
  }
  if (m != nullptr) {
    o.u8(static_cast<std::uint32_t>(F)), o.u8(static_cast<std::uint32_t>(E)), o.u16(static_cast<std::uint32_t>(M));
    o.u32(0);
    o.floats(m->input_mean, F);
    o.floats(m->input_scale, F);
    o.floats(m->target_mean, E);
    o.floats(m->target_scale, E);
    o.floats(m->inducing, M * F);
    o.floats(m->lengthscales, E * F);
    o.floats(m->signal_variance, E);
    o.floats(m->noise_variance, E);
    o.floats(m->beta, E * M);
    o.floats(m->variance_factor, E * P);
  }
  // Metadata.
  o.text(s.task, 32);
  o.text(s.trainer, 16);
  o.u64(s.seed);
  o.f32(s.risk);
  o.f32(s.threshold);
  o.u8(s.forced ? 1 : 0), o.u8(0), o.u16(0);
  o.u64(0);  // content id, sealed below
  o.u32(0);  // CRC, sealed below
  if (!o.fits() || o.size() != total) return 0;
  reseal(out, total);
  return total;
}

}  // namespace independent_writer
