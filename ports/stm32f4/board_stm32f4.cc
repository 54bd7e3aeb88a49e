// Board API for the STM32F405 (QEMU netduinoplus2): SysTick instruction counter on the 168 MHz
// core clock; the console and exit (semihosting) are the Cortex-M boards' shared ones
// (ports/mps2/cortex_m_board.cc).
#include <cstdint>

#include "cortex_m_systick.h"
#include "safepilco/board.h"

#if !defined(__ARM_FP)
#error "the STM32F405 is a Cortex-M4F: build with -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
#endif

namespace {

// SysTick counts the 168 MHz core clock. Under -icount shift=0 one instruction is one ns, so a
// tick is 1e9 / 168e6 = 125 / 21 instructions (on a real chip at 168 MHz: 125/21 ns). The
// counter reports floor(ticks * 125 / 21): a resolution of one tick, rounded up to 6.
constexpr std::uint64_t kNumerator = 125;
constexpr std::uint64_t kDenominator = 21;
constexpr std::uint32_t kResolution = 6;
static_assert(kResolution * kDenominator >= kNumerator && (kResolution - 1) * kDenominator < kNumerator);

}  // namespace

namespace safepilco::board {

const char* name() { return "netduinoplus2"; }

void counter_start() { cortex_m::systick_start(); }

std::uint64_t counter_read() { return cortex_m::systick_ticks() * kNumerator / kDenominator; }

std::uint32_t counter_resolution() { return kResolution; }

const char* counter_unit() { return "instructions"; }

}  // namespace safepilco::board
