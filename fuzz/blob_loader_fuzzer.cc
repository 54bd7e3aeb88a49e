// libFuzzer target: the device's blob loader on arbitrary bytes (v1 and v2, with its model section). Every input must
// be refused with an error or accepted with a blob the runtime can use; a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>

#include "safepilco/blob_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static safepilco::LoadedBlob blob;  // large: not on the fuzzer's stack
  static safepilco::GateModel model;  // the v2 model section's destination
  const safepilco::LoadResult result = safepilco::load_blob(data, size, &blob, &model);
  if (result.ok() && blob.metadata.task_name[sizeof blob.metadata.task_name - 1] != '\0') __builtin_trap();
  // A valid blob has a model exactly when it is v2, with dims that fit the capacity and the policy.
  if (result.ok() && (model.present() != (blob.metadata.format_major == 2) ||
                      (model.present() &&
                       (model.point_count > safepilco::kMaxGatePoints ||
                        model.point_count != blob.metadata.model_points || model.output_dim != blob.policy.state_dim ||
                        model.input_dim != blob.policy.state_dim + blob.policy.action_dim)))) {
    __builtin_trap();
  }
  // The variance factor's diagonal is positive (a Cholesky factor).
  if (result.ok() && model.present()) {
    const std::size_t M = model.point_count, P = safepilco::blob::model_packed_size(M);
    for (std::size_t a = 0; a < model.output_dim; ++a) {
      for (std::size_t i = 0; i < M; ++i) {
        if (!(model.variance_factor[a * P + i * (i + 1) / 2 + i] > 0.0f)) __builtin_trap();
      }
    }
  }
  return 0;
}
