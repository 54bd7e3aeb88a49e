# Board support: safepilco::board, the board API of include/safepilco/board.h for the board this
# build targets. A cross build picks the board with SAFEPILCO_BOARD (set by the toolchain file);
# the host build uses ports/host.
#
# For a cross build, linking safepilco::board makes an executable a bootable image: start-up
# code and vector table, the board's linker script, newlib-nano with rdimon semihosting (console
# and exit status) and libm.

if(CMAKE_CROSSCOMPILING)
  set(SAFEPILCO_BOARD "" CACHE STRING "Board to build for (set by the toolchain file)")
  set(safepilco_mps2_boards mps2-an385 mps2-an386)
  if(NOT SAFEPILCO_BOARD IN_LIST safepilco_mps2_boards)
    message(FATAL_ERROR "SAFEPILCO_BOARD='${SAFEPILCO_BOARD}' is not a supported board "
                        "(supported: ${safepilco_mps2_boards}); use a toolchains/ file")
  endif()

  add_library(safepilco_board STATIC
    mps2/startup.c
    mps2/semihosting.c
    mps2/board_mps2.cpp
    mps2/serial_cmsdk_uart.cpp)
  string(TOUPPER "${SAFEPILCO_BOARD}" board_macro)
  string(REPLACE "-" "_" board_macro "${board_macro}")
  target_compile_definitions(safepilco_board PRIVATE
    SAFEPILCO_BOARD_NAME="${SAFEPILCO_BOARD}" SAFEPILCO_BOARD_${board_macro}=1)
  target_link_options(safepilco_board INTERFACE
    -T${CMAKE_CURRENT_SOURCE_DIR}/mps2/${SAFEPILCO_BOARD}.ld
    -L${CMAKE_CURRENT_SOURCE_DIR}/mps2
    # The vector table lives in an archive member nothing else references.
    -Wl,--undefined=safepilco_vector_table
    --specs=nano.specs --specs=rdimon.specs)
  target_link_libraries(safepilco_board INTERFACE m)
  set_property(TARGET safepilco_board APPEND PROPERTY
    INTERFACE_LINK_DEPENDS
      ${CMAKE_CURRENT_SOURCE_DIR}/mps2/${SAFEPILCO_BOARD}.ld
      ${CMAKE_CURRENT_SOURCE_DIR}/mps2/mps2-sections.ld)

  # newlib-nano's printf has no %f unless _printf_float is linked in; test harnesses that print
  # floats link this as well. Kept apart so that size measurements stay free of printf.
  add_library(safepilco_board_printf_float INTERFACE)
  add_library(safepilco::board_printf_float ALIAS safepilco_board_printf_float)
  target_link_options(safepilco_board_printf_float INTERFACE -Wl,-u,_printf_float)
else()
  set(SAFEPILCO_BOARD host)
  add_library(safepilco_board STATIC host/board_host.cpp)
  add_library(safepilco_board_printf_float INTERFACE)
  add_library(safepilco::board_printf_float ALIAS safepilco_board_printf_float)
endif()
add_library(safepilco::board ALIAS safepilco_board)
target_include_directories(safepilco_board PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(safepilco_board PRIVATE safepilco_device_warnings)

# The PIL link protocol, safepilco::pil_protocol, lives in lib/ (both ends include it).

# Synthetic blobs of any size (benchmarks, PIL demo firmware, PIL tests).
add_library(safepilco_synthetic_blob STATIC common/synthetic_blob.cpp)
target_include_directories(safepilco_synthetic_blob PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/common>)
target_link_libraries(safepilco_synthetic_blob PUBLIC safepilco::runtime PRIVATE safepilco_device_warnings)

if(CMAKE_CROSSCOMPILING)
  add_subdirectory(bench)
  add_subdirectory(pil)
  if(SAFEPILCO_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
