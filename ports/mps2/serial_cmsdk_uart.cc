// Serial link on the MPS2 boards: UART0, an Arm CMSDK APB UART at 0x40004000, polled (no
// interrupts). QEMU holds incoming bytes back until the one-byte receive buffer is read, so no
// byte is lost however slowly the firmware reads.
#include <cstdint>

#include "cortex_m_poll.h"
#include "safepilco/board.h"

namespace {

struct CmsdkUart {
  volatile std::uint32_t data;
  volatile std::uint32_t state;  // bit 0: TX buffer full, bit 1: RX buffer full
  volatile std::uint32_t ctrl;   // bit 0: TX enable, bit 1: RX enable
  volatile std::uint32_t intstatus;
  volatile std::uint32_t bauddiv;
};
CmsdkUart& uart0() { return *reinterpret_cast<CmsdkUart*>(0x40004000u); }

constexpr std::uint32_t kStateTxFull = 1u << 0;
constexpr std::uint32_t kStateRxFull = 1u << 1;
constexpr std::uint32_t kCtrlTxEnable = 1u << 0;
constexpr std::uint32_t kCtrlRxEnable = 1u << 1;
// 25 MHz / 16: the smallest divisor the CMSDK UART allows. QEMU does not model the baud rate.
constexpr std::uint32_t kBaudDivisor = 16;
constexpr std::uint64_t kCounterPerMicrosecond = 1000;  // instructions per µs at -icount shift=0

}  // namespace

namespace safepilco::board {

void serial_init() {
  CmsdkUart& uart = uart0();
  uart.bauddiv = kBaudDivisor;
  uart.ctrl = kCtrlTxEnable | kCtrlRxEnable;
}

void serial_write(const std::uint8_t* data, std::size_t size) {
  CmsdkUart& uart = uart0();
  for (std::size_t i = 0; i < size; ++i) {
    while ((uart.state & kStateTxFull) != 0) {
    }
    uart.data = data[i];
  }
}

int serial_read(std::uint32_t timeout_us) {
  CmsdkUart& uart = uart0();
  const auto received = [&] { return (uart.state & kStateRxFull) != 0; };
  if (!cortex_m::poll_until(received, timeout_us, kCounterPerMicrosecond)) return -1;
  return static_cast<int>(uart.data & 0xFFu);
}

}  // namespace safepilco::board
