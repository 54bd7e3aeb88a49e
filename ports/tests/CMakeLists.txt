# Board tests, run on the emulated board: exit statuses pass through QEMU, faults end in
# status 101, the FPU is usable, and the instruction counter calibrates exactly.
set(emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
string(REPLACE ";" "|" emulator_arg "${emulator}")

function(safepilco_board_firmware name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE safepilco::board safepilco_device_warnings)
endfunction()

# Runs a firmware and requires a given exit status (CTest alone only knows zero / non-zero).
function(safepilco_expect_exit test firmware status)
  add_test(NAME ${test}
    COMMAND ${CMAKE_COMMAND} -DEMULATOR=${emulator_arg} -DFIRMWARE=$<TARGET_FILE:${firmware}>
            -DEXPECTED=${status} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(${test} PROPERTIES TIMEOUT 30 LABELS board)
endfunction()

foreach(status 0 42)
  safepilco_board_firmware(board_exit_${status} exit_status.cpp)
  target_compile_definitions(board_exit_${status} PRIVATE EXIT_STATUS=${status})
  safepilco_expect_exit(board.exit_status_${status} board_exit_${status} ${status})
endforeach()

safepilco_board_firmware(board_fault bus_fault.cpp)
safepilco_expect_exit(board.fault_exits_101 board_fault 101)

safepilco_board_firmware(board_counter_test counter_test.cpp)
add_test(NAME board.counter_calibration COMMAND board_counter_test)
set_tests_properties(board.counter_calibration PROPERTIES TIMEOUT 60 LABELS board)
