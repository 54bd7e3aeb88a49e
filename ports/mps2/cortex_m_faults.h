// Cortex-M fault and unexpected-interrupt handlers shared by the ports: every one names its
// exception on the semihosting console and ends the program with status 101, so a crash is a
// failed test and never a hang. The named handlers are weak aliases of Fault_Handler; a board
// defines the ones it uses (SysTick_Handler: the instruction counter).
#ifndef SAFEPILCO_PORTS_CORTEX_M_FAULTS_H_
#define SAFEPILCO_PORTS_CORTEX_M_FAULTS_H_

void Fault_Handler(void);
void NMI_Handler(void);
void HardFault_Handler(void);
void MemManage_Handler(void);
void BusFault_Handler(void);
void UsageFault_Handler(void);
void SVC_Handler(void);
void DebugMon_Handler(void);
void PendSV_Handler(void);
void SysTick_Handler(void);

#endif  // SAFEPILCO_PORTS_CORTEX_M_FAULTS_H_
