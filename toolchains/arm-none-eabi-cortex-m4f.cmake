# Cortex-M4F with the single-precision FPU, hard-float ABI; QEMU board mps2-an386. The same
# build also makes and tests images for the STM32F405 of QEMU's netduinoplus2 (ports/stm32f4):
# same CPU, so no preset of its own.
set(SAFEPILCO_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(SAFEPILCO_QEMU_MACHINE mps2-an386)
set(SAFEPILCO_BOARD mps2-an386)
set(SAFEPILCO_EXTRA_BOARDS netduinoplus2)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
