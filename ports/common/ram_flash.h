// NOR flash simulated in RAM behind lib's FlashDevice: erased bytes read 0xFF, programming only
// clears bits, whole program units only, sector erase. It backs the policy store where the
// emulated board has no flash controller (the PIL firmware under QEMU, docs/flashing.md) and
// writes slot images in the tests. The memory is the caller's: RAM outside every section of the
// image survives a system reset inside one QEMU process, which is what the PIL firmware uses.
#ifndef SAFEPILCO_PORTS_RAM_FLASH_H_
#define SAFEPILCO_PORTS_RAM_FLASH_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/policy_store.h"

namespace safepilco {

class RamFlash final : public FlashDevice {
 public:
  // `sectors` sectors of `sector_size` bytes at device address `base`, held in memory[0 ..
  // sectors * sector_size). The contents are left as they are (erase() them to start blank).
  RamFlash(std::uint8_t* memory, std::uint32_t base, std::uint32_t sector_size, std::uint32_t sectors);

  bool erase_sector(std::uint32_t address) override;
  bool program(std::uint32_t address, const std::uint8_t* data, std::size_t size) override;
  bool read(std::uint32_t address, std::uint8_t* out, std::size_t size) override;
  std::size_t program_unit() const override { return kProgramUnit; }

  // Erases every sector.
  void erase();
  const std::uint8_t* memory() const { return memory_; }

  static constexpr std::size_t kProgramUnit = 4;  // as the STM32F4's PSIZE x32

 private:
  bool inside(std::uint32_t address, std::size_t size) const;

  std::uint8_t* memory_;
  std::uint32_t base_;
  std::uint32_t sector_size_;
  std::uint32_t size_;
};

}  // namespace safepilco

#endif  // SAFEPILCO_PORTS_RAM_FLASH_H_
