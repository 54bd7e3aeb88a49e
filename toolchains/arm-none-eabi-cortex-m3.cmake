# Cortex-M3, no FPU, soft-float ABI; QEMU board mps2-an385.
set(SAFEPILCO_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
set(SAFEPILCO_QEMU_MACHINE mps2-an385)
set(SAFEPILCO_BOARD mps2-an385)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
