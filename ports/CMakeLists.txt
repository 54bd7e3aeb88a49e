# Board support: safepilco::board, the board API of include/safepilco/board.h for the board this
# build targets. A cross build picks the board with SAFEPILCO_BOARD (set by the toolchain file);
# the host build uses ports/host.
#
# For a cross build, linking safepilco::board makes an executable a bootable image: start-up
# code and vector table, the board's linker script, newlib-nano with rdimon semihosting (console
# and exit status) and libm.
#
# A cross build may also build further boards with the same CPU (SAFEPILCO_EXTRA_BOARDS, set by
# the toolchain file: the cortex-m4f preset adds the STM32F405 of QEMU's netduinoplus2), so that
# they are tested without a preset of their own. Each has a library safepilco_board_<name> and an
# emulator command; cmake/SafepilcoBoards.cmake lists them (safepilco_preset_boards) for the
# test, benchmark and firmware directories, which build one image per board.

# The board API's header alone: code that calls the board (test harnesses, the PIL application)
# and is linked into images of several boards uses this; each image links its board's library.
add_library(safepilco_board_api INTERFACE)
target_include_directories(safepilco_board_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)

# Makes a board library's images bootable: its linker script (DIR/LDSCRIPT, which includes
# DIR/SECTIONS), the vector table kept, newlib-nano with rdimon semihosting, libm; a change to
# either script relinks.
function(safepilco_bootable_board target dir ldscript sections)
  target_link_options(${target} INTERFACE
    -T${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${ldscript}
    -L${CMAKE_CURRENT_SOURCE_DIR}/${dir}
    # The vector table lives in an archive member nothing else references.
    -Wl,--undefined=safepilco_vector_table
    --specs=nano.specs --specs=rdimon.specs)
  target_link_libraries(${target} INTERFACE m)
  set_property(TARGET ${target} APPEND PROPERTY
    INTERFACE_LINK_DEPENDS
      ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${ldscript}
      ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${sections})
endfunction()

if(CMAKE_CROSSCOMPILING)
  set(SAFEPILCO_BOARD "" CACHE STRING "Board to build for (set by the toolchain file)")
  set(safepilco_mps2_boards mps2-an385 mps2-an386)
  if(NOT SAFEPILCO_BOARD IN_LIST safepilco_mps2_boards)
    message(FATAL_ERROR "SAFEPILCO_BOARD='${SAFEPILCO_BOARD}' is not a supported board "
                        "(supported: ${safepilco_mps2_boards}); use a toolchains/ file")
  endif()

  add_library(safepilco_board STATIC
    mps2/startup.c
    mps2/cortex_m_faults.c
    mps2/semihosting.c
    mps2/cortex_m_board.cc
    mps2/board_mps2.cc
    mps2/serial_cmsdk_uart.cc)
  string(TOUPPER "${SAFEPILCO_BOARD}" board_macro)
  string(REPLACE "-" "_" board_macro "${board_macro}")
  target_compile_definitions(safepilco_board PRIVATE
    SAFEPILCO_BOARD_NAME="${SAFEPILCO_BOARD}" SAFEPILCO_BOARD_${board_macro}=1)
  safepilco_bootable_board(safepilco_board mps2 ${SAFEPILCO_BOARD}.ld mps2-sections.ld)

  # newlib-nano's printf has no %f unless _printf_float is linked in; test harnesses that print
  # floats link this as well. Kept apart so that size measurements stay free of printf.
  add_library(safepilco_board_printf_float INTERFACE)
  add_library(safepilco::board_printf_float ALIAS safepilco_board_printf_float)
  target_link_options(safepilco_board_printf_float INTERFACE -Wl,-u,_printf_float)
else()
  set(SAFEPILCO_BOARD host)
  add_library(safepilco_board STATIC host/board_host.cc)
  add_library(safepilco_board_printf_float INTERFACE)
  add_library(safepilco::board_printf_float ALIAS safepilco_board_printf_float)
endif()
add_library(safepilco::board ALIAS safepilco_board)
target_link_libraries(safepilco_board PUBLIC safepilco_board_api PRIVATE safepilco_device_warnings)
# The preset's own board and its emulator (the toolchain's CMAKE_CROSSCOMPILING_EMULATOR).
set_property(GLOBAL PROPERTY SAFEPILCO_BOARDS ${SAFEPILCO_BOARD})
set_property(GLOBAL PROPERTY SAFEPILCO_BOARD_TARGET_${SAFEPILCO_BOARD} safepilco_board)
set_property(GLOBAL PROPERTY SAFEPILCO_BOARD_EMULATOR_${SAFEPILCO_BOARD} "${CMAKE_CROSSCOMPILING_EMULATOR}")

# STM32F405 (QEMU netduinoplus2, Cortex-M4F): ports/stm32f4, built in the cortex-m4f preset.
if(CMAKE_CROSSCOMPILING AND "netduinoplus2" IN_LIST SAFEPILCO_EXTRA_BOARDS)
  add_library(safepilco_board_netduinoplus2 STATIC
    stm32f4/startup.c
    mps2/cortex_m_faults.c
    mps2/semihosting.c
    mps2/cortex_m_board.cc
    stm32f4/board_stm32f4.cc
    stm32f4/serial_stm32f4_usart.cc)
  target_include_directories(safepilco_board_netduinoplus2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mps2)
  target_link_libraries(safepilco_board_netduinoplus2 PUBLIC safepilco_board_api PRIVATE safepilco_device_warnings)
  safepilco_bootable_board(safepilco_board_netduinoplus2 stm32f4 stm32f405.ld stm32f4-sections.ld)
  # The flash controller driver behind lib's FlashDevice, for the policy store (docs/flashing.md).
  add_library(safepilco_stm32f4_flash STATIC stm32f4/flash_stm32f4.cc)
  target_include_directories(safepilco_stm32f4_flash PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/stm32f4)
  target_link_libraries(safepilco_stm32f4_flash PUBLIC safepilco::policy_store PRIVATE safepilco_device_warnings)
  target_compile_options(safepilco_stm32f4_flash PRIVATE -Os)
  set(netduino_emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
  list(TRANSFORM netduino_emulator REPLACE "^${SAFEPILCO_QEMU_MACHINE}$" netduinoplus2)
  set_property(GLOBAL APPEND PROPERTY SAFEPILCO_BOARDS netduinoplus2)
  set_property(GLOBAL PROPERTY SAFEPILCO_BOARD_TARGET_netduinoplus2 safepilco_board_netduinoplus2)
  set_property(GLOBAL PROPERTY SAFEPILCO_BOARD_EMULATOR_netduinoplus2 "${netduino_emulator}")
endif()

# The PIL link protocol, safepilco::pil_protocol, lives in lib/ (both ends include it).

# Synthetic blobs of any size (benchmarks, PIL demo firmware, PIL tests).
add_library(safepilco_synthetic_blob STATIC common/synthetic_blob.cc)
target_include_directories(safepilco_synthetic_blob PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common>)
target_link_libraries(safepilco_synthetic_blob PUBLIC safepilco::runtime PRIVATE safepilco_device_warnings)

# NOR flash simulated in RAM behind lib's FlashDevice (the PIL firmware's policy store under QEMU,
# the flash-store tests).
add_library(safepilco_ram_flash STATIC common/ram_flash.cc)
target_include_directories(safepilco_ram_flash PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common>)
target_link_libraries(safepilco_ram_flash PUBLIC safepilco::policy_store PRIVATE safepilco_device_warnings)

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(bench)
  add_subdirectory(pil)
  if(SAFEPILCO_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
