#include "safepilco/crc32.h"

namespace safepilco {
namespace {

// CRC of each 4-bit value under the reflected zlib polynomial 0xEDB88320.
constexpr std::uint32_t kNibbleTable[16] = {
    0x00000000u, 0x1db71064u, 0x3b6e20c8u, 0x26d930acu, 0x76dc4190u, 0x6b6b51f4u, 0x4db26158u, 0x5005713cu,
    0xedb88320u, 0xf00f9344u, 0xd6d6a3e8u, 0xcb61b38cu, 0x9b64c2b0u, 0x86d3d2d4u, 0xa00ae278u, 0xbdbdf21cu,
};

}  // namespace

std::uint32_t crc32(const std::uint8_t* data, std::size_t size, std::uint32_t crc) {
  crc = ~crc;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    crc = (crc >> 4) ^ kNibbleTable[crc & 0x0fu];
    crc = (crc >> 4) ^ kNibbleTable[crc & 0x0fu];
  }
  return ~crc;
}

}  // namespace safepilco
