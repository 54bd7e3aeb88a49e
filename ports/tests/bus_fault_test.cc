// Reads unmapped memory: the BusFault escalates to HardFault, whose handler exits with 101.
#include <cstdint>

#include "safepilco/board.h"

int main() {
  const volatile std::uint32_t* unmapped = reinterpret_cast<const volatile std::uint32_t*>(0x30000000u);
  const std::uint32_t value = *unmapped;
  safepilco::board::console_puts("read of unmapped memory did not fault\n");
  return value == 0xFFFFFFFFu ? 1 : 2;
}
