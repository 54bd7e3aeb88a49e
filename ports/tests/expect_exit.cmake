# cmake -DEMULATOR=a|b|c -DFIRMWARE=path -DEXPECTED=n -P expect_exit.cmake
string(REPLACE "|" ";" emulator "${EMULATOR}")
execute_process(COMMAND ${emulator} ${FIRMWARE} RESULT_VARIABLE status TIMEOUT 20)
if(NOT status STREQUAL "${EXPECTED}")
  message(FATAL_ERROR "${FIRMWARE}: exit status '${status}', expected ${EXPECTED}")
endif()
message(STATUS "${FIRMWARE}: exit status ${status} as expected")
