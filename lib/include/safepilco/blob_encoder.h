// Freestanding blob encoder: writes a BlobContents as a format-v1 blob (v2 with a model) into a caller buffer, then
// validates the result with the device loader's own checks, so that the host never writes a
// blob the device would refuse. No heap; the same code runs on the host and on the target.
#ifndef SAFEPILCO_BLOB_ENCODER_H_
#define SAFEPILCO_BLOB_ENCODER_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_contents.h"
#include "safepilco/blob_error.h"

namespace safepilco {

enum class EncodeError : std::uint8_t {
  kOk = 0,
  kMissingArray,     // a pointer the policy kind / gate options need is null
  kBadDims,          // zero dims, basis count wrong for the kind, or D + U > 255 with a model
  kStringTooLong,    // task name or trainer version does not fit its field
  kBufferTooSmall,   // capacity < encoded_blob_size(contents)
  kInvalidContents,  // encoded, but the loader refuses it: see EncodeResult::validation
};

struct EncodeResult {
  EncodeError error = EncodeError::kOk;
  std::size_t size = 0;   // bytes written (valid blob) when error == kOk
  LoadResult validation;  // the loader's verdict when error == kInvalidContents

  constexpr bool ok() const { return error == EncodeError::kOk; }
};

// Exact size the blob will have; 0 when the dims are invalid for the policy kind.
std::size_t encoded_blob_size(const BlobContents& contents);

// Writes the blob into out[0 .. capacity). On any error the buffer content is unspecified and
// must not be used (size is 0).
EncodeResult encode_blob(const BlobContents& contents, std::uint8_t* out, std::size_t capacity);

const char* to_string(EncodeError error);

}  // namespace safepilco

#endif  // SAFEPILCO_BLOB_ENCODER_H_
