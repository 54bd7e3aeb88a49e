// Board support API: the few services the runtime's tests, the benchmarks and the PIL firmware
// need from a board. One implementation per board family: ports/mps2 (QEMU mps2-an385 and
// mps2-an386) and ports/host (the development machine). Link `safepilco::board`.
#ifndef SAFEPILCO_BOARD_H_
#define SAFEPILCO_BOARD_H_

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace safepilco::board {

// Name of the board this image was built for, e.g. "mps2-an386" or "host".
const char* name();

// Instruction counter. On the MPS2 boards it is SysTick on the 25 MHz core clock with a 24-bit
// reload and a wrap interrupt, so it counts retired instructions exactly (in steps of
// kCounterResolution) only under `qemu-system-arm -icount shift=0`, where one instruction is
// one nanosecond of virtual time. On the host it counts nanoseconds of a steady clock.
// counter_start() (re)starts it from zero; counter_read() is monotonic between starts and must
// be called with interrupts enabled (the wrap interrupt extends the 24-bit hardware counter).
void counter_start();
std::uint64_t counter_read();
// Counter units per tick of the underlying clock: 40 instructions on MPS2, 1 ns on the host.
std::uint32_t counter_resolution();
// What the counter counts: "instructions" or "nanoseconds".
const char* counter_unit();

// Writes raw bytes to the console (semihosting stdout on MPS2, stdout on the host).
void console_write(const char* data, std::size_t size);
// Writes a NUL-terminated string to the console.
inline void console_puts(const char* text) { console_write(text, std::strlen(text)); }

// Serial link: UART0 on MPS2 (CMSDK APB UART at 0x40004000; QEMU connects it to the host with
// -serial or -chardev), stdin/stdout on the host. serial_init() must run before the other calls.
void serial_init();
void serial_write(const std::uint8_t* data, std::size_t size);
// The next received byte, or -1 if none arrived within timeout_us microseconds (of virtual time
// under -icount on QEMU; uses the instruction counter, so counter_start() must have run).
int serial_read(std::uint32_t timeout_us);

// Ends the program with the given status; QEMU's exit status is this value.
[[noreturn]] void exit(int status);

// Status with which a fault (HardFault, MemManage, BusFault, UsageFault, NMI, an unexpected
// interrupt) ends the program on the MPS2 boards.
inline constexpr int kFaultExitStatus = 101;

}  // namespace safepilco::board

#endif  // SAFEPILCO_BOARD_H_
