// The two Arm semihosting calls the fault path needs, without libc (QEMU:
// -semihosting-config enable=on,target=native). Everything else goes through newlib's rdimon.
#ifndef SAFEPILCO_PORTS_MPS2_SEMIHOSTING_H_
#define SAFEPILCO_PORTS_MPS2_SEMIHOSTING_H_

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

// SYS_WRITE0: writes a NUL-terminated string to the debug console.
void semihosting_write0(const char* text);
// SYS_EXIT_EXTENDED with ADP_Stopped_ApplicationExit: QEMU exits with `status`.
__attribute__((noreturn)) void semihosting_exit(int status);

#ifdef __cplusplus
}
#endif

#endif  // SAFEPILCO_PORTS_MPS2_SEMIHOSTING_H_
