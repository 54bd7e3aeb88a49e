// Serial link on the STM32F405: USART1 (0x40011000, PA9 TX / PA10 RX, alternate function 7),
// polled, 8N1 at 115200 baud from PCLK2 = 84 MHz. QEMU 7.2 connects its first -serial /
// -chardev to USART1; its model ignores the baud rate and the pins, drops bytes that arrive while
// UE or RE is clear, and holds further bytes back until DR is read (RXNE clear), so nothing is
// lost however slowly the firmware polls. On a real chip a byte that arrives before the previous
// one is read sets ORE and is lost; the PIL loop polls continuously, and reading SR then DR
// clears ORE.
#include <cstdint>

#include "cortex_m_poll.h"
#include "safepilco/board.h"

namespace {

struct Usart {
  volatile std::uint32_t sr;
  volatile std::uint32_t dr;
  volatile std::uint32_t brr;
  volatile std::uint32_t cr1;
  volatile std::uint32_t cr2;
  volatile std::uint32_t cr3;
  volatile std::uint32_t gtpr;
};
Usart& usart1() { return *reinterpret_cast<Usart*>(0x40011000u); }
volatile std::uint32_t& reg(std::uint32_t address) { return *reinterpret_cast<volatile std::uint32_t*>(address); }

constexpr std::uint32_t kRccAhb1Enr = 0x40023830u;
constexpr std::uint32_t kRccApb2Enr = 0x40023844u;
constexpr std::uint32_t kGpioaModer = 0x40020000u;
constexpr std::uint32_t kGpioaAfrh = 0x40020024u;
constexpr std::uint32_t kAhb1GpioaEn = 1u << 0;
constexpr std::uint32_t kApb2Usart1En = 1u << 4;

constexpr std::uint32_t kSrRxne = 1u << 5;
constexpr std::uint32_t kSrTxe = 1u << 7;
constexpr std::uint32_t kCr1Re = 1u << 2;
constexpr std::uint32_t kCr1Te = 1u << 3;
constexpr std::uint32_t kCr1Ue = 1u << 13;
constexpr std::uint32_t kPclk2Hz = 84'000'000u;
constexpr std::uint32_t kBaud = 115'200u;
// Oversampling by 16: BRR = PCLK / baud as 12.4 fixed point, i.e. the rounded quotient.
constexpr std::uint32_t kBrr = (kPclk2Hz + kBaud / 2) / kBaud;
static_assert(kBrr == 0x2D9);
constexpr std::uint64_t kCounterPerMicrosecond = 1000;  // counter units (ns at 168 MHz) per µs

}  // namespace

// QEMU's USART model drops every byte that arrives while UE or RE is clear, and a host may write
// its first frame as soon as QEMU starts (the PIL host sends hello at once). Reset_Handler
// therefore enables the USART before anything else (safepilco_stm32f4_serial_early_init), which
// leaves only the instructions of the reset path as a window; serial_init() repeats it.
extern "C" void safepilco_stm32f4_serial_early_init() { safepilco::board::serial_init(); }

namespace safepilco::board {

void serial_init() {
  // Clocks to GPIOA and USART1; PA9/PA10 to alternate function 7. QEMU emulates neither the
  // RCC nor the GPIOs (writes are ignored); on a real chip the USART is dead without them.
  reg(kRccAhb1Enr) = reg(kRccAhb1Enr) | kAhb1GpioaEn;
  reg(kRccApb2Enr) = reg(kRccApb2Enr) | kApb2Usart1En;
  const std::uint32_t settle = reg(kRccApb2Enr);  // errata: a read-back delays the first access
  (void)settle;
  reg(kGpioaModer) = (reg(kGpioaModer) & ~(0xFu << 18)) | (0xAu << 18);  // pins 9, 10: AF
  reg(kGpioaAfrh) = (reg(kGpioaAfrh) & ~(0xFFu << 4)) | (0x77u << 4);    // AF7 = USART1
  Usart& usart = usart1();
  if ((usart.cr1 & kCr1Ue) != 0 && usart.brr == kBrr) {
    return;  // already running (early init): re-initialising would drop a byte being received
  }
  usart.cr1 = 0;
  usart.brr = kBrr;
  usart.cr2 = 0;  // 1 stop bit
  usart.cr3 = 0;  // no flow control, no DMA
  usart.cr1 = kCr1Ue | kCr1Te | kCr1Re;
}

void serial_write(const std::uint8_t* data, std::size_t size) {
  Usart& usart = usart1();
  for (std::size_t i = 0; i < size; ++i) {
    while ((usart.sr & kSrTxe) == 0) {
    }
    usart.dr = data[i];
  }
}

int serial_read(std::uint32_t timeout_us) {
  Usart& usart = usart1();
  const auto received = [&] { return (usart.sr & kSrRxne) != 0; };
  if (!cortex_m::poll_until(received, timeout_us, kCounterPerMicrosecond)) return -1;
  return static_cast<int>(usart.dr & 0xFFu);
}

}  // namespace safepilco::board
