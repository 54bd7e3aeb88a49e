// The blob linked into the PIL firmware image, if the build was given one
// (SAFEPILCO_PIL_BLOB_C_ARRAY: a C source from `safepilco export --c-array`); data is null
// otherwise.
#ifndef SAFEPILCO_PORTS_PIL_BUILTIN_BLOB_H_
#define SAFEPILCO_PORTS_PIL_BUILTIN_BLOB_H_

#include "pil_server.h"

namespace safepilco::pil {
BlobView builtin_blob();
}  // namespace safepilco::pil

#endif  // SAFEPILCO_PORTS_PIL_BUILTIN_BLOB_H_
