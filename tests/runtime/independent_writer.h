// An independent writer of blob format v1 and v2 (a Spec with a model), written from docs/blob-format.md with its own
// offsets, CRC-32 (bit by bit) and FNV-1a: it does not use lib's layout header or encoder, so that a drift between the
// document, the encoder and the loader shows up as a test failure.
#ifndef SAFEPILCO_TESTS_RUNTIME_INDEPENDENT_WRITER_H_
#define SAFEPILCO_TESTS_RUNTIME_INDEPENDENT_WRITER_H_

#include <cstddef>
#include <cstdint>

#include "spec.h"

namespace independent_writer {

// Writes the blob of `spec` into out (capacity bytes); returns its size, 0 if it does not fit.
std::size_t write(const Spec& spec, std::uint8_t* out, std::size_t capacity);

// Recomputes the content id and the CRC (at size - 4) of a blob after a test patched a field.
void reseal(std::uint8_t* blob, std::size_t size);

std::uint32_t crc32_bitwise(const std::uint8_t* data, std::size_t size);

// Little-endian field access for patching.
std::uint32_t get_u32(const std::uint8_t* p);
void put_u16(std::uint8_t* p, std::uint16_t v);
void put_u32(std::uint8_t* p, std::uint32_t v);
void put_f32(std::uint8_t* p, float v);

}  // namespace independent_writer

#endif  // SAFEPILCO_TESTS_RUNTIME_INDEPENDENT_WRITER_H_
