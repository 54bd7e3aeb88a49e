// Blob loader: validates a format-v1 or v2 blob completely (header, sizes against the buffer with
// overflow-safe arithmetic, CRC, capacity, every float, every semantic rule) and only then hands
// out its content. Reads bytes one by one (memcpy), so any alignment works; never reads outside
// data[0 .. size).
#ifndef SAFEPILCO_BLOB_LOADER_H_
#define SAFEPILCO_BLOB_LOADER_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_error.h"
#include "safepilco/blob_layout.h"
#include "safepilco/gate_model.h"
#include "safepilco/policy.h"
#include "safepilco/safe_set.h"

namespace safepilco {

// The gate part of a blob, as the safety gate uses it.
struct GateSettings {
  std::uint8_t flags = 0;  // blob::gate::kFlag*
  ActionVector action_lo;  // valid when flags & kFlagActionBounds
  ActionVector action_hi;
  ActionVector slew_limit;  // valid when flags & kFlagSlewLimit
  blob::FallbackKind fallback_kind = blob::FallbackKind::kFirmware;
  ActionVector fallback_action;  // valid when fallback_kind == kConstant
  SafeSet safe_set;
};

struct BlobMetadata {
  char task_name[blob::metadata::kTaskNameSize] = {};  // NUL-terminated
  char trainer_version[blob::metadata::kTrainerVersionSize] = {};
  std::uint64_t seed = 0;
  float predicted_risk = 0.0f;
  float risk_threshold = 0.0f;
  bool export_forced = false;
  std::uint64_t content_id = 0;
  std::uint16_t format_major = 1;  // 2: the blob carries a model section
  std::uint16_t model_points = 0;  // M of the model section, 0 without one
};

struct LoadedBlob {
  Policy policy;
  GateSettings gate;
  BlobMetadata metadata;
};

// Validates data[0 .. size) (size may exceed the blob's total_size, e.g. a whole flash slot).
// When out is not null the content is written there; on failure *out is partially written and
// must not be used (the Controller loads into its inactive slot for that reason). A v2 blob's
// model section is validated always and written to *model when model is not null; without a
// model section *model is left with point_count 0.
LoadResult load_blob(const std::uint8_t* data, std::size_t size, LoadedBlob* out, GateModel* model = nullptr);

}  // namespace safepilco

#endif  // SAFEPILCO_BLOB_LOADER_H_
