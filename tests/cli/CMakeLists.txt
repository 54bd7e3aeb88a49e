# CLI tests: task-file parsing and the exporter in-process, then the safepilco binary end to end
# (train a small task, export, inspect, eval, and every bad-input case with its exit code), and
# sweep (GNU parallel, Slurm script) and report on tiny runs and crafted run.json fixtures.
find_package(nlohmann_json 3 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# What every target that compiles cli_process.cc defines: the binary, the test data, and the
# external-environment task of the bridge tests (tests/envs/fake_env.py on this Python).
set(cli_process_definitions
  SAFEPILCO_CLI_BINARY="$<TARGET_FILE:safepilco>"
  SAFEPILCO_CLI_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SAFEPILCO_ENVS_TEST_DIR="${CMAKE_SOURCE_DIR}/tests/envs"
  SAFEPILCO_PYTHON="${Python3_EXECUTABLE}")

# A test executable that runs the binary through cli_process.cc: its sources, the definitions
# above, GTest and nlohmann_json, and the binary built first.
function(safepilco_cli_process_test target)
  add_executable(${target} ${ARGN} cli_process.cc)
  target_compile_definitions(${target} PRIVATE ${cli_process_definitions})
  target_link_libraries(${target} PRIVATE GTest::gtest nlohmann_json::nlohmann_json safepilco::warnings)
  add_dependencies(${target} safepilco)
endfunction()

# One such suite as one CTest entry `cli_<name>` (its tests share what the suite sets up once).
function(safepilco_cli_suite name timeout)
  safepilco_cli_process_test(cli_${name}_test ${ARGN})
  target_link_libraries(cli_${name}_test PRIVATE GTest::gtest_main)
  add_test(NAME cli_${name} COMMAND cli_${name}_test)
  set_tests_properties(cli_${name} PROPERTIES TIMEOUT ${timeout} LABELS cli)
endfunction()

add_executable(cli_unit_test task_file_test.cc export_inspect_test.cc gate_model_test.cc pil_comparison_test.cc
  inducing_points_hint_test.cc)
target_link_libraries(cli_unit_test PRIVATE safepilco::cli_lib safepilco::gp GTest::gtest_main safepilco::warnings)
gtest_discover_tests(cli_unit_test TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)

# One process: the tests share the run the suite trains once.
safepilco_cli_suite(end_to_end 600 cli_end_to_end_test.cc)
target_compile_definitions(cli_end_to_end_test PRIVATE
  SAFEPILCO_CLI_PIL_FIRMWARE="${SAFEPILCO_PIL_FIRMWARE_DIR}/cortex-m4f/ports/pil/safepilco-pil.elf"
  SAFEPILCO_CLI_GATE_CAPACITY=${SAFEPILCO_MAX_GATE_POINTS})

# One process: the tests share the sweep the suite runs once (GNU parallel, .ci/install-deps).
safepilco_cli_suite(sweep_report 300 sweep_report_test.cc)

# Every bad-input class of docs/robustness.md. The timeout turns a reader that blocks (a FIFO, a
# device) into a failure instead of a hang.
safepilco_cli_suite(robustness 600 cli_robustness_test.cc)

# The exit codes that need a situation to be reached (1, 9, 10, 11, --resume mismatches, SIGTERM,
# pil on both boards, bad input under a memory limit); docs/robustness.md.
safepilco_cli_suite(exit_codes 600 cli_exit_codes_test.cc)
target_compile_definitions(cli_exit_codes_test PRIVATE
  SAFEPILCO_CLI_PIL_FIRMWARE="${SAFEPILCO_PIL_FIRMWARE_DIR}/cortex-m4f/ports/pil/safepilco-pil.elf"
  SAFEPILCO_CLI_PIL_FIRMWARE_M3="${SAFEPILCO_PIL_FIRMWARE_DIR}/cortex-m3/ports/pil/safepilco-pil.elf")

# safepilco upload against the firmware's update service under QEMU on a pseudo-terminal, per
# board (docs/flashing.md); skipped (77) when the cross presets have not been built.
safepilco_cli_process_test(cli_upload_test upload_test.cc)
target_link_libraries(cli_upload_test PRIVATE safepilco::pil safepilco_pil_test_blobs util)
foreach(board_dir mps2-an386:cortex-m4f/ports/pil mps2-an385:cortex-m3/ports/pil
                  netduinoplus2:cortex-m4f/ports/pil/netduinoplus2)
  string(REPLACE ":" ";" pair ${board_dir})
  list(GET pair 0 board)
  list(GET pair 1 dir)
  set(images ${SAFEPILCO_PIL_FIRMWARE_DIR}/${dir}/safepilco-pil.elf)
  if(board STREQUAL "netduinoplus2")
    list(APPEND images ${SAFEPILCO_PIL_FIRMWARE_DIR}/${dir}/safepilco-pil-flash.elf)
  endif()
  add_test(NAME cli.upload.${board} COMMAND cli_upload_test ${board} ${images})
  set_tests_properties(cli.upload.${board} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "cli;pil")
endforeach()

# Every built-in task trained from its shipped task file through the binary (minutes each): one
# CTest entry per task and seed, started first (COST) so they overlap the short tests.
if(SAFEPILCO_BUILD_TRAINING_TESTS)
  safepilco_cli_process_test(cli_shipped_tasks_test shipped_tasks_test.cc)
  target_link_libraries(cli_shipped_tasks_test PRIVATE GTest::gtest_main)
  gtest_discover_tests(cli_shipped_tasks_test TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS training TIMEOUT 1800
                       COST 1000 ENVIRONMENT OMP_NUM_THREADS=1)
endif()
