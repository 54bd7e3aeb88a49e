#include "ram_flash.h"

#include <cstring>

namespace safepilco {

RamFlash::RamFlash(std::uint8_t* memory, std::uint32_t base, std::uint32_t sector_size, std::uint32_t sectors)
    : memory_(memory), base_(base), sector_size_(sector_size), size_(sector_size * sectors) {}

bool RamFlash::inside(std::uint32_t address, std::size_t size) const {
  return address >= base_ && size <= size_ && address - base_ <= size_ - size;
}

bool RamFlash::erase_sector(std::uint32_t address) {
  if (!inside(address, sector_size_) || (address - base_) % sector_size_ != 0) return false;
  std::memset(memory_ + (address - base_), 0xFF, sector_size_);
  return true;
}

bool RamFlash::program(std::uint32_t address, const std::uint8_t* data, std::size_t size) {
  if (!inside(address, size) || address % kProgramUnit != 0 || size % kProgramUnit != 0) return false;
  for (std::size_t i = 0; i < size; ++i) memory_[address - base_ + i] &= data[i];
  return true;
}

bool RamFlash::read(std::uint32_t address, std::uint8_t* out, std::size_t size) {
  if (!inside(address, size)) return false;
  std::memcpy(out, memory_ + (address - base_), size);
  return true;
}

void RamFlash::erase() { std::memset(memory_, 0xFF, size_); }

}  // namespace safepilco
