// Blob format v1 and v2: a golden blob from the independent test writer, read back field by field and
// byte-identical to the lib encoder's output; and rejection of every corruption class with the
// specific error code: truncation at every length, every single-bit flip, wrong magic/version,
// oversized dims, NaN/Inf in every float, every semantic rule, reserved bytes, sizes.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "harness.h"
#include "safepilco/blob_encoder.h"
#include "safepilco/blob_loader.h"
#include "safepilco/crc32.h"
#include "spec.h"
#include "independent_writer.h"

using independent_writer::put_f32;
using independent_writer::put_u16;
using independent_writer::put_u32;
using safepilco::BlobError;
using safepilco::BlobField;
using safepilco::LoadResult;
using safepilco::Relation;

namespace {

constexpr std::size_t kCapacity = 4096;
std::uint8_t golden[kCapacity];
std::uint8_t work[kCapacity + 8];
safepilco::LoadedBlob loaded;

// Byte offsets of a spec's fields, from docs/blob-format.md (independent of blob_layout.h).
struct Offsets {
  explicit Offsets(const Spec& s) {
    const bool linear = s.linear();
    mean = 40;
    scale = mean + 4 * s.D;
    amplitude = scale + 4 * s.D;
    first_array = amplitude + 4 * s.U;  // weights (linear) or centres (rbf)
    lengthscales = first_array + 4 * s.N * s.D;
    policy_end = 40 + 4 * (2 * s.D + s.U + (linear ? s.U * s.D + s.U : s.N * s.D + s.U * s.D + s.U * s.N));
    gate = policy_end;
    action_lo = gate + 4;
    action_hi = action_lo + 4 * s.U;
    slew = action_hi + 4 * s.U;
    fallback = slew + 4 * s.U;
    clauses = fallback + 4 * s.U;
    std::size_t literals = 0;
    for (std::size_t c = 0; c < s.safe_set.count; ++c) literals += s.safe_set.clauses[c].count;
    metadata = clauses + 4 * s.safe_set.count + 12 * literals;
    total = metadata + 76 + 4;
  }
  std::size_t mean, scale, amplitude, first_array, lengthscales, policy_end;
  std::size_t gate, action_lo, action_hi, slew, fallback, clauses, metadata, total;
};

// The example of docs/blob-format.md: a 2-state, 1-action linear policy with every gate option.
Spec example_spec() {
  Spec s;
  s.D = 2, s.U = 1, s.N = 0;
  s.input_mean[0] = 0.5f, s.input_mean[1] = -1.0f;
  s.input_scale[0] = 2.0f, s.input_scale[1] = 0.25f;
  s.amplitude[0] = 3.0f;
  s.weights[0] = 1.5f, s.weights[1] = -0.75f;
  s.bias[0] = 0.125f;
  s.fallback_kind = safepilco::blob::FallbackKind::kConstant;
  s.fallback[0] = 0.0f;
  s.has_bounds = true, s.action_lo[0] = -2.0f, s.action_hi[0] = 2.5f;
  s.has_slew = true, s.slew[0] = 0.5f;
  s.safe_set.count = 2;
  s.safe_set.clauses[0].count = 2;
  s.safe_set.clauses[0].literals[0] = {0, Relation::kOutside, -1.0f, 1.0f};
  s.safe_set.clauses[0].literals[1] = {1, Relation::kAtLeast, 0.5f, 0.0f};
  s.safe_set.clauses[1].count = 1;
  s.safe_set.clauses[1].literals[0] = {1, Relation::kAtMost, 0.0f, 20.5f};
  std::strcpy(s.task, "example");
  std::strcpy(s.trainer, "0.1.0");
  s.seed = 42;
  s.risk = 0.01f, s.threshold = 0.05f;
  return s;
}

// A ~1 KB RBF blob (SafeCars size) with all gate parts, for the exhaustive corruption loops.
Spec corruption_spec() {
  Spec s = make_spec(kSizeCases[5], 7u);
  s.has_bounds = true, s.action_lo[0] = -1.0f, s.action_hi[0] = 1.0f;
  s.has_slew = true, s.slew[0] = 0.2f;
  s.fallback_kind = safepilco::blob::FallbackKind::kConstant, s.fallback[0] = 0.25f;
  s.safe_set.count = 2;
  s.safe_set.clauses[0].count = 2;
  s.safe_set.clauses[0].literals[0] = {0, Relation::kOutside, -0.5f, 0.5f};
  s.safe_set.clauses[0].literals[1] = {2, Relation::kOutside, -0.5f, 0.5f};
  s.safe_set.clauses[1].count = 1;
  s.safe_set.clauses[1].literals[0] = {3, Relation::kInside, -3.0f, 3.0f};
  return s;
}

bool expect(const std::uint8_t* blob, std::size_t size, BlobError error, BlobField field, const char* what) {
  const LoadResult r = safepilco::load_blob(blob, size, nullptr);
  const bool ok = r.error == error && (field == BlobField::kNone || r.field == field);
  harness::check(ok, "%s -> %s/%s (got %s/%s)", what, safepilco::to_string(error), safepilco::to_string(field),
                 safepilco::to_string(r.error), safepilco::to_string(r.field));
  return ok;
}

// Copies `source` to `work`, lets `patch` modify it, reseals it, and expects `error`.
template <typename Patch>
void expect_patched(const std::uint8_t* source, std::size_t size, Patch patch, BlobError error, BlobField field,
                    const char* what) {
  std::memcpy(work, source, size);
  patch(work);
  independent_writer::reseal(work, size);
  expect(work, size, error, field, what);
}

void test_crc() {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  harness::check(safepilco::crc32(check, 9) == 0xcbf43926u, "crc32(\"123456789\") == 0xcbf43926 (zlib check value)");
  harness::check(independent_writer::crc32_bitwise(check, 9) == 0xcbf43926u, "test writer crc32 check value");
  std::uint8_t bytes[257];
  for (std::size_t i = 0; i < sizeof bytes; ++i) bytes[i] = static_cast<std::uint8_t>(i * 37u + 11u);
  const std::uint32_t whole = safepilco::crc32(bytes, sizeof bytes);
  harness::check(whole == independent_writer::crc32_bitwise(bytes, sizeof bytes) &&
                     whole == safepilco::crc32(bytes + 100, 157, safepilco::crc32(bytes, 100)),
                 "crc32 nibble table == bitwise reference, and running CRC == whole CRC");
}

void test_golden() {
  const Spec spec = example_spec();
  const std::size_t size = independent_writer::write(spec, golden, kCapacity);
  const Offsets at(spec);
  if (std::getenv("SAFEPILCO_DUMP_EXAMPLE") != nullptr) {
    for (std::size_t i = 0; i < size; ++i) std::printf("%02x%s", golden[i], i % 16 == 15 ? "\n" : " ");
    std::printf("\n");
  }
  harness::check(size == at.total && size == 216, "example blob is 216 bytes (got %u)", static_cast<unsigned>(size));
  // Pinned: docs/blob-format.md shows this blob; a change of the format changes this CRC.
  harness::check(independent_writer::get_u32(golden + size - 4) == 0xa55ec643u,
                 "example blob CRC == 0xa55ec643 (zlib.crc32) (got 0x%08x)",
                 static_cast<unsigned>(independent_writer::get_u32(golden + size - 4)));
  std::uint8_t encoded[kCapacity];
  const safepilco::EncodeResult e = safepilco::encode_blob(contents_of(spec), encoded, kCapacity);
  harness::check(e.ok() && e.size == size && std::memcmp(encoded, golden, size) == 0,
                 "lib encoder output is byte-identical to the test writer's (%s)", safepilco::to_string(e.error));
  harness::check(safepilco::encoded_blob_size(contents_of(spec)) == size, "encoded_blob_size == written size");

  const LoadResult r = safepilco::load_blob(golden, size, &loaded);
  if (!harness::check(r.ok(), "golden blob loads (%s at %u)", safepilco::to_string(r.error),
                      static_cast<unsigned>(r.offset)))
    return;
  const safepilco::Policy& p = loaded.policy;
  harness::check(
      p.kind == safepilco::blob::PolicyKind::kLinear && p.state_dim == 2 && p.action_dim == 1 && p.basis_count == 0,
      "golden: kind and dims");
  // The scale is folded into the weights: W' = W / sigma = (0.75, -3).
  harness::check(p.amplitude(0) == 3.0f && p.linear.mean(0) == 0.5f && p.linear.mean(1) == -1.0f &&
                     p.linear.weights(0, 0) == 0.75f && p.linear.weights(0, 1) == -3.0f && p.linear.bias(0) == 0.125f,
                 "golden: amplitude, mean, folded weights, bias");
  const safepilco::GateSettings& g = loaded.gate;
  harness::check(g.flags == 3 && g.action_lo(0) == -2.0f && g.action_hi(0) == 2.5f && g.slew_limit(0) == 0.5f &&
                     g.fallback_kind == safepilco::blob::FallbackKind::kConstant && g.fallback_action(0) == 0.0f,
                 "golden: gate bounds, slew limit, fallback");
  const safepilco::SafeSet& set = g.safe_set;
  harness::check(set.count == 2 && set.clauses[0].count == 2 && set.clauses[1].count == 1 &&
                     set.clauses[0].literals[0].relation == Relation::kOutside &&
                     set.clauses[0].literals[0].lo == -1.0f && set.clauses[0].literals[1].dim == 1 &&
                     set.clauses[0].literals[1].relation == Relation::kAtLeast &&
                     set.clauses[1].literals[0].relation == Relation::kAtMost && set.clauses[1].literals[0].hi == 20.5f,
                 "golden: safe-set clauses and literals");
  const safepilco::BlobMetadata& m = loaded.metadata;
  harness::check(std::strcmp(m.task_name, "example") == 0 && std::strcmp(m.trainer_version, "0.1.0") == 0 &&
                     m.seed == 42 && m.predicted_risk == 0.01f && m.risk_threshold == 0.05f && !m.export_forced,
                 "golden: metadata");
  harness::check(
      m.content_id == (static_cast<std::uint64_t>(independent_writer::get_u32(golden + at.metadata + 72)) << 32 |
                       independent_writer::get_u32(golden + at.metadata + 68)),
      "golden: content id");
  float u;
  const float x[2] = {1.0f, -0.5f};
  p.evaluate(x, &u);
  const double expected = 3.0 * std::sin(1.5 * 0.25 - 0.75 * 2.0 + 0.125);
  harness::check(std::fabs(u - expected) < 1e-6, "golden: evaluate (%.7f, expected %.7f)", static_cast<double>(u),
                 expected);

  // Alignment and slot size do not matter.
  std::memcpy(work + 1, golden, size);
  expect(work + 1, size, BlobError::kOk, BlobField::kNone, "golden blob at an odd address");
  std::memcpy(work, golden, size);
  std::memset(work + size, 0xff, 8);
  expect(work, size + 8, BlobError::kOk, BlobField::kNone, "golden blob in a larger slot (trailing 0xff)");
}

void test_truncation_and_bit_flips() {
  const Spec spec = corruption_spec();
  std::uint8_t blob[kCapacity];
  const std::size_t size = independent_writer::write(spec, blob, kCapacity);
  expect(blob, size, BlobError::kOk, BlobField::kNone, "corruption base blob (SafeCars size, full gate) loads");
  std::size_t accepted = 0, wrong_code = 0;
  for (std::size_t n = 0; n < size; ++n) {
    const LoadResult r = safepilco::load_blob(blob, n, &loaded);
    accepted += r.ok();
    wrong_code += r.error != BlobError::kTruncated;
  }
  harness::check(accepted == 0 && wrong_code == 0,
                 "truncation at every length 0..%u: all refused as truncated (%u accepted, %u other codes)",
                 static_cast<unsigned>(size - 1), static_cast<unsigned>(accepted), static_cast<unsigned>(wrong_code));
  std::size_t flips = 0;
  accepted = 0;
  for (std::size_t byte = 0; byte < size; ++byte) {
    for (int bit = 0; bit < 8; ++bit, ++flips) {
      blob[byte] ^= static_cast<std::uint8_t>(1u << bit);
      if (safepilco::load_blob(blob, size, &loaded).ok()) {
        if (accepted++ == 0) harness::note("first accepted flip: byte %u bit %d", static_cast<unsigned>(byte), bit);
      }
      blob[byte] ^= static_cast<std::uint8_t>(1u << bit);
    }
  }
  harness::check(accepted == 0, "every single-bit flip of a %u-byte blob refused (%u flips, %u accepted)",
                 static_cast<unsigned>(size), static_cast<unsigned>(flips), static_cast<unsigned>(accepted));
  expect(blob, size, BlobError::kOk, BlobField::kNone, "base blob intact after the flip loop");
}

void test_header() {
  const Spec spec = example_spec();
  const std::size_t size = independent_writer::write(spec, golden, kCapacity);
  expect(nullptr, size, BlobError::kNullBuffer, BlobField::kNone, "null buffer");
  auto patch = [&](auto f, BlobError e, BlobField field, const char* what) {
    expect_patched(golden, size, f, e, field, what);
  };
  patch([](std::uint8_t* b) { b[0] = 'X'; }, BlobError::kBadMagic, BlobField::kMagic, "wrong magic byte 0");
  patch([](std::uint8_t* b) { b[3] = 'b'; }, BlobError::kBadMagic, BlobField::kMagic, "wrong magic byte 3");
  patch([](std::uint8_t* b) { put_u16(b + 4, 3); }, BlobError::kUnsupportedVersion, BlobField::kVersion,
        "format major 3");
  // Major 2 reads offset 28 as the model section's size: 0 here, and a v2 blob must have a model.
  patch(
      [](std::uint8_t* b) {
        put_u16(b + 4, 2);
        put_u16(b + 6, 1);
      },
      BlobError::kBadSectionSize, BlobField::kModelSize, "v1 bytes labelled 2.1 (model size 0)");
  patch([](std::uint8_t* b) { put_u16(b + 4, 0); }, BlobError::kUnsupportedVersion, BlobField::kVersion,
        "format major 0");
  patch([](std::uint8_t* b) { put_u16(b + 6, 1); }, BlobError::kUnsupportedVersion, BlobField::kVersion,
        "format minor 1 (newer)");
  patch([](std::uint8_t* b) { put_u32(b + 12, 28); }, BlobError::kBadHeaderSize, BlobField::kHeaderSize,
        "header size 28");
  patch([](std::uint8_t* b) { put_u32(b + 8, 0xfffffff0u); }, BlobError::kBadTotalSize, BlobField::kTotalSize,
        "total size 0xfffffff0");
  patch([](std::uint8_t* b) { put_u32(b + 16, independent_writer::get_u32(b + 16) + 4); }, BlobError::kBadTotalSize,
        BlobField::kTotalSize, "policy size + 4 (parts != total)");
  patch(
      [](std::uint8_t* b) {
        put_u32(b + 16, 0xfffffffcu);
        put_u32(b + 20, 0xb4u);
      },
      BlobError::kBadTotalSize, BlobField::kTotalSize, "section sizes that wrap around 32 bits");
  std::memcpy(work, golden, size);
  put_u32(work + 8, static_cast<std::uint32_t>(size + 4));
  expect(work, size, BlobError::kTruncated, BlobField::kTotalSize, "total size beyond the buffer");
  const Offsets at(spec);
  // Move 4 bytes from the gate to the policy section: parts still add up, sections do not.
  patch(
      [](std::uint8_t* b) {
        put_u32(b + 16, independent_writer::get_u32(b + 16) + 4);
        put_u32(b + 20, independent_writer::get_u32(b + 20) - 4);
      },
      BlobError::kBadSectionSize, BlobField::kPolicySize, "policy/gate boundary moved by 4 bytes");
  patch(
      [](std::uint8_t* b) {
        put_u32(b + 20, independent_writer::get_u32(b + 20) + 4);
        put_u32(b + 24, 72);
      },
      BlobError::kBadSectionSize, BlobField::kMetadataSize, "metadata size 72");
  patch([](std::uint8_t* b) { b[28] = 1; }, BlobError::kReservedNonZero, BlobField::kHeaderReserved, "header reserved");
  std::memcpy(work, golden, size);
  work[size - 1] ^= 0x80;
  expect(work, size, BlobError::kCrcMismatch, BlobField::kCrc, "CRC byte changed");
  std::memcpy(work, golden, size);
  work[at.metadata + 68] ^= 1;  // content id changed, CRC recomputed
  put_u32(work + size - 4, independent_writer::crc32_bitwise(work, size - 4));
  expect(work, size, BlobError::kContentIdMismatch, BlobField::kContentId, "content id changed (CRC valid)");
}

void test_dims() {
  const Spec spec = make_spec(kSizeCases[4], 3u);  // Swimmer 8/2/40
  std::uint8_t blob[kCapacity];
  const std::size_t size = independent_writer::write(spec, blob, kCapacity);
  auto patch = [&](auto f, BlobError e, BlobField field, const char* what) {
    expect_patched(blob, size, f, e, field, what);
  };
  patch([](std::uint8_t* b) { b[33] = safepilco::kMaxStateDim + 1; }, BlobError::kDimsTooLarge, BlobField::kStateDim,
        "state dim above capacity");
  patch([](std::uint8_t* b) { b[33] = 255; }, BlobError::kDimsTooLarge, BlobField::kStateDim, "state dim 255");
  patch([](std::uint8_t* b) { b[34] = safepilco::kMaxActionDim + 1; }, BlobError::kDimsTooLarge, BlobField::kActionDim,
        "action dim above capacity");
  patch([](std::uint8_t* b) { put_u16(b + 36, safepilco::kMaxBasis + 1); }, BlobError::kDimsTooLarge,
        BlobField::kBasisCount, "basis count above capacity");
  patch([](std::uint8_t* b) { put_u16(b + 36, 0xffff); }, BlobError::kDimsTooLarge, BlobField::kBasisCount,
        "basis count 65535");
  patch([](std::uint8_t* b) { b[33] = 0; }, BlobError::kBadDims, BlobField::kStateDim, "state dim 0");
  patch([](std::uint8_t* b) { b[34] = 0; }, BlobError::kBadDims, BlobField::kActionDim, "action dim 0");
  patch([](std::uint8_t* b) { put_u16(b + 36, 0); }, BlobError::kBadDims, BlobField::kBasisCount,
        "rbf with 0 basis functions");
  patch([](std::uint8_t* b) { b[32] = 1; }, BlobError::kBadDims, BlobField::kBasisCount,
        "linear kind with a basis count");
  patch([](std::uint8_t* b) { b[32] = 3; }, BlobError::kUnknownPolicyKind, BlobField::kPolicyKind, "policy kind 3");
  patch([](std::uint8_t* b) { b[33] = 7; }, BlobError::kBadSectionSize, BlobField::kPolicySize,
        "state dim 7 (size disagrees)");
  patch([](std::uint8_t* b) { b[35] = 1; }, BlobError::kReservedNonZero, BlobField::kPolicyReserved,
        "policy reserved byte 3");
  patch([](std::uint8_t* b) { b[39] = 1; }, BlobError::kReservedNonZero, BlobField::kPolicyReserved,
        "policy reserved u16");
}

// NaN, +Inf and -Inf in every float of every section; each refused (kNonFinite where the float is
// used, kReservedNonZero where a flag says it is unused).
void test_non_finite() {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  Spec rbf = corruption_spec();
  Spec linear = example_spec();
  for (const Spec* spec : {&rbf, &linear}) {
    std::uint8_t blob[kCapacity];
    const std::size_t size = independent_writer::write(*spec, blob, kCapacity);
    const Offsets at(*spec);
    std::size_t cases = 0, accepted = 0, wrong_code = 0;
    for (std::size_t offset = at.mean; offset < at.clauses; offset += 4) {
      if (offset == at.gate) continue;  // the gate head holds bytes, not a float
      for (float value : bad) {
        std::memcpy(work, blob, size);
        put_f32(work + offset, value);
        independent_writer::reseal(work, size);
        const LoadResult r = safepilco::load_blob(work, size, nullptr);
        ++cases;
        accepted += r.ok();
        if (r.error != BlobError::kNonFinite) {
          if (wrong_code++ == 0)
            harness::note("offset %u: %s", static_cast<unsigned>(offset), safepilco::to_string(r.error));
        }
      }
    }
    harness::check(accepted == 0 && wrong_code == 0,
                   "%s: NaN/+Inf/-Inf in each of the %u policy and gate floats refused as non_finite (%u cases)",
                   spec->task, static_cast<unsigned>(cases / 3), static_cast<unsigned>(cases));
  }
  // Literal bounds and the two risk values.
  const std::size_t size = independent_writer::write(rbf, golden, kCapacity);
  const Offsets at(rbf);
  const std::size_t literal0 = at.clauses + 4;
  const struct {
    std::size_t offset;
    BlobField field;
    const char* what;
  } fields[] = {
      {literal0 + 4, BlobField::kLiteralLo, "literal lo"},
      {literal0 + 8, BlobField::kLiteralHi, "literal hi"},
      {at.metadata + 56, BlobField::kPredictedRisk, "predicted risk"},
      {at.metadata + 60, BlobField::kRiskThreshold, "risk threshold"},
  };
  for (const auto& f : fields) {
    for (float value : bad) {
      char what[64];
      std::snprintf(what, sizeof what, "%s = %f", f.what, static_cast<double>(value));
      expect_patched(
          golden, size, [&](std::uint8_t* b) { put_f32(b + f.offset, value); }, BlobError::kNonFinite, f.field, what);
    }
  }
}

void test_semantics() {
  const Spec spec = corruption_spec();
  const std::size_t size = independent_writer::write(spec, golden, kCapacity);
  const Offsets at(spec);
  const std::size_t lit0 = at.clauses + 4;              // clause 0, literal 0
  const std::size_t clause1 = at.clauses + 4 + 2 * 12;  // clause 1 head
  auto f32 = [&](std::size_t offset, float v, BlobError e, BlobField field, const char* what) {
    expect_patched(
        golden, size, [&](std::uint8_t* b) { put_f32(b + offset, v); }, e, field, what);
  };
  auto u8 = [&](std::size_t offset, std::uint8_t v, BlobError e, BlobField field, const char* what) {
    expect_patched(
        golden, size, [&](std::uint8_t* b) { b[offset] = v; }, e, field, what);
  };
  f32(at.scale, 0.0f, BlobError::kNonPositive, BlobField::kInputScale, "input scale 0");
  f32(at.scale + 4, -1.0f, BlobError::kNonPositive, BlobField::kInputScale, "input scale -1");
  f32(at.scale, 1e-39f, BlobError::kValueOutOfRange, BlobField::kInputScale, "input scale 1e-39 (below 1e-9)");
  f32(at.amplitude, 0.0f, BlobError::kNonPositive, BlobField::kAmplitude, "amplitude 0");
  f32(at.lengthscales, -0.5f, BlobError::kNonPositive, BlobField::kRbfLengthscales, "lengthscale -0.5");
  f32(at.lengthscales + 4, 0.0f, BlobError::kNonPositive, BlobField::kRbfLengthscales, "lengthscale 0");
  f32(at.lengthscales, 1e-20f, BlobError::kValueOutOfRange, BlobField::kRbfLengthscales,
      "lengthscale 1e-20 (below 1e-9)");
  f32(at.lengthscales, 1e20f, BlobError::kValueOutOfRange, BlobField::kRbfLengthscales, "lengthscale 1e20 (above 1e9)");
  f32(at.first_array + 8, 2e9f, BlobError::kValueOutOfRange, BlobField::kRbfCentres, "centre 2e9 (above 1e9)");
  f32(at.mean, -2e9f, BlobError::kValueOutOfRange, BlobField::kInputMean, "input mean -2e9 (below -1e9)");
  f32(at.policy_end - 4, 1.5e9f, BlobError::kValueOutOfRange, BlobField::kRbfWeights,
      "last rbf weight 1.5e9 (above 1e9)");
  f32(at.action_lo, 2.0f, BlobError::kBoundsNotOrdered, BlobField::kActionHi, "action lo > hi");
  f32(at.slew, 0.0f, BlobError::kNonPositive, BlobField::kSlewLimit, "slew limit 0");
  f32(at.fallback, 1.5f, BlobError::kFallbackOutsideBounds, BlobField::kFallbackAction, "fallback above action hi");
  f32(at.fallback, -1.5f, BlobError::kFallbackOutsideBounds, BlobField::kFallbackAction, "fallback below action lo");
  f32(lit0 + 4, 1.0f, BlobError::kBoundsNotOrdered, BlobField::kLiteralHi, "literal lo > hi");
  u8(lit0, 4, BlobError::kLiteralDimOutOfRange, BlobField::kLiteralDim, "literal dim == state dim");
  u8(lit0 + 1, 0, BlobError::kUnknownRelation, BlobField::kLiteralRelation, "literal relation 0");
  u8(lit0 + 1, 5, BlobError::kUnknownRelation, BlobField::kLiteralRelation, "literal relation 5");
  u8(lit0 + 1, 3, BlobError::kReservedNonZero, BlobField::kLiteralLo, "at-most literal with lo != 0");
  u8(lit0 + 1, 4, BlobError::kReservedNonZero, BlobField::kLiteralHi, "at-least literal with hi != 0");
  u8(lit0 + 2, 1, BlobError::kReservedNonZero, BlobField::kLiteralReserved, "literal reserved");
  u8(at.clauses, 0, BlobError::kBadLiteralCount, BlobField::kLiteralCount, "clause with 0 literals");
  u8(at.clauses, safepilco::kMaxLiteralsPerClause + 1, BlobError::kBadLiteralCount, BlobField::kLiteralCount,
     "clause with too many literals");
  u8(at.clauses, 1, BlobError::kReservedNonZero, BlobField::kClauseReserved,
     "clause literal count 1 (next literal read as a clause)");
  u8(clause1 + 2, 1, BlobError::kReservedNonZero, BlobField::kClauseReserved, "clause reserved");
  u8(at.gate + 2, safepilco::kMaxClauses + 1, BlobError::kTooManyClauses, BlobField::kClauseCount, "too many clauses");
  u8(at.gate + 2, 3, BlobError::kBadSectionSize, BlobField::kGateSize, "clause count 3 (runs past the section)");
  u8(at.gate + 2, 1, BlobError::kBadSectionSize, BlobField::kGateSize, "clause count 1 (bytes left over)");
  u8(at.gate, 2, BlobError::kUnknownFallbackKind, BlobField::kFallbackKind, "fallback kind 2");
  u8(at.gate, 0, BlobError::kReservedNonZero, BlobField::kFallbackAction, "firmware fallback with a fallback action");
  u8(at.gate + 1, 0x04, BlobError::kReservedNonZero, BlobField::kGateFlags, "unknown gate flag");
  u8(at.gate + 1, 0x02, BlobError::kReservedNonZero, BlobField::kActionLo, "bounds flag off, bounds present");
  u8(at.gate + 1, 0x01, BlobError::kReservedNonZero, BlobField::kSlewLimit, "slew flag off, slew limit present");
  u8(at.gate + 3, 1, BlobError::kReservedNonZero, BlobField::kGateReserved, "gate reserved");
  const std::size_t m = at.metadata;
  u8(m + 0, 0x07, BlobError::kBadString, BlobField::kTaskName, "task name with a control character");
  u8(m + 0, 0xc3, BlobError::kBadString, BlobField::kTaskName, "task name with a non-ASCII byte");
  u8(m + 30, 'x', BlobError::kBadString, BlobField::kTaskName, "task name with bytes after the NUL");
  expect_patched(
      golden, size, [&](std::uint8_t* b) { std::memset(b + m, 'a', 32); }, BlobError::kBadString, BlobField::kTaskName,
      "task name without NUL");
  expect_patched(
      golden, size, [&](std::uint8_t* b) { std::memset(b + m + 32, 'v', 16); }, BlobError::kBadString,
      BlobField::kTrainerVersion, "trainer version without NUL");
  f32(m + 56, -0.01f, BlobError::kRiskOutOfRange, BlobField::kPredictedRisk, "predicted risk -0.01");
  f32(m + 60, 1.5f, BlobError::kRiskOutOfRange, BlobField::kRiskThreshold, "risk threshold 1.5");
  f32(m + 56, 0.5f, BlobError::kRiskAboveThreshold, BlobField::kPredictedRisk, "risk 0.5 > threshold 0.05, not forced");
  expect_patched(
      golden, size,
      [&](std::uint8_t* b) {
        put_f32(b + m + 56, 0.5f);
        b[m + 64] = 1;
      },
      BlobError::kOk, BlobField::kNone, "risk 0.5 > threshold 0.05, forced export");
  u8(m + 64, 0x02, BlobError::kReservedNonZero, BlobField::kMetadataFlags, "unknown metadata flag");
  u8(m + 66, 1, BlobError::kReservedNonZero, BlobField::kMetadataReserved, "metadata reserved");
}

void test_encoder_errors() {
  Spec spec = example_spec();
  std::uint8_t out[kCapacity];
  safepilco::BlobContents c = contents_of(spec);
  harness::check(safepilco::encode_blob(c, out, 100).error == safepilco::EncodeError::kBufferTooSmall,
                 "encoder: buffer too small");
  c.policy.linear_bias = nullptr;
  harness::check(safepilco::encode_blob(c, out, kCapacity).error == safepilco::EncodeError::kMissingArray,
                 "encoder: missing array");
  c = contents_of(spec);
  c.policy.state_dim = 0;
  harness::check(safepilco::encode_blob(c, out, kCapacity).error == safepilco::EncodeError::kBadDims,
                 "encoder: zero state dim");
  c = contents_of(spec);
  c.metadata.task_name = "a task name that is far too long for its field";
  harness::check(safepilco::encode_blob(c, out, kCapacity).error == safepilco::EncodeError::kStringTooLong,
                 "encoder: task name too long");
  spec.input_scale[1] = -1.0f;
  const safepilco::EncodeResult r = safepilco::encode_blob(contents_of(spec), out, kCapacity);
  harness::check(r.error == safepilco::EncodeError::kInvalidContents && r.validation.error == BlobError::kNonPositive &&
                     r.validation.field == BlobField::kInputScale && r.validation.index == 1 && r.size == 0,
                 "encoder: negative scale refused with the loader's verdict (input_scale[1])");
}

// ---- Blob v2: the model section (docs/blob-format.md, "Model section") ----

ModelSpec model_storage;  // large: static, never on a board's stack
safepilco::GateModel loaded_model;

// Offsets of the model section's arrays from docs/blob-format.md (not from blob_layout.h).
struct ModelOffsets {
  ModelOffsets(const Spec& s, std::size_t M) {
    const std::size_t F = s.D + s.U, E = s.D;
    const Offsets v1(s);
    head = v1.metadata;  // the model section sits between the gate and the metadata
    input_mean = head + 8;
    input_scale = input_mean + 4 * F;
    target_mean = input_scale + 4 * F;
    target_scale = target_mean + 4 * E;
    inducing = target_scale + 4 * E;
    lengthscales = inducing + 4 * M * F;
    signal_variance = lengthscales + 4 * E * F;
    noise_variance = signal_variance + 4 * E;
    beta = noise_variance + 4 * E;
    variance_factor = beta + 4 * E * M;
    end = variance_factor + 4 * E * (M * (M + 1) / 2);
    metadata = end;
    total = metadata + 76 + 4;
  }
  std::size_t head, input_mean, input_scale, target_mean, target_scale, inducing, lengthscales, signal_variance,
      noise_variance, beta, variance_factor, end, metadata, total;
};

// The v2 example of docs/blob-format.md: the v1 example with a 2-point model (F = 3, E = 2).
Spec example_v2_spec() {
  Spec s = example_spec();
  ModelSpec& m = model_storage;
  m = ModelSpec{};
  m.M = 2;
  const float input_mean[] = {0.5f, -1.0f, 0.0f}, input_scale[] = {2.0f, 0.25f, 1.0f};
  const float inducing[] = {-1.0f, 0.5f, 0.0f, 1.0f, -0.5f, 0.25f};
  const float lengthscales[] = {1.0f, 2.0f, 0.5f, 1.5f, 1.0f, 4.0f};
  const float beta[] = {0.5f, -0.25f, 1.0f, 0.125f};
  const float variance_factor[] = {0.75f, -0.125f, 0.5f, 1.0f, 0.0f, 0.25f};  // by columns: G = (0.75; -0.125, 0.5)
  std::memcpy(m.input_mean, input_mean, sizeof input_mean);
  std::memcpy(m.input_scale, input_scale, sizeof input_scale);
  m.target_mean[0] = 0.0f, m.target_mean[1] = 0.0625f;
  m.target_scale[0] = 0.5f, m.target_scale[1] = 2.0f;
  std::memcpy(m.inducing, inducing, sizeof inducing);
  std::memcpy(m.lengthscales, lengthscales, sizeof lengthscales);
  m.signal_variance[0] = 1.0f, m.signal_variance[1] = 0.5f;
  m.noise_variance[0] = 0.015625f, m.noise_variance[1] = 0.0078125f;
  std::memcpy(m.beta, beta, sizeof beta);
  std::memcpy(m.variance_factor, variance_factor, sizeof variance_factor);
  s.model = &m;
  return s;
}

void test_model_golden() {
  const Spec spec = example_v2_spec();
  const std::size_t size = independent_writer::write(spec, golden, kCapacity);
  const ModelOffsets at(spec, 2);
  if (std::getenv("SAFEPILCO_DUMP_EXAMPLE") != nullptr) {
    for (std::size_t i = 0; i < size; ++i) std::printf("%02x%s", golden[i], i % 16 == 15 ? "\n" : " ");
    std::printf("\n");
  }
  // 216 + 8 + 4 (2*3 + 2*2 + 2*3 + 2*3 + 2*2 + 2*2 + 2*3) = 216 + 8 + 144 = 368.
  harness::check(size == at.total && size == 368, "v2 example blob is 368 bytes (got %u)", static_cast<unsigned>(size));
  harness::check(golden[4] == 2 && golden[5] == 0 && golden[6] == 1 && golden[7] == 0 &&
                     independent_writer::get_u32(golden + 28) == 152,
                 "v2 example: version 2.1, model size 152 at offset 28");
  // Pinned: docs/blob-format.md shows this blob.
  harness::check(independent_writer::get_u32(golden + size - 4) == 0x085a5914u,
                 "v2 example blob CRC == 0x085a5914 (zlib.crc32) (got 0x%08x)",
                 static_cast<unsigned>(independent_writer::get_u32(golden + size - 4)));
  std::uint8_t encoded[kCapacity];
  const safepilco::EncodeResult e = safepilco::encode_blob(contents_of(spec), encoded, kCapacity);
  harness::check(e.ok() && e.size == size && std::memcmp(encoded, golden, size) == 0,
                 "v2: lib encoder output is byte-identical to the test writer's (%s)", safepilco::to_string(e.error));
  harness::check(safepilco::encoded_blob_size(contents_of(spec)) == size, "v2: encoded_blob_size == written size");
  const LoadResult r = safepilco::load_blob(golden, size, &loaded, &loaded_model);
  if (!harness::check(r.ok(), "v2 example loads (%s/%s at %u)", safepilco::to_string(r.error),
                      safepilco::to_string(r.field), static_cast<unsigned>(r.offset)))
    return;
  const safepilco::GateModel& m = loaded_model;
  const ModelSpec& want = *spec.model;
  harness::check(m.present() && m.input_dim == 3 && m.output_dim == 2 && m.point_count == 2, "v2: model dims");
  bool same = std::memcmp(m.input_mean, want.input_mean, 3 * 4) == 0 &&
              std::memcmp(m.input_scale, want.input_scale, 3 * 4) == 0 &&
              std::memcmp(m.target_mean, want.target_mean, 2 * 4) == 0 &&
              std::memcmp(m.target_scale, want.target_scale, 2 * 4) == 0 &&
              std::memcmp(m.inducing, want.inducing, 6 * 4) == 0 &&
              std::memcmp(m.lengthscales, want.lengthscales, 6 * 4) == 0 &&
              std::memcmp(m.signal_variance, want.signal_variance, 2 * 4) == 0 &&
              std::memcmp(m.noise_variance, want.noise_variance, 2 * 4) == 0 &&
              std::memcmp(m.beta, want.beta, 4 * 4) == 0 &&
              std::memcmp(m.variance_factor, want.variance_factor, 6 * 4) == 0;
  harness::check(same, "v2: every model array read back exactly");
  harness::check(loaded.metadata.format_major == 2 && loaded.metadata.model_points == 2 &&
                     std::strcmp(loaded.metadata.task_name, "example") == 0,
                 "v2: metadata (format 2, 2 model points, task)");
  // The content id covers the model section: a model float changed with the CRC resealed by hand
  // (content id left as it was) is refused.
  std::memcpy(work, golden, size);
  put_f32(work + at.beta, 0.75f);
  put_u32(work + size - 4, independent_writer::crc32_bitwise(work, size - 4));
  expect(work, size, BlobError::kContentIdMismatch, BlobField::kContentId, "v2: model changed, content id not");
  // Without the model output the blob still validates completely; a v1 blob leaves no model.
  expect(golden, size, BlobError::kOk, BlobField::kNone, "v2 example loads without a model destination");
  const std::size_t v1_size = independent_writer::write(example_spec(), work, kCapacity);
  const LoadResult r1 = safepilco::load_blob(work, v1_size, &loaded, &loaded_model);
  harness::check(
      r1.ok() && !loaded_model.present() && loaded.metadata.format_major == 1 && loaded.metadata.model_points == 0,
      "v1 example with a model destination: loads, no model, format 1");
  std::memcpy(work + 1, golden, size);
  expect(work + 1, size, BlobError::kOk, BlobField::kNone, "v2 example at an odd address");
}

void test_model_rules() {
  const Spec spec = example_v2_spec();
  const std::size_t size = independent_writer::write(spec, golden, kCapacity);
  const ModelOffsets at(spec, 2);
  auto patch = [&](auto f, BlobError e, BlobField field, const char* what) {
    expect_patched(golden, size, f, e, field, what);
  };
  auto f32 = [&](std::size_t offset, float v, BlobError e, BlobField field, const char* what) {
    patch([&](std::uint8_t* b) { put_f32(b + offset, v); }, e, field, what);
  };
  auto u8 = [&](std::size_t offset, std::uint8_t v, BlobError e, BlobField field, const char* what) {
    patch([&](std::uint8_t* b) { b[offset] = v; }, e, field, what);
  };
  patch([](std::uint8_t* b) { put_u16(b + 6, 2); }, BlobError::kUnsupportedVersion, BlobField::kVersion,
        "v2: minor 2 (newer)");
  // 2.0 held iK itself where 2.1 holds its factor: refused, not misread.
  patch([](std::uint8_t* b) { put_u16(b + 6, 0); }, BlobError::kUnsupportedVersion, BlobField::kVersion,
        "v2: minor 0 (2.0, withdrawn)");
  // Major 1 does not count offset 28 as a section: the parts no longer add up to the total.
  patch(
      [](std::uint8_t* b) {
        put_u16(b + 4, 1);
        put_u16(b + 6, 0);
      },
      BlobError::kBadTotalSize, BlobField::kTotalSize, "v2 bytes labelled 1.0 (parts != total)");
  patch(
      [](std::uint8_t* b) {
        put_u32(b + 28, 4);
        put_u32(b + 20, independent_writer::get_u32(b + 20) + 148);
      },
      BlobError::kBadSectionSize, BlobField::kModelSize, "v2: model size 4 (below its head)");
  patch(
      [](std::uint8_t* b) {
        put_u32(b + 28, independent_writer::get_u32(b + 28) - 4);
        put_u32(b + 20, independent_writer::get_u32(b + 20) + 4);
      },
      BlobError::kBadSectionSize, BlobField::kGateSize, "v2: gate/model boundary moved by 4 bytes");
  patch([](std::uint8_t* b) { put_u32(b + 28, independent_writer::get_u32(b + 28) + 4); }, BlobError::kBadTotalSize,
        BlobField::kTotalSize, "v2: model size + 4 (parts != total)");
  u8(at.head + 0, 4, BlobError::kModelDimsMismatch, BlobField::kModelInputDim, "model input dim != D + U");
  u8(at.head + 1, 3, BlobError::kModelDimsMismatch, BlobField::kModelOutputDim, "model output dim != D");
  patch([&](std::uint8_t* b) { put_u16(b + at.head + 2, 0); }, BlobError::kBadDims, BlobField::kModelPointCount,
        "model with 0 points");
  patch([&](std::uint8_t* b) { put_u16(b + at.head + 2, safepilco::kMaxGatePoints + 1); }, BlobError::kDimsTooLarge,
        BlobField::kModelPointCount, "model points above capacity");
  patch([&](std::uint8_t* b) { put_u16(b + at.head + 2, 3); }, BlobError::kBadSectionSize, BlobField::kModelSize,
        "model points 3 (size disagrees)");
  u8(at.head + 4, 1, BlobError::kReservedNonZero, BlobField::kModelReserved, "model reserved byte 4");
  u8(at.head + 7, 1, BlobError::kReservedNonZero, BlobField::kModelReserved, "model reserved byte 7");
  f32(at.input_scale + 4, 0.0f, BlobError::kNonPositive, BlobField::kModelInputScale, "model input scale 0");
  f32(at.target_scale, -1.0f, BlobError::kNonPositive, BlobField::kModelTargetScale, "model target scale -1");
  f32(at.lengthscales + 8, 0.0f, BlobError::kNonPositive, BlobField::kModelLengthscales, "model lengthscale 0");
  f32(at.lengthscales, 1e-20f, BlobError::kValueOutOfRange, BlobField::kModelLengthscales,
      "model lengthscale 1e-20 (below 1e-9)");
  f32(at.signal_variance + 4, -0.5f, BlobError::kNonPositive, BlobField::kModelSignalVariance,
      "model signal variance -0.5");
  f32(at.noise_variance, 0.0f, BlobError::kNonPositive, BlobField::kModelNoiseVariance, "model noise variance 0");
  f32(at.noise_variance, 2e9f, BlobError::kValueOutOfRange, BlobField::kModelNoiseVariance,
      "model noise variance 2e9 (above 1e9)");
  f32(at.input_mean, -2e9f, BlobError::kValueOutOfRange, BlobField::kModelInputMean, "model input mean -2e9");
  f32(at.target_mean + 4, 2e9f, BlobError::kValueOutOfRange, BlobField::kModelTargetMean, "model target mean 2e9");
  f32(at.inducing + 20, 2e9f, BlobError::kValueOutOfRange, BlobField::kModelInducing, "last inducing value 2e9");
  f32(at.beta, -2e9f, BlobError::kValueOutOfRange, BlobField::kModelBeta, "model beta -2e9");
  // The variance factor is a Cholesky factor: its diagonal positive, the rest bounded.
  f32(at.end - 4, 2e9f, BlobError::kValueOutOfRange, BlobField::kModelVarianceFactor,
      "last variance factor value (a diagonal) 2e9");
  f32(at.variance_factor + 4, -2e9f, BlobError::kValueOutOfRange, BlobField::kModelVarianceFactor,
      "variance factor off-diagonal -2e9");
  f32(at.variance_factor + 4, -0.5f, BlobError::kOk, BlobField::kNone, "variance factor off-diagonal -0.5 accepted");
  f32(at.variance_factor, -0.5f, BlobError::kNonPositive, BlobField::kModelVarianceFactor,
      "variance factor diagonal -0.5");
  f32(at.variance_factor + 8, 0.0f, BlobError::kNonPositive, BlobField::kModelVarianceFactor,
      "variance factor diagonal 0");
  f32(at.variance_factor + 20, 1e-20f, BlobError::kValueOutOfRange, BlobField::kModelVarianceFactor,
      "second output's last diagonal 1e-20 (below 1e-9)");
  std::memcpy(work, golden, size);
  put_f32(work + at.variance_factor + 12, 0.0f);
  independent_writer::reseal(work, size);
  const LoadResult diagonal = safepilco::load_blob(work, size, nullptr);
  harness::check(diagonal.error == BlobError::kNonPositive && diagonal.field == BlobField::kModelVarianceFactor &&
                     diagonal.index == 3 && diagonal.offset == at.variance_factor + 12,
                 "the second output's first diagonal 0: index 3 counts across the outputs (index %u, offset %u)",
                 static_cast<unsigned>(diagonal.index), static_cast<unsigned>(diagonal.offset));
  // NaN, +Inf, -Inf in every model float: non_finite, naming the array.
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  const struct {
    std::size_t begin, end;
    BlobField field;
  } arrays[] = {
      {at.input_mean, at.input_scale, BlobField::kModelInputMean},
      {at.input_scale, at.target_mean, BlobField::kModelInputScale},
      {at.target_mean, at.target_scale, BlobField::kModelTargetMean},
      {at.target_scale, at.inducing, BlobField::kModelTargetScale},
      {at.inducing, at.lengthscales, BlobField::kModelInducing},
      {at.lengthscales, at.signal_variance, BlobField::kModelLengthscales},
      {at.signal_variance, at.noise_variance, BlobField::kModelSignalVariance},
      {at.noise_variance, at.beta, BlobField::kModelNoiseVariance},
      {at.beta, at.variance_factor, BlobField::kModelBeta},
      {at.variance_factor, at.end, BlobField::kModelVarianceFactor},
  };
  std::size_t cases = 0, wrong = 0;
  for (const auto& a : arrays) {
    for (std::size_t offset = a.begin; offset < a.end; offset += 4) {
      for (float value : bad) {
        std::memcpy(work, golden, size);
        put_f32(work + offset, value);
        independent_writer::reseal(work, size);
        const LoadResult r = safepilco::load_blob(work, size, nullptr);
        ++cases;
        if (r.error != BlobError::kNonFinite || r.field != a.field || r.offset != offset) {
          if (wrong++ == 0)
            harness::note("offset %u: %s/%s", static_cast<unsigned>(offset), safepilco::to_string(r.error),
                          safepilco::to_string(r.field));
        }
      }
    }
  }
  harness::check(cases == 3 * 36 && wrong == 0,
                 "NaN/+Inf/-Inf in each of the 36 model floats: non_finite with its field and offset (%u cases)",
                 static_cast<unsigned>(cases));
  // Encoder: a model without one of its arrays.
  safepilco::BlobContents c = contents_of(spec);
  c.model.variance_factor = nullptr;
  std::uint8_t out[kCapacity];
  harness::check(safepilco::encode_blob(c, out, kCapacity).error == safepilco::EncodeError::kMissingArray,
                 "encoder: model without its variance factor");
  c = contents_of(spec);
  c.model.point_count = safepilco::kMaxGatePoints + 1;
  const safepilco::EncodeResult too_many = safepilco::encode_blob(c, out, sizeof out);
  harness::check(!too_many.ok(), "encoder: model above capacity refused (%s)", safepilco::to_string(too_many.error));
}

// A SafeCars-sized policy with a 4-point model: truncation at every length and every bit flip.
void test_model_corruption() {
  Spec spec = corruption_spec();
  make_model_spec(model_storage, spec.D, spec.U, 4, 11u);
  spec.model = &model_storage;
  std::uint8_t blob[kCapacity];
  const std::size_t size = independent_writer::write(spec, blob, kCapacity);
  if (!expect(blob, size, BlobError::kOk, BlobField::kNone, "v2 corruption base blob (SafeCars, M = 4) loads")) return;
  std::size_t accepted = 0, wrong_code = 0;
  for (std::size_t n = 0; n < size; ++n) {
    const LoadResult r = safepilco::load_blob(blob, n, &loaded, &loaded_model);
    accepted += r.ok();
    wrong_code += r.error != BlobError::kTruncated;
  }
  harness::check(accepted == 0 && wrong_code == 0, "v2: truncation at every length 0..%u refused as truncated",
                 static_cast<unsigned>(size - 1));
  std::size_t flips = 0;
  accepted = 0;
  for (std::size_t byte = 0; byte < size; ++byte) {
    for (int bit = 0; bit < 8; ++bit, ++flips) {
      blob[byte] ^= static_cast<std::uint8_t>(1u << bit);
      if (safepilco::load_blob(blob, size, nullptr).ok()) {
        if (accepted++ == 0) harness::note("first accepted flip: byte %u bit %d", static_cast<unsigned>(byte), bit);
      }
      blob[byte] ^= static_cast<std::uint8_t>(1u << bit);
    }
  }
  harness::check(accepted == 0, "v2: every single-bit flip of a %u-byte blob refused (%u flips, %u accepted)",
                 static_cast<unsigned>(size), static_cast<unsigned>(flips), static_cast<unsigned>(accepted));
}

}  // namespace

int main() {
  test_crc();
  test_golden();
  test_truncation_and_bit_flips();
  test_header();
  test_dims();
  test_non_finite();
  test_semantics();
  test_encoder_errors();
  test_model_golden();
  test_model_rules();
  test_model_corruption();
  return harness::finish();
}
