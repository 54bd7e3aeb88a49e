#include "policy_flash.h"
#include "ram_flash.h"

#if !defined(SAFEPILCO_PIL_RAM_FLASH)
#error "SAFEPILCO_PIL_RAM_FLASH: address of RAM outside the image's sections (ports/pil/CMakeLists.txt)"
#endif

namespace safepilco::pil {
namespace {

constexpr std::uint32_t kBase = SAFEPILCO_PIL_RAM_FLASH;
constexpr std::uint32_t kSectorSize = 16u << 10;  // as the STM32F4's sectors 1 and 2

// Not zeroed by the start-up code (outside .bss) nor reloaded by QEMU at a system reset (outside
// the ELF's segments): the slots survive a reset. QEMU starts with it all zero, which the store
// reads as two empty slots (no magic).
RamFlash g_flash(reinterpret_cast<std::uint8_t*>(kBase), kBase, kSectorSize, 2);

}  // namespace

FlashDevice& policy_flash() { return g_flash; }

StoreConfig policy_flash_slots() {
  StoreConfig config;
  config.slot_address[0] = kBase;
  config.slot_address[1] = kBase + kSectorSize;
  config.slot_size = kSectorSize;
  return config;
}

}  // namespace safepilco::pil
