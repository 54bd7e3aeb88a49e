# The processor-in-the-loop firmware (docs/pil.md): safepilco-pil.elf for the board of this
# cross build, with the update service on a policy store in RAM-simulated flash (QEMU has no
# flash controller; docs/flashing.md); on netduinoplus2 also safepilco-pil-flash.elf, the same on
# the STM32F4's flash sectors 1-2 (for hardware). Optionally with a blob linked in:
#   -DSAFEPILCO_PIL_BLOB_C_ARRAY=/path/policy.c   (from `safepilco export --c-array`)
#   -DSAFEPILCO_PIL_BLOB_SYMBOL=<array name>       (default safepilco_blob)

# The application, shared by every image and compiled with each (its capacity depends on the
# board: SAFEPILCO_PIL_PREDICTIVE_GATE, below).
add_library(safepilco_pil_app INTERFACE)
target_sources(safepilco_pil_app INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/main.cc ${CMAKE_CURRENT_SOURCE_DIR}/pil_server.cc)
target_include_directories(safepilco_pil_app INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safepilco_pil_app INTERFACE safepilco::pil_protocol safepilco::runtime safepilco::policy_store
                                                  safepilco_board_api)

# One PIL firmware image for a board; blob_c_array (may be empty) is linked in as its built-in
# blob. The preset's board's images are ports/pil/<name>.elf, an extra board's
# ports/pil/<board>/<name>.elf. flash: the policy store's flash (policy_flash.h), `ram` (RAM that
# the board's linker script leaves alone and QEMU maps: on netduinoplus2 the 64 KiB QEMU has above
# the chip's 128 KiB of SRAM, on MPS2 the 16 MiB PSRAM QEMU maps at 0x21000000) or `stm32f4` (the chip's
# flash controller).
function(safepilco_pil_firmware target output_name blob_c_array blob_symbol board flash)
  if(blob_c_array)
    set(SAFEPILCO_PIL_HAS_BLOB ON)
  else()
    set(SAFEPILCO_PIL_HAS_BLOB OFF)
  endif()
  set(SAFEPILCO_PIL_BLOB_C_ARRAY ${blob_c_array})
  set(SAFEPILCO_PIL_BLOB_SYMBOL ${blob_symbol})
  set(builtin ${CMAKE_CURRENT_BINARY_DIR}/${target}_builtin_blob.cc)
  configure_file(builtin_blob.cc.in ${builtin} @ONLY)
  add_executable(${target} ${builtin} policy_flash_${flash}.cc)
  if(flash STREQUAL "stm32f4")
    target_link_libraries(${target} PRIVATE safepilco_stm32f4_flash)
  elseif(board STREQUAL "netduinoplus2")
    target_compile_definitions(${target} PRIVATE SAFEPILCO_PIL_RAM_FLASH=0x20020000u)
  else()
    target_compile_definitions(${target} PRIVATE SAFEPILCO_PIL_RAM_FLASH=0x21000000u)
  endif()
  if(blob_c_array)
    set_source_files_properties(${builtin} PROPERTIES OBJECT_DEPENDS ${blob_c_array})
  endif()
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output_name} SUFFIX .elf)
  if(NOT board STREQUAL SAFEPILCO_BOARD)
    set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${board})
  endif()
  target_link_libraries(${target} PRIVATE safepilco_pil_app safepilco_ram_flash safepilco_device_warnings)
  # The predictive gate's models and a model section in the staging buffer and store scratch
  # (about 148 KB of RAM at the default capacity): the MPS2 boards have 4 MiB; the STM32F405's
  # 128 KiB hold only the rest.
  if(board MATCHES "^mps2-")
    target_compile_definitions(${target} PRIVATE SAFEPILCO_PIL_PREDICTIVE_GATE=1)
  else()
    target_compile_definitions(${target} PRIVATE SAFEPILCO_PIL_PREDICTIVE_GATE=0)
  endif()
  safepilco_use_board(${target} ${board})
endfunction()

set(SAFEPILCO_PIL_BLOB_C_ARRAY "" CACHE FILEPATH
    "C array source of a blob to link into the PIL firmware (empty: none; upload over the link)")
set(SAFEPILCO_PIL_BLOB_SYMBOL "safepilco_blob" CACHE STRING
    "Name of the unsigned char array in SAFEPILCO_PIL_BLOB_C_ARRAY")
if(SAFEPILCO_PIL_BLOB_C_ARRAY AND NOT EXISTS "${SAFEPILCO_PIL_BLOB_C_ARRAY}")
  message(FATAL_ERROR "SAFEPILCO_PIL_BLOB_C_ARRAY: no such file: ${SAFEPILCO_PIL_BLOB_C_ARRAY}")
endif()
safepilco_preset_boards(boards)
foreach(board ${boards})
  safepilco_board_suffix(${board} suffix)
  safepilco_pil_firmware(safepilco_pil_firmware${suffix} safepilco-pil
    "${SAFEPILCO_PIL_BLOB_C_ARRAY}" "${SAFEPILCO_PIL_BLOB_SYMBOL}" ${board} ram)
endforeach()
if("netduinoplus2" IN_LIST boards)
  safepilco_pil_firmware(safepilco_pil_flash_firmware_netduinoplus2 safepilco-pil-flash
    "${SAFEPILCO_PIL_BLOB_C_ARRAY}" "${SAFEPILCO_PIL_BLOB_SYMBOL}" netduinoplus2 stm32f4)
endif()

# The demo firmware: the same application with a built-in blob (written at build time by
# demo_blob_writer under QEMU), so that the linked-in path is built and tested on every board.
add_executable(safepilco_pil_demo_blob_writer demo_blob_writer.cc)
target_link_libraries(safepilco_pil_demo_blob_writer PRIVATE
  safepilco_synthetic_blob safepilco::board safepilco_device_warnings)
string(REPLACE ";" "|" emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
set(demo_blob ${CMAKE_CURRENT_BINARY_DIR}/demo_blob.c)
add_custom_command(OUTPUT ${demo_blob}
  COMMAND ${CMAKE_COMMAND} -DEMULATOR=${emulator} -DFIRMWARE=$<TARGET_FILE:safepilco_pil_demo_blob_writer>
          -DOUTPUT=${demo_blob} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_to_file.cmake
  DEPENDS safepilco_pil_demo_blob_writer ${CMAKE_CURRENT_SOURCE_DIR}/run_to_file.cmake
  COMMENT "Writing the PIL demo blob (C array)"
  VERBATIM)
foreach(board ${boards})
  safepilco_board_suffix(${board} suffix)
  safepilco_pil_firmware(safepilco_pil_demo_firmware${suffix} safepilco-pil-demo ${demo_blob} safepilco_blob ${board} ram)
endforeach()

# Smoke test of each board's images under QEMU, speaking the link protocol from Python (the
# cross presets have no host tools; tests/pil in the host preset is the full test).
if(SAFEPILCO_BUILD_TESTS)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  foreach(board ${boards})
    safepilco_board_suffix(${board} suffix)
    safepilco_board_emulator(${board} board_emulator)
    string(REPLACE ";" "|" board_emulator "${board_emulator}")
    add_test(NAME pil.smoke.${board}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/pil_smoke.py
        --emulator "${board_emulator}" --board ${board}
        --firmware $<TARGET_FILE:safepilco_pil_firmware${suffix}>
        --demo $<TARGET_FILE:safepilco_pil_demo_firmware${suffix}>)
    set_tests_properties(pil.smoke.${board} PROPERTIES TIMEOUT 120 LABELS pil)
  endforeach()
endif()
