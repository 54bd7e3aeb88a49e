// CRC-32 with the zlib polynomial (reflected 0xEDB88320, init and final xor 0xFFFFFFFF), equal to
// zlib.crc32 / Python binascii.crc32. A 16-entry table: 64 bytes of flash, two lookups a byte.
#ifndef SAFEPILCO_CRC32_H_
#define SAFEPILCO_CRC32_H_

#include <cstddef>
#include <cstdint>

namespace safepilco {

// crc32(data, n) of a whole buffer; pass a previous result as `crc` to continue a running CRC.
std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc = 0);

}  // namespace safepilco

#endif  // SAFEPILCO_CRC32_H_
