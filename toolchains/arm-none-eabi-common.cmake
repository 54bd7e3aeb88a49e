# Shared part of the bare-metal arm-none-eabi toolchains. The per-CPU files set
# SAFEPILCO_CPU_FLAGS and SAFEPILCO_QEMU_MACHINE, then include this file.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_AR arm-none-eabi-ar)
set(CMAKE_RANLIB arm-none-eabi-ranlib)
set(CMAKE_SIZE arm-none-eabi-size)
# Bare metal cannot link a test program without a linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# -fstack-usage / -fcallgraph-info=su write .su and .ci files beside each object: the embedded
# benchmark (ports/bench) computes the runtime's maximum stack depth from them.
set(SAFEPILCO_STACK_FLAGS "-fstack-usage -fcallgraph-info=su")
set(CMAKE_C_FLAGS_INIT "${SAFEPILCO_CPU_FLAGS} -ffunction-sections -fdata-sections ${SAFEPILCO_STACK_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${SAFEPILCO_CPU_FLAGS} -ffunction-sections -fdata-sections ${SAFEPILCO_STACK_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${SAFEPILCO_CPU_FLAGS} -Wl,--gc-sections -nostartfiles")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Tests run on the emulated board; QEMU's exit status is the program's (semihosting SYS_EXIT_EXTENDED).
# -kernel must come last: CTest appends the test executable right after the emulator command.
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-system-arm -M ${SAFEPILCO_QEMU_MACHINE} -nographic -monitor none -serial none
    -semihosting-config enable=on,target=native -icount shift=0 -kernel)
