// Calibrates the instruction counter against loops of known length: `subs; bne` retires exactly
// two instructions per iteration. Under -icount shift=0 the counted difference between two loop
// lengths must equal twice the difference in iterations, to within one counter tick, and repeated
// measurements must be identical. A loop longer than one SysTick wrap (2^24 ticks) checks that
// wraps are counted.
#include <cstdint>
#include <cstdio>

#include "safepilco/board.h"

#if !defined(SAFEPILCO_EXPECTED_RESOLUTION)
#error "SAFEPILCO_EXPECTED_RESOLUTION: the board's counter resolution (ports/tests/CMakeLists.txt)"
#endif
// Allowed drift of the counter against the instruction count, in parts per billion: 0 where a
// tick is a whole number of instructions (MPS2: 40). On netduinoplus2 a tick is 125/21
// instructions and QEMU holds the 168 MHz clock period in units of 2^-32 ns, rounded, and
// re-arms SysTick at every wrap: measured 31 instructions in 680 million (46 ppb).
#if !defined(SAFEPILCO_COUNTER_DRIFT_PPB)
#define SAFEPILCO_COUNTER_DRIFT_PPB 0
#endif

namespace {

__attribute__((noinline)) void spin(std::uint32_t iterations) {
  __asm volatile(
      "1: subs %0, %0, #1\n\t"
      "bne 1b"
      : "+r"(iterations)
      :
      : "cc", "memory");
}

std::uint64_t measure(std::uint32_t iterations) {
  const std::uint64_t begin = safepilco::board::counter_read();
  __asm volatile("" ::: "memory");
  spin(iterations);
  __asm volatile("" ::: "memory");
  return safepilco::board::counter_read() - begin;
}

int g_failures = 0;
int g_passes = 0;

void check(bool ok, const char* what, std::uint64_t got, std::uint64_t want) {
  // newlib-nano's printf has no 64-bit conversions; every figure here is below 2^32.
  std::printf("%s %s: got %lu want %lu\n", ok ? "PASS" : "FAIL", what, static_cast<unsigned long>(got),
              static_cast<unsigned long>(want));
  ok ? ++g_passes : ++g_failures;
}

std::uint64_t distance(std::uint64_t a, std::uint64_t b) { return a > b ? a - b : b - a; }

}  // namespace

int main() {
  namespace board = safepilco::board;
  board::counter_start();
  const std::uint64_t tick = board::counter_resolution();
  check(tick == SAFEPILCO_EXPECTED_RESOLUTION, "instructions per SysTick tick", tick, SAFEPILCO_EXPECTED_RESOLUTION);

  const std::uint64_t base = measure(1);
  check(base < 200, "overhead of one measurement", base, 0);

  constexpr std::uint32_t kLengths[] = {1'000, 10'000, 100'000, 1'000'000};
  for (const std::uint32_t n : kLengths) {
    const std::uint64_t got = measure(n) - base;
    const std::uint64_t want = 2ull * (n - 1);
    check(distance(got, want) <= tick, "loop of n iterations counts 2n instructions", got, want);
  }

  const std::uint64_t first = measure(12'345);
  const std::uint64_t second = measure(12'345);
  check(first == second, "repeated measurement is identical", second, first);

  // 2^24 ticks of 40 instructions is 671,088,640 instructions; 2 * 340,000,000 is past one wrap.
  constexpr std::uint32_t kPastWrap = 340'000'000u;
  const std::uint64_t long_run = measure(kPastWrap) - base;
  const std::uint64_t long_want = 2ull * (kPastWrap - 1);
  const std::uint64_t drift = long_want * SAFEPILCO_COUNTER_DRIFT_PPB / 1'000'000'000u;
  check(distance(long_run, long_want) <= tick + drift, "loop longer than a SysTick wrap", long_run, long_want);

  std::printf("%d passed, %d failed\n", g_passes, g_failures);
  return g_failures;
}
