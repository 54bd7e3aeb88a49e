// libFuzzer target: the device's blob loader on arbitrary bytes. Every input must be refused
// with an error or accepted with a blob the runtime can use; a crash or a sanitizer report is a
// finding.
#include <cstddef>
#include <cstdint>

#include "safepilco/blob_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static safepilco::LoadedBlob blob;  // large: not on the fuzzer's stack
  const safepilco::LoadResult result = safepilco::load_blob(data, size, &blob);
  if (result.ok() && blob.metadata.task_name[sizeof blob.metadata.task_name - 1] != '\0') __builtin_trap();
  return 0;
}
