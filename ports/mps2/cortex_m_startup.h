// The start-up steps and the vector-table layout every Cortex-M port shares (the MPS2 boards and
// the STM32F405): copy .data from flash and zero .bss (symbols of the linker scripts), give the
// FPU full access, open the semihosting console, run main() and exit with its value; and the
// architecture's 16 system vectors. A board's startup.c calls these in its Reset_Handler and
// appends its own interrupt lines to the table.
#ifndef SAFEPILCO_PORTS_CORTEX_M_STARTUP_H_
#define SAFEPILCO_PORTS_CORTEX_M_STARTUP_H_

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

static inline void cortex_m_init_memory(void) {
  for (uint32_t *src = __data_load__, *dst = __data_start__; dst < __data_end__;) {
    *dst++ = *src++;
  }
  for (uint32_t* dst = __bss_start__; dst < __bss_end__;) {
    *dst++ = 0u;
  }
}

// CPACR: full access to CP10 and CP11 (the FPU) before the first floating-point instruction.
static inline void cortex_m_enable_fpu(void) {
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm volatile("dsb\n\tisb" ::: "memory");
}

// The semihosting console, the C library's constructors, then main(): its return value is the
// program's exit status.
static inline void cortex_m_run_main(void) {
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
#define FAULT_X2 H(Fault_Handler), H(Fault_Handler)
#define FAULT_X8 FAULT_X2, FAULT_X2, FAULT_X2, FAULT_X2
enum { kSystemVectors = 16 };
// Entries 0 .. 15 (ARMv7-M: stack pointer, reset, the faults, SVC, debug monitor, PendSV, SysTick).
#define CORTEX_M_SYSTEM_VECTORS                                                                               \
  {.stack_top = __stack_top__}, H(Reset_Handler), H(NMI_Handler), H(HardFault_Handler), H(MemManage_Handler), \
      H(BusFault_Handler), H(UsageFault_Handler), RESERVED, RESERVED, RESERVED, RESERVED, H(SVC_Handler),     \
      H(DebugMon_Handler), RESERVED, H(PendSV_Handler), H(SysTick_Handler)

#endif  // SAFEPILCO_PORTS_CORTEX_M_STARTUP_H_
