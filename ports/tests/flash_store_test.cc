// The policy store on the STM32F405 under QEMU (netduinoplus2), through the real flash driver
// (ports/stm32f4/flash_stm32f4.cc), in one of three builds (FLASH_STORE_MODE):
//   0  plain: flash sectors 1-2 hold no slot, so boot() takes the compiled-in blob. QEMU does not
//      emulate the flash controller (and maps flash as ROM), so an erase reports success at the
//      registers but the blank check fails: erase_sector() and update() report the failure and
//      the boot choice stays. The driver refuses sector 0 and unaligned programs.
//   1  writer: builds a slot image with PolicyStore::update on a RAM flash of the same geometry
//      and prints it as hex (flash_store_test.py turns it into slot_a.bin).
//   2  preloaded: run with -device loader,file=slot_a.bin,addr=0x08004000: boot() must choose
//      slot A, read through the memory-mapped flash, with the written blob byte for byte.
// Exits with 0 when every check passed.
#include <cstdio>
#include <cstring>

#include "flash_stm32f4.h"
#include "harness.h"
#include "ram_flash.h"
#include "safepilco/board.h"
#include "safepilco/policy_store.h"
#include "synthetic_blob.h"

#if !defined(FLASH_STORE_MODE)
#error "FLASH_STORE_MODE: 0 plain, 1 writer, 2 preloaded (ports/tests/CMakeLists.txt)"
#endif

namespace {

std::uint8_t g_builtin[4096];
std::uint8_t g_new[4096];
std::uint8_t g_scratch[16u << 10];

std::size_t make(std::uint8_t* out, std::uint32_t seed, const char* task) {
  safepilco::SyntheticPolicy p{task, 3, 1, 8};
  p.seed = seed;
  return safepilco::make_synthetic_blob(p, out, 4096);
}

}  // namespace

int main() {
  using safepilco::StoreSource;
  const std::size_t builtin_size = make(g_builtin, 1u, "store-builtin");
  const std::size_t new_size = make(g_new, 2u, "store-new");
  harness::check(builtin_size > 0 && new_size > 0, "synthetic blobs (%u, %u bytes)",
                 static_cast<unsigned>(builtin_size), static_cast<unsigned>(new_size));
#if FLASH_STORE_MODE == 0
  safepilco::stm32f4::Stm32f4Flash flash;
  safepilco::PolicyStore store(flash, safepilco::stm32f4::policy_store_config(), g_scratch, sizeof g_scratch);
  safepilco::BootChoice c = store.boot(g_builtin, builtin_size);
  harness::check(c.source == StoreSource::kBuiltin && c.data == g_builtin,
                 "no slot in flash: the compiled-in blob (%s; slots %s, %s)", to_string(c.source),
                 to_string(c.slot_status[0]), to_string(c.slot_status[1]));
  const bool erased = flash.erase_sector(0x08004000u);
  harness::check(!erased && flash.last_status() == 0,
                 "QEMU: sector 1 erase accepted by the (unemulated) controller, blank check fails -> reported");
  const safepilco::UpdateResult r = store.update(g_new, new_size);
  harness::check(r.error == safepilco::StoreError::kEraseFailed, "update reports %s", to_string(r.error));
  c = store.boot(g_builtin, builtin_size);
  harness::check(c.source == StoreSource::kBuiltin, "after the failed update: still the compiled-in blob");
  harness::check(!flash.erase_sector(0x08000000u), "sector 0 (vector table) is never erased");
  const std::uint8_t word[4] = {0, 0, 0, 0};
  harness::check(!flash.program(0x08004002u, word, 4) && !flash.program(0x08004000u, word, 3) &&
                     !flash.program(0x08000000u, word, 4),
                 "unaligned, partial-word and sector-0 programs refused");
#elif FLASH_STORE_MODE == 1
  // RAM with sectors 1 and 2 of the STM32F405 (erased 0xFF, program clears bits).
  constexpr std::uint32_t kSector = 16u << 10;
  static std::uint8_t memory[2 * kSector];
  safepilco::RamFlash flash(memory, 0x08004000u, kSector, 2);
  flash.erase();
  safepilco::StoreConfig config = safepilco::stm32f4::policy_store_config();
  safepilco::PolicyStore store(flash, config, g_scratch, sizeof g_scratch);
  store.boot(g_builtin, builtin_size);
  safepilco::board::counter_start();
  const std::uint64_t begin = safepilco::board::counter_read();
  const safepilco::UpdateResult r = store.update(g_new, new_size);
  const std::uint64_t spent = safepilco::board::counter_read() - begin;
  harness::check(r.ok() && r.slot == StoreSource::kSlotA, "slot image written (%s)", to_string(r.error));
  // docs/BENCHMARKS.md: the store's own work for a 308-byte blob (the RAM flash's 16 KiB erase
  // memset included; a real erase is milliseconds of flash time instead).
  std::printf("BENCH update %lu instructions\n", static_cast<unsigned long>(spent));
  const std::size_t image = safepilco::store::kHeaderSize + (new_size + 3) / 4 * 4;
  std::printf("SLOT ");
  for (std::size_t i = 0; i < image; ++i) std::printf("%02x", flash.memory()[i]);
  std::printf("\n");
#else
  safepilco::stm32f4::Stm32f4Flash flash;
  safepilco::PolicyStore store(flash, safepilco::stm32f4::policy_store_config(), g_scratch, sizeof g_scratch);
  safepilco::board::counter_start();
  const std::uint64_t begin = safepilco::board::counter_read();
  const safepilco::BootChoice c = store.boot(g_builtin, builtin_size);
  const std::uint64_t spent = safepilco::board::counter_read() - begin;
  std::printf("BENCH boot %lu instructions\n", static_cast<unsigned long>(spent));
  harness::check(c.source == StoreSource::kSlotA && c.sequence == 1 && c.size == new_size &&
                     std::memcmp(c.data, g_new, new_size) == 0,
                 "preloaded slot A booted from flash (%s, sequence %u, %u bytes; slot B %s)", to_string(c.source),
                 static_cast<unsigned>(c.sequence), static_cast<unsigned>(c.size), to_string(c.slot_status[1]));
#endif
  return harness::finish();
}
