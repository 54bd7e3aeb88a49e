// Start-up code for the STM32F405 (QEMU netduinoplus2; Cortex-M4F). As ports/mps2/startup.c:
// reset copies .data from flash to RAM, zeroes .bss, enables the FPU, opens the semihosting
// console and runs main(), whose return value is the exit status; every fault and every
// unexpected interrupt ends the program with status 101 after naming the exception. The vector
// table has the STM32F405's 82 interrupt lines (RM0090, table 61), none of which this port
// enables.
//
// Clock: the port assumes SYSCLK = HCLK = 168 MHz, APB2 = 84 MHz, the configuration QEMU's model
// has from reset (it does not emulate the RCC). On a real chip the reset clock is the 16 MHz HSI;
// a firmware for real hardware defines safepilco_stm32f4_clock_init() (weak, empty here) to start
// the HSE and PLL (board-specific crystal) before main(). See docs/flashing.md.
#include "cortex_m_startup.h"

void safepilco_stm32f4_clock_init(void);
void safepilco_stm32f4_serial_early_init(void);

void _init(void) {}
void _fini(void) {}

__attribute__((weak)) void safepilco_stm32f4_clock_init(void) {}

void Reset_Handler(void) {
  // First, before .data exists (it uses only constants and registers): QEMU drops bytes that
  // reach a disabled USART (serial_stm32f4_usart.cc).
  safepilco_stm32f4_serial_early_init();
  cortex_m_init_memory();
  cortex_m_enable_fpu();
  safepilco_stm32f4_clock_init();
  cortex_m_run_main();
}

enum { kStm32f405Interrupts = 82 };

// Kept by the linker script (KEEP) and forced into the link with -u safepilco_vector_table. At
// 0x08000000 (aliased at 0, where the core fetches it after reset with BOOT0 low).
__attribute__((section(".isr_vector"), used))
const VectorEntry safepilco_vector_table[kSystemVectors + kStm32f405Interrupts] = {
    CORTEX_M_SYSTEM_VECTORS,
    // WWDG ... FPU (IRQ 0 .. 81): none is enabled by this port, so any is a fault.
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X2,
};
_Static_assert(sizeof(safepilco_vector_table) == 98 * 4, "16 system vectors + 82 interrupts");
