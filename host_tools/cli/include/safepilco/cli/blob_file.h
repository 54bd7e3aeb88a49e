// Reading a policy blob from disk and validating it with the device loader (lib/), so that the
// host refuses exactly what the firmware would refuse.
#ifndef SAFEPILCO_CLI_BLOB_FILE_H_
#define SAFEPILCO_CLI_BLOB_FILE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "safepilco/blob_loader.h"

namespace safepilco::cli {

struct BlobFile {
  std::string path;
  std::vector<std::uint8_t> bytes;
  std::unique_ptr<LoadedBlob> blob;  // validated content (large: kept off the stack)
};

// Throws CliError(kInputFile) when the file cannot be read, CliError(kInvalidBlob) naming the
// loader's error, field and byte offset when the blob is refused.
BlobFile read_blob_file(const std::string& path);

// "crc_mismatch in crc at byte 412" (for messages).
std::string describe_load_error(const LoadResult& result);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_BLOB_FILE_H_
