# The processor-in-the-loop firmware (docs/pil.md): safepilco-pil.elf for the board of this
# cross build. Optionally with a blob linked in:
#   -DSAFEPILCO_PIL_BLOB_C_ARRAY=/path/policy.c   (from `safepilco export --c-array`)
#   -DSAFEPILCO_PIL_BLOB_SYMBOL=<array name>       (default safepilco_blob)
set(SAFEPILCO_PIL_BLOB_C_ARRAY "" CACHE FILEPATH
    "C array source of a blob to link into the PIL firmware (empty: none; upload over the link)")
set(SAFEPILCO_PIL_BLOB_SYMBOL "safepilco_blob" CACHE STRING
    "Name of the unsigned char array in SAFEPILCO_PIL_BLOB_C_ARRAY")
if(SAFEPILCO_PIL_BLOB_C_ARRAY)
  if(NOT EXISTS "${SAFEPILCO_PIL_BLOB_C_ARRAY}")
    message(FATAL_ERROR "SAFEPILCO_PIL_BLOB_C_ARRAY: no such file: ${SAFEPILCO_PIL_BLOB_C_ARRAY}")
  endif()
  set(SAFEPILCO_PIL_HAS_BLOB ON)
endif()
configure_file(builtin_blob.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_blob.cpp @ONLY)

add_executable(safepilco_pil_firmware
  main.cpp
  pil_server.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_blob.cpp)
set_target_properties(safepilco_pil_firmware PROPERTIES OUTPUT_NAME safepilco-pil SUFFIX .elf)
target_include_directories(safepilco_pil_firmware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safepilco_pil_firmware PRIVATE
  safepilco::pil_protocol safepilco::runtime safepilco::board safepilco_device_warnings)
