// Start-up code for the ARM MPS2 FPGA boards as emulated by QEMU (mps2-an385: Cortex-M3,
// mps2-an386: Cortex-M4F). Reset copies .data from flash to RAM, zeroes .bss, enables the FPU
// where there is one, opens the semihosting console and runs main(); main's return value is the
// program's exit status. Every fault and every unexpected interrupt ends the program with status
// 101 after naming the exception on the semihosting console, so a crash is a failed test and
// never a hang.
#include "cortex_m_startup.h"

// -nostartfiles drops crti/crtn; newlib's __libc_init_array still calls these.
void _init(void) {}
void _fini(void) {}

void Reset_Handler(void) {
  cortex_m_init_memory();
#if defined(__ARM_FP)
  cortex_m_enable_fpu();
#endif
  cortex_m_run_main();
}

enum { kMps2Interrupts = 32 };

// Kept by the linker script (KEEP) and forced into the link with -u safepilco_vector_table.
__attribute__((section(".isr_vector"), used))
const VectorEntry safepilco_vector_table[kSystemVectors + kMps2Interrupts] = {
    CORTEX_M_SYSTEM_VECTORS,
    // UART, timer, GPIO, ... interrupts: none is enabled by this port, so any is a fault.
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
    FAULT_X8,
};
