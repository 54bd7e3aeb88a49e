// Reading a policy blob from disk and validating it with the device loader (lib/), so that the
// host refuses exactly what the firmware would refuse.
#ifndef SAFEPILCO_CLI_BLOB_FILE_H_
#define SAFEPILCO_CLI_BLOB_FILE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "safepilco/blob_loader.h"
#include "safepilco/cli/task_file.h"

namespace safepilco::cli {

struct BlobFile {
  std::string path;
  std::vector<std::uint8_t> bytes;
  std::unique_ptr<LoadedBlob> blob;  // validated content (large: kept off the stack)
  std::unique_ptr<GateModel> model;  // a v2 blob's dynamics model (point_count 0 for v1)
};

// Throws CliError(kInputFile) when the file cannot be read, CliError(kInvalidBlob) naming the
// loader's error, field and byte offset when the blob is refused.
BlobFile read_blob_file(const std::string& path);

// The task to run a blob on (eval, pil): `task` (a task file or built-in name) when given, else
// the built-in task the blob names. A name in a blob is data, never a path: one that is not
// built in throws CliError(kUsage) asking for --task.
TaskFile load_task_for_blob(const BlobFile& blob, const std::string& task);

// "crc_mismatch in crc at byte 412" (for messages).
std::string describe_load_error(const LoadResult& result);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_BLOB_FILE_H_
