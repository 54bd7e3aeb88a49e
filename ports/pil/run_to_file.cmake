# cmake -DEMULATOR=a|b|c -DFIRMWARE=path -DOUTPUT=file -P run_to_file.cmake
# Runs a firmware under the emulator and writes its console output to OUTPUT (only on success).
string(REPLACE "|" ";" emulator "${EMULATOR}")
execute_process(COMMAND ${emulator} ${FIRMWARE} RESULT_VARIABLE status OUTPUT_VARIABLE text TIMEOUT 60)
if(NOT status STREQUAL "0")
  message(FATAL_ERROR "${FIRMWARE}: exit status '${status}'\n${text}")
endif()
file(WRITE "${OUTPUT}.tmp" "${text}")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
