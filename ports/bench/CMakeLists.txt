# Embedded benchmarks (issue 2, item 9). One command:
#   cmake --build --preset cortex-m4f --target bench-embedded
# writes build/<preset>/bench/embedded.json (see docs/BENCHMARKS.md, "Device runtime").
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(safepilco_bench_step bench_step.cc)
target_link_libraries(safepilco_bench_step PRIVATE safepilco_synthetic_blob safepilco::board safepilco_device_warnings)

# Size by difference: the same program with and without the runtime; neither prints.
add_executable(safepilco_size_probe size_probe.cc)
target_link_libraries(safepilco_size_probe PRIVATE safepilco::runtime safepilco::board safepilco_device_warnings)
add_executable(safepilco_size_baseline size_probe.cc)
target_compile_definitions(safepilco_size_baseline PRIVATE SAFEPILCO_SIZE_PROBE_BASELINE=1)
target_link_libraries(safepilco_size_baseline PRIVATE safepilco::runtime safepilco::board safepilco_device_warnings)

string(REPLACE ";" "|" emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
get_filename_component(preset "${CMAKE_BINARY_DIR}" NAME)  # presets build into build/<preset>
set(report ${CMAKE_BINARY_DIR}/bench/embedded.json)
add_custom_target(bench-embedded
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/embedded_report.py
    --emulator "${emulator}"
    --bench $<TARGET_FILE:safepilco_bench_step>
    --probe $<TARGET_FILE:safepilco_size_probe>
    --baseline $<TARGET_FILE:safepilco_size_baseline>
    --size-tool ${CMAKE_SIZE}
    --runtime-objects "$<JOIN:$<TARGET_OBJECTS:safepilco_runtime>,|>"
    --board ${SAFEPILCO_BOARD}
    --preset ${preset}
    --out ${report}
  DEPENDS safepilco_bench_step safepilco_size_probe safepilco_size_baseline safepilco_runtime
  BYPRODUCTS ${report}
  COMMENT "Measuring the device runtime on ${SAFEPILCO_BOARD} (instructions, flash, RAM, stack)"
  VERBATIM)

# The benchmark firmware also runs as a test, so that it keeps building and working; its
# figures are checked against the targets only by the bench-embedded report, not here.
if(SAFEPILCO_BUILD_TESTS)
  add_test(NAME bench.embedded_step_smoke COMMAND safepilco_bench_step)
  set_tests_properties(bench.embedded_step_smoke PROPERTIES TIMEOUT 120 LABELS bench)
  add_test(NAME bench.embedded_report_refuses_missing_call_graph
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/embedded_report_test.py)
  set_tests_properties(bench.embedded_report_refuses_missing_call_graph PROPERTIES TIMEOUT 30 LABELS bench)
endif()

# The same benchmark firmware on the preset's extra boards (the STM32F405 in cortex-m4f).
safepilco_preset_boards(boards)
foreach(board ${boards})
  safepilco_board_suffix(${board} suffix)
  if(NOT suffix)
    continue()
  endif()
  add_executable(safepilco_bench_step${suffix} bench_step.cc)
  target_link_libraries(safepilco_bench_step${suffix} PRIVATE safepilco_synthetic_blob safepilco_device_warnings)
  safepilco_use_board(safepilco_bench_step${suffix} ${board})
  if(board STREQUAL "netduinoplus2")
    # The predictive-gate benchmark keeps two GateModels (37 KB each at the default capacity) and
    # a 16 KB blob buffer: above the chip's 128 KiB at 0x20000000, within the 192 KiB QEMU maps
    # there (as gate_test, tests/runtime/CMakeLists.txt).
    target_link_options(safepilco_bench_step${suffix} PRIVATE -Wl,--defsym=__ram_size__=192K)
  endif()
  if(SAFEPILCO_BUILD_TESTS)
    add_test(NAME bench.embedded_step_smoke.${board} COMMAND safepilco_bench_step${suffix})
    set_tests_properties(bench.embedded_step_smoke.${board} PROPERTIES TIMEOUT 120 LABELS bench)
  endif()
endforeach()
