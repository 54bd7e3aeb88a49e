// The STM32F4 flash controller (RM0090 section 3) behind lib's FlashDevice: sector erase and
// 32-bit programming (PSIZE x32, for a supply of 2.7-3.6 V) at register level (FLASH_KEYR, CR,
// SR), reads from the memory-mapped flash. Each operation unlocks the controller, waits for BSY
// to clear (bounded), checks the error flags, re-locks, and reads back what it wrote: an erase
// is followed by a blank check, a program by a compare, so a failure of any kind is reported.
//
// QEMU 7.2's netduinoplus2 does not emulate the flash controller (0x40023C00 is an
// unimplemented-device region: reads 0, writes ignored) and maps the flash as ROM: erases and
// programs "succeed" at the registers and change nothing, so the read-back reports them as
// failed (ports/tests: board.netduinoplus2.flash_store).
#ifndef SAFEPILCO_PORTS_STM32F4_FLASH_STM32F4_H_
#define SAFEPILCO_PORTS_STM32F4_FLASH_STM32F4_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/policy_store.h"

namespace safepilco::stm32f4 {

// The sector (0-11) that starts at address, or -1.
int sector_at(std::uint32_t address);

class Stm32f4Flash final : public FlashDevice {
 public:
  bool erase_sector(std::uint32_t address) override;
  bool program(std::uint32_t address, const std::uint8_t* data, std::size_t size) override;
  bool read(std::uint32_t address, std::uint8_t* out, std::size_t size) override;
  std::size_t program_unit() const override { return 4; }

  // FLASH_SR of the last failed operation (0 after a success or a read-back failure).
  std::uint32_t last_status() const { return last_status_; }

 private:
  std::uint32_t last_status_ = 0;
};

// The two policy slots of ports/stm32f4/stm32f405.ld: sectors 1 and 2 (16 KiB each).
StoreConfig policy_store_config();

}  // namespace safepilco::stm32f4

#endif  // SAFEPILCO_PORTS_STM32F4_FLASH_STM32F4_H_
