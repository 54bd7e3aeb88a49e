// Busy-waiting with a timeout on board.h's counter, for the Cortex-M boards' polled drivers
// (ports/mps2 and ports/stm32f4 serial receive).
#ifndef SAFEPILCO_PORTS_CORTEX_M_POLL_H_
#define SAFEPILCO_PORTS_CORTEX_M_POLL_H_

#include <cstdint>

#include "safepilco/board.h"

namespace safepilco::cortex_m {

// True once ready() holds; false when timeout_us microseconds (counter_per_us counter units
// each) pass first.
template <typename Ready>
bool poll_until(Ready ready, std::uint32_t timeout_us, std::uint64_t counter_per_us) {
  const std::uint64_t start = board::counter_read();
  const std::uint64_t budget = std::uint64_t{timeout_us} * counter_per_us;
  while (!ready()) {
    if (board::counter_read() - start >= budget) return false;
  }
  return true;
}

}  // namespace safepilco::cortex_m

#endif  // SAFEPILCO_PORTS_CORTEX_M_POLL_H_
