# PIL tests. The protocol test needs nothing else; the firmware test runs the cross-built PIL
# firmware of each board under QEMU and is skipped (exit 77, with a message) when that firmware
# has not been built: build the cortex-m4f and cortex-m3 presets before the host preset's tests
# (.ci/test does). SAFEPILCO_PIL_FIRMWARE_DIR (host_tools/pil) says where they are.
add_library(safepilco_pil_test_blobs STATIC blob_fixtures.cc)
target_link_libraries(safepilco_pil_test_blobs PUBLIC safepilco::pil_protocol safepilco_synthetic_blob
                                               PRIVATE safepilco::warnings)
target_include_directories(safepilco_pil_test_blobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(safepilco_pil_protocol_test protocol_test.cc)
target_link_libraries(safepilco_pil_protocol_test PRIVATE safepilco::pil_protocol GTest::gtest_main safepilco::warnings)
gtest_discover_tests(safepilco_pil_protocol_test TEST_PREFIX pil.)

add_executable(safepilco_pil_unit_test read_blob_file_test.cc upload_client_test.cc)
target_link_libraries(safepilco_pil_unit_test PRIVATE safepilco::pil GTest::gtest_main util safepilco::warnings)
gtest_discover_tests(safepilco_pil_unit_test TEST_PREFIX pil.)

add_executable(safepilco_pil_firmware_test firmware_test.cc)
target_link_libraries(safepilco_pil_firmware_test PRIVATE
  safepilco::pil safepilco_pil_test_blobs safepilco::envs GTest::gtest safepilco::warnings)
# netduinoplus2 (STM32F405) is built by the cortex-m4f preset, into ports/pil/netduinoplus2.
foreach(board_preset mps2-an386:cortex-m4f: mps2-an385:cortex-m3: netduinoplus2:cortex-m4f:/netduinoplus2)
  string(REPLACE ":" ";" pair ${board_preset})
  list(GET pair 0 board)
  list(GET pair 1 preset)
  list(LENGTH pair fields)
  set(subdir "")
  if(fields GREATER 2)
    list(GET pair 2 subdir)
  endif()
  set(firmware_dir ${SAFEPILCO_PIL_FIRMWARE_DIR}/${preset}/ports/pil${subdir})
  add_test(NAME pil.firmware.${board} COMMAND safepilco_pil_firmware_test ${board}
           ${firmware_dir}/safepilco-pil.elf ${firmware_dir}/safepilco-pil-demo.elf)
  set_tests_properties(pil.firmware.${board} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS pil)
endforeach()
