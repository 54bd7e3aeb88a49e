// Board API for the STM32F405 (QEMU netduinoplus2): SysTick instruction counter on the 168 MHz
// core clock, semihosting console and exit (newlib-nano + rdimon).
#include <unistd.h>

#include <cstdint>
#include <cstdlib>

#include "safepilco/board.h"

#if !defined(__ARM_FP)
#error "the STM32F405 is a Cortex-M4F: build with -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
#endif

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
constexpr std::uint32_t kReload = 0x00FFFFFFu;
constexpr std::uint64_t kTicksPerWrap = std::uint64_t{kReload} + 1u;
// SysTick counts the 168 MHz core clock. Under -icount shift=0 one instruction is one ns, so a
// tick is 1e9 / 168e6 = 125 / 21 instructions (on a real chip at 168 MHz: 125/21 ns). The
// counter reports floor(ticks * 125 / 21): a resolution of one tick, rounded up to 6.
constexpr std::uint64_t kNumerator = 125;
constexpr std::uint64_t kDenominator = 21;
constexpr std::uint32_t kResolution = 6;
static_assert(kResolution * kDenominator >= kNumerator && (kResolution - 1) * kDenominator < kNumerator);

volatile std::uint32_t g_wraps = 0;

}  // namespace

extern "C" void SysTick_Handler() { g_wraps = g_wraps + 1u; }

namespace safepilco::board {

const char* name() { return "netduinoplus2"; }

void counter_start() {
  SysTickRegisters& st = systick();
  st.ctrl = 0;
  st.load = kReload;
  st.val = 0;
  g_wraps = 0;
  scb_icsr() = 1u << 25;  // PENDSTCLR
  st.ctrl = kCtrlClkSourceCore | kCtrlTickInt | kCtrlEnable;
}

std::uint64_t counter_read() {
  std::uint32_t wraps = 0;
  std::uint32_t value = 0;
  bool pending = false;
  do {
    wraps = g_wraps;
    value = systick().val;
    pending = (scb_icsr() & kIcsrPendStSet) != 0;
  } while (wraps != g_wraps);
  if (pending && value > kReload / 2) {
    ++wraps;
  }
  const std::uint64_t ticks = wraps * kTicksPerWrap + (kReload - value);
  return ticks * kNumerator / kDenominator;
}

std::uint32_t counter_resolution() { return kResolution; }

const char* counter_unit() { return "instructions"; }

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
