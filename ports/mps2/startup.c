// Start-up code for the ARM MPS2 FPGA boards as emulated by QEMU (mps2-an385: Cortex-M3,
// mps2-an386: Cortex-M4F). Reset copies .data from flash to RAM, zeroes .bss, enables the FPU
// where there is one, opens the semihosting console and runs main(); main's return value is the
// program's exit status. Every fault and every unexpected interrupt ends the program with status
// 101 after naming the exception on the semihosting console, so a crash is a failed test and
// never a hang.
#include <stdint.h>
#include <stdlib.h>

#include "cortex_m_faults.h"

extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __stack_top__[];

extern int main(void);
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);

void Reset_Handler(void);

// -nostartfiles drops crti/crtn; newlib's __libc_init_array still calls these.
void _init(void) {}
void _fini(void) {}

void Reset_Handler(void) {
  for (uint32_t *src = __data_load__, *dst = __data_start__; dst < __data_end__;) {
    *dst++ = *src++;
  }
  for (uint32_t* dst = __bss_start__; dst < __bss_end__;) {
    *dst++ = 0u;
  }
#if defined(__ARM_FP)
  // CPACR: full access to CP10 and CP11 (the FPU) before the first floating-point instruction.
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm volatile("dsb\n\tisb" ::: "memory");
#endif
  initialise_monitor_handles();
  __libc_init_array();
  exit(main());
}

// The first entry is the initial stack pointer, the others are handler addresses.
typedef union {
  uint32_t* stack_top;
  void (*handler)(void);
} VectorEntry;
#define H(function) \
  { .handler = (function) }
#define RESERVED \
  { .handler = 0 }
#define FAULT_X8                                                                                              \
  H(Fault_Handler), H(Fault_Handler), H(Fault_Handler), H(Fault_Handler), H(Fault_Handler), H(Fault_Handler), \
      H(Fault_Handler), H(Fault_Handler)
enum { kSystemVectors = 16, kMps2Interrupts = 32 };

// Kept by the linker script (KEEP) and forced into the link with -u safepilco_vector_table.
__attribute__((section(".isr_vector"), used))
const VectorEntry safepilco_vector_table[kSystemVectors + kMps2Interrupts] = {
    {.stack_top = __stack_top__},
    H(Reset_Handler),
    H(NMI_Handler),
    H(HardFault_Handler),
    H(MemManage_Handler),
    H(BusFault_Handler),
    H(UsageFault_Handler),
    RESERVED,
    RESERVED,
    RESERVED,
    RESERVED,
    H(SVC_Handler),
    H(DebugMon_Handler),
    RESERVED,
    H(PendSV_Handler),
    H(SysTick_Handler),
    // UART, timer, GPIO, ... interrupts: none is enabled by this port, so any is a fault.
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
};
