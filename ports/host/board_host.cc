// Board API on the development machine: the counter is a steady clock in nanoseconds, the
// console is stdout.
#include <poll.h>
#include <unistd.h>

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
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(elapsed).count());
}

std::uint32_t counter_resolution() { return 1; }

const char* counter_unit() { return "nanoseconds"; }

void console_write(const char* data, std::size_t size) {
  std::fwrite(data, 1, size, stdout);
  std::fflush(stdout);
}

// The serial link is stdin (receive) and stdout (send): a host build of a firmware can be driven
// through a pipe.
void serial_init() {}

void serial_write(const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(STDOUT_FILENO, data, size);
    if (written <= 0) return;
    data += written;
    size -= static_cast<std::size_t>(written);
  }
}

int serial_read(std::uint32_t timeout_us) {
  pollfd input{STDIN_FILENO, POLLIN, 0};
  if (::poll(&input, 1, static_cast<int>(timeout_us / 1000)) <= 0) return -1;
  std::uint8_t byte = 0;
  return ::read(STDIN_FILENO, &byte, 1) == 1 ? byte : -1;
}

void exit(int status) {
  std::fflush(stdout);
  std::exit(status);
}

}  // namespace safepilco::board
