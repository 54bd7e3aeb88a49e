// Board API on the development machine: the counter is a steady clock in nanoseconds, the
// console is stdout.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "safepilco/board.h"

namespace {
std::chrono::steady_clock::time_point g_counter_origin = std::chrono::steady_clock::now();
}  // namespace

namespace safepilco::board {

const char* name() { return "host"; }

void counter_start() { g_counter_origin = std::chrono::steady_clock::now(); }

std::uint64_t counter_read() {
  const auto elapsed = std::chrono::steady_clock::now() - g_counter_origin;
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(elapsed).count());
}

std::uint32_t counter_resolution() { return 1; }

const char* counter_unit() { return "nanoseconds"; }

void console_write(const char* data, std::size_t size) {
  std::fwrite(data, 1, size, stdout);
  std::fflush(stdout);
}

void exit(int status) {
  std::fflush(stdout);
  std::exit(status);
}

}  // namespace safepilco::board
