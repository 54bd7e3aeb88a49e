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
    add_executable(${firmware} exit_status.cpp)
    safepilco_use_board(${firmware} ${board})
    target_link_libraries(${firmware} PRIVATE safepilco_device_warnings)
    target_compile_definitions(${firmware} PRIVATE EXIT_STATUS=${status})
    add_test(NAME ${prefix}.exit_status_${status}
      COMMAND ${CMAKE_COMMAND} -DEMULATOR=${emulator_arg} -DFIRMWARE=$<TARGET_FILE:${firmware}>
              -DEXPECTED=${status} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
    set_tests_properties(${prefix}.exit_status_${status} PROPERTIES TIMEOUT 30 LABELS board)
  endforeach()

  set(firmware board_fault${suffix})
  add_executable(${firmware} bus_fault.cpp)
  safepilco_use_board(${firmware} ${board})
  target_link_libraries(${firmware} PRIVATE safepilco_device_warnings)
  add_test(NAME ${prefix}.fault_exits_101
    COMMAND ${CMAKE_COMMAND} -DEMULATOR=${emulator_arg} -DFIRMWARE=$<TARGET_FILE:${firmware}>
            -DEXPECTED=101 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(${prefix}.fault_exits_101 PROPERTIES TIMEOUT 30 LABELS board)

  set(firmware board_counter_test${suffix})
  add_executable(${firmware} counter_test.cpp)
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
