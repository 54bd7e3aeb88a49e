# Board tests, run on each emulated board of the preset: exit statuses pass through QEMU, faults
# end in status 101, the FPU is usable, and the instruction counter calibrates exactly. Tests of
# the preset's board are board.<name>; those of the extra boards (cmake/SafepilcoBoards.cmake)
# board.<board>.<name>.
safepilco_preset_boards(boards)
foreach(board ${boards})
  safepilco_board_suffix(${board} suffix)
  safepilco_board_emulator(${board} emulator)
  string(REPLACE ";" "|" emulator_arg "${emulator}")
  if(suffix)
    set(prefix board.${board})
  else()
    set(prefix board)
  endif()

  foreach(status 0 42)
    set(firmware board_exit_${status}${suffix})
    add_executable(${firmware} exit_status_test.cc)
    safepilco_use_board(${firmware} ${board})
    target_link_libraries(${firmware} PRIVATE safepilco_device_warnings)
    target_compile_definitions(${firmware} PRIVATE EXIT_STATUS=${status})
    add_test(NAME ${prefix}.exit_status_${status}
      COMMAND ${CMAKE_COMMAND} -DEMULATOR=${emulator_arg} -DFIRMWARE=$<TARGET_FILE:${firmware}>
              -DEXPECTED=${status} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
    set_tests_properties(${prefix}.exit_status_${status} PROPERTIES TIMEOUT 30 LABELS board)
  endforeach()

  set(firmware board_fault${suffix})
  add_executable(${firmware} bus_fault_test.cc)
  safepilco_use_board(${firmware} ${board})
  target_link_libraries(${firmware} PRIVATE safepilco_device_warnings)
  add_test(NAME ${prefix}.fault_exits_101
    COMMAND ${CMAKE_COMMAND} -DEMULATOR=${emulator_arg} -DFIRMWARE=$<TARGET_FILE:${firmware}>
            -DEXPECTED=101 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(${prefix}.fault_exits_101 PROPERTIES TIMEOUT 30 LABELS board)

  set(firmware board_counter_test${suffix})
  add_executable(${firmware} counter_test.cc)
  safepilco_use_board(${firmware} ${board})
  target_link_libraries(${firmware} PRIVATE safepilco_device_warnings)
  if(board STREQUAL "netduinoplus2")
    # SysTick on the 168 MHz core clock: 125/21 instructions per tick, reported as 6.
    target_compile_definitions(${firmware} PRIVATE SAFEPILCO_EXPECTED_RESOLUTION=6 SAFEPILCO_COUNTER_DRIFT_PPB=100)
  else()
    target_compile_definitions(${firmware} PRIVATE SAFEPILCO_EXPECTED_RESOLUTION=40)
  endif()
  add_test(NAME ${prefix}.counter_calibration COMMAND ${firmware})
  set_tests_properties(${prefix}.counter_calibration PROPERTIES TIMEOUT 60 LABELS board)
endforeach()

# The policy store through the STM32F4 flash driver under QEMU (flash_store_test.cc): what QEMU
# can show (boot choice, reads from memory-mapped flash, the driver reporting that the
# unemulated controller did not erase) in three builds; the power-cut tests run on the host
# (runtime.policy_store).
if("netduinoplus2" IN_LIST boards)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  foreach(mode 0 1 2)
    add_executable(flash_store_test_${mode} flash_store_test.cc)
    target_compile_definitions(flash_store_test_${mode} PRIVATE FLASH_STORE_MODE=${mode})
    target_link_libraries(flash_store_test_${mode} PRIVATE safepilco_runtime_test_support safepilco_stm32f4_flash
                          safepilco_synthetic_blob safepilco_ram_flash safepilco_device_warnings)
    safepilco_use_board(flash_store_test_${mode} netduinoplus2)
  endforeach()
  add_test(NAME board.netduinoplus2.flash_store COMMAND flash_store_test_0)
  set_tests_properties(board.netduinoplus2.flash_store PROPERTIES TIMEOUT 60 LABELS board)
  safepilco_board_emulator(netduinoplus2 emulator)
  string(REPLACE ";" "|" emulator_arg "${emulator}")
  add_test(NAME board.netduinoplus2.flash_store_preloaded
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/flash_store_test.py --emulator "${emulator_arg}"
            --writer $<TARGET_FILE:flash_store_test_1> --preloaded $<TARGET_FILE:flash_store_test_2>
            --image ${CMAKE_CURRENT_BINARY_DIR}/slot_a.bin)
  set_tests_properties(board.netduinoplus2.flash_store_preloaded PROPERTIES TIMEOUT 120 LABELS board)
endif()
