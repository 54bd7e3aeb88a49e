// See cortex_m_faults.h.
#include "cortex_m_faults.h"

#include <stdint.h>

#include "semihosting.h"

enum { kFaultExitStatus = 101 };  // safepilco::board::kFaultExitStatus

static const char* exception_name(uint32_t number) {
  switch (number) {
    case 2: return "NMI";
    case 3: return "HardFault";
    case 4: return "MemManage";
    case 5: return "BusFault";
    case 6: return "UsageFault";
    case 11: return "SVCall";
    case 12: return "DebugMonitor";
    case 14: return "PendSV";
    case 15: return "SysTick";
    default: return number >= 16 ? "interrupt" : "reserved";
  }
}

void Fault_Handler(void) {
  uint32_t ipsr;
  __asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  const uint32_t number = ipsr & 0x1FFu;
  // No libc here: the fault may have left its state inconsistent.
  char digits[4] = {(char)('0' + number / 100 % 10), (char)('0' + number / 10 % 10), (char)('0' + number % 10), '\0'};
  semihosting_write0("safepilco: fault, exception ");
  semihosting_write0(digits);
  semihosting_write0(" (");
  semihosting_write0(exception_name(number));
  semihosting_write0(")\n");
  semihosting_exit(kFaultExitStatus);
}

#define WEAK_FAULT __attribute__((weak, alias("Fault_Handler")))
void NMI_Handler(void) WEAK_FAULT;
void HardFault_Handler(void) WEAK_FAULT;
void MemManage_Handler(void) WEAK_FAULT;
void BusFault_Handler(void) WEAK_FAULT;
void UsageFault_Handler(void) WEAK_FAULT;
void SVC_Handler(void) WEAK_FAULT;
void DebugMon_Handler(void) WEAK_FAULT;
void PendSV_Handler(void) WEAK_FAULT;
void SysTick_Handler(void) WEAK_FAULT;  // the board's instruction counter defines it
