// SysTick tick counter, semihosting console and exit (newlib-nano + rdimon) of the Cortex-M
// boards (cortex_m_systick.h).
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "cortex_m_systick.h"
#include "safepilco/board.h"

namespace {

struct SysTickRegisters {
  volatile std::uint32_t ctrl;
  volatile std::uint32_t load;
  volatile std::uint32_t val;
  volatile std::uint32_t calib;
};
SysTickRegisters& systick() { return *reinterpret_cast<SysTickRegisters*>(0xE000E010u); }
volatile std::uint32_t& scb_icsr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000ED04u); }

constexpr std::uint32_t kCtrlEnable = 1u << 0;
constexpr std::uint32_t kCtrlTickInt = 1u << 1;
constexpr std::uint32_t kCtrlClkSourceCore = 1u << 2;
constexpr std::uint32_t kIcsrPendStSet = 1u << 26;
constexpr std::uint32_t kReload = 0x00FFFFFFu;  // the full 24-bit range: a wrap every 2^24 ticks
constexpr std::uint64_t kTicksPerWrap = std::uint64_t{kReload} + 1u;

volatile std::uint32_t g_wraps = 0;

}  // namespace

extern "C" void SysTick_Handler() { g_wraps = g_wraps + 1u; }

namespace safepilco::cortex_m {

void systick_start() {
  SysTickRegisters& st = systick();
  st.ctrl = 0;
  st.load = kReload;
  st.val = 0;  // any write clears the counter and COUNTFLAG; it reloads on the next tick
  g_wraps = 0;
  scb_icsr() = 1u << 25;  // PENDSTCLR: drop a wrap left pending by the previous run
  st.ctrl = kCtrlClkSourceCore | kCtrlTickInt | kCtrlEnable;
}

std::uint64_t systick_ticks() {
  std::uint32_t wraps = 0;
  std::uint32_t value = 0;
  bool pending = false;
  do {
    wraps = g_wraps;
    value = systick().val;
    pending = (scb_icsr() & kIcsrPendStSet) != 0;
  } while (wraps != g_wraps);
  // A wrap whose interrupt has not run yet: if VAL was read after the reload it is near the top.
  if (pending && value > kReload / 2) {
    ++wraps;
  }
  return wraps * kTicksPerWrap + (kReload - value);
}

}  // namespace safepilco::cortex_m

namespace safepilco::board {

void console_write(const char* data, std::size_t size) {
  while (size > 0) {
    const int written = ::write(STDOUT_FILENO, data, size);
    if (written <= 0) {
      return;
    }
    data += written;
    size -= static_cast<std::size_t>(written);
  }
}

void exit(int status) { std::exit(status); }

}  // namespace safepilco::board
