# The processor-in-the-loop firmware (docs/pil.md): safepilco-pil.elf for the board of this
# cross build. Optionally with a blob linked in:
#   -DSAFEPILCO_PIL_BLOB_C_ARRAY=/path/policy.c   (from `safepilco export --c-array`)
#   -DSAFEPILCO_PIL_BLOB_SYMBOL=<array name>       (default safepilco_blob)

# The application, shared by every image.
add_library(safepilco_pil_app OBJECT main.cpp pil_server.cpp)
target_include_directories(safepilco_pil_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safepilco_pil_app PUBLIC safepilco::pil_protocol safepilco::runtime safepilco::board
                                        PRIVATE safepilco_device_warnings)

# One PIL firmware image; blob_c_array (may be empty) is linked in as its built-in blob.
function(safepilco_pil_firmware target output_name blob_c_array blob_symbol)
  if(blob_c_array)
    set(SAFEPILCO_PIL_HAS_BLOB ON)
  else()
    set(SAFEPILCO_PIL_HAS_BLOB OFF)
  endif()
  set(SAFEPILCO_PIL_BLOB_C_ARRAY ${blob_c_array})
  set(SAFEPILCO_PIL_BLOB_SYMBOL ${blob_symbol})
  set(builtin ${CMAKE_CURRENT_BINARY_DIR}/${target}_builtin_blob.cpp)
  configure_file(builtin_blob.cpp.in ${builtin} @ONLY)
  add_executable(${target} ${builtin})
  if(blob_c_array)
    set_source_files_properties(${builtin} PROPERTIES OBJECT_DEPENDS ${blob_c_array})
  endif()
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output_name} SUFFIX .elf)
  target_link_libraries(${target} PRIVATE safepilco_pil_app safepilco_device_warnings)
endfunction()

set(SAFEPILCO_PIL_BLOB_C_ARRAY "" CACHE FILEPATH
    "C array source of a blob to link into the PIL firmware (empty: none; upload over the link)")
set(SAFEPILCO_PIL_BLOB_SYMBOL "safepilco_blob" CACHE STRING
    "Name of the unsigned char array in SAFEPILCO_PIL_BLOB_C_ARRAY")
if(SAFEPILCO_PIL_BLOB_C_ARRAY AND NOT EXISTS "${SAFEPILCO_PIL_BLOB_C_ARRAY}")
  message(FATAL_ERROR "SAFEPILCO_PIL_BLOB_C_ARRAY: no such file: ${SAFEPILCO_PIL_BLOB_C_ARRAY}")
endif()
safepilco_pil_firmware(safepilco_pil_firmware safepilco-pil
  "${SAFEPILCO_PIL_BLOB_C_ARRAY}" "${SAFEPILCO_PIL_BLOB_SYMBOL}")

# The demo firmware: the same application with a built-in blob (written at build time by
# demo_blob_writer under QEMU), so that the linked-in path is built and tested on every board.
add_executable(safepilco_pil_demo_blob_writer demo_blob_writer.cpp)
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
safepilco_pil_firmware(safepilco_pil_demo_firmware safepilco-pil-demo ${demo_blob} safepilco_blob)
