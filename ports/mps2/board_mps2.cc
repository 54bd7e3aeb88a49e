// Board API for the MPS2 boards under QEMU: SysTick instruction counter on the 25 MHz core clock;
// the console and exit are the Cortex-M boards' shared ones (cortex_m_board.cc).
#include <cstdint>

#include "cortex_m_systick.h"
#include "safepilco/board.h"

#if !defined(SAFEPILCO_BOARD_NAME)
#error "SAFEPILCO_BOARD_NAME must name the board (set by ports/CMakeLists.txt)"
#endif
#if defined(SAFEPILCO_BOARD_MPS2_AN386) && !defined(__ARM_FP)
#error "mps2-an386 is a Cortex-M4F: build with -mfpu=fpv4-sp-d16 -mfloat-abi=hard"
#endif

namespace {

// SysTick counts the 25 MHz core clock; -icount shift=0 retires one instruction per ns.
constexpr std::uint32_t kInstructionsPerTick = 1'000'000'000u / 25'000'000u;
static_assert(kInstructionsPerTick == 40);

}  // namespace

namespace safepilco::board {

const char* name() { return SAFEPILCO_BOARD_NAME; }

void counter_start() { cortex_m::systick_start(); }

std::uint64_t counter_read() { return cortex_m::systick_ticks() * kInstructionsPerTick; }

std::uint32_t counter_resolution() { return kInstructionsPerTick; }

const char* counter_unit() { return "instructions"; }

}  // namespace safepilco::board
