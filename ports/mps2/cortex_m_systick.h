// What the Cortex-M boards share (ports/mps2 and ports/stm32f4, in cortex_m_board.cc): SysTick on
// the core clock as a 64-bit tick counter (the full 24-bit reload, a wrap interrupt counting the
// wraps), and board.h's semihosting console and exit. Each board scales ticks to its counter units.
#ifndef SAFEPILCO_PORTS_CORTEX_M_SYSTICK_H_
#define SAFEPILCO_PORTS_CORTEX_M_SYSTICK_H_

#include <cstdint>

namespace safepilco::cortex_m {

// (Re)starts SysTick from zero on the core clock, with its wrap interrupt.
void systick_start();
// Core clock ticks since systick_start(); call with interrupts enabled.
std::uint64_t systick_ticks();

}  // namespace safepilco::cortex_m

#endif  // SAFEPILCO_PORTS_CORTEX_M_SYSTICK_H_
