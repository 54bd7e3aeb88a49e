# Host benchmarks of the trainer's numerical core (Google Benchmark). Run all of them and write
# the JSON report with:  cmake --build --preset host --target bench-trainer
# Module bench (README.md, Architecture): may use envs, core, gp, refcheck, learn and lib.
find_package(benchmark REQUIRED)
set(SAFEPILCO_BENCH_PROBLEM ${SAFEPILCO_CORE_REFERENCE_DIR}/bench_D10_E8_n300_H15.json)

add_executable(safepilco_bench_trainer trainer_bench.cc)
target_link_libraries(safepilco_bench_trainer PRIVATE hwy::hwy safepilco::core safepilco::refcheck safepilco::gp safepilco::envs
                                                      benchmark::benchmark safepilco::warnings)
target_compile_definitions(safepilco_bench_trainer PRIVATE
  SAFEPILCO_BENCH_PROBLEM="${SAFEPILCO_BENCH_PROBLEM}")
set_target_properties(safepilco_bench_trainer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

add_custom_target(bench-trainer
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/bench
  # Passive OpenMP waiting, as the safepilco binary runs (host_tools/cli/src/openmp_wait_policy.h).
  COMMAND ${CMAKE_COMMAND} -E env OMP_WAIT_POLICY=PASSIVE $<TARGET_FILE:safepilco_bench_trainer> --benchmark_out=${CMAKE_BINARY_DIR}/bench/trainer.json
          --benchmark_out_format=json --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
  DEPENDS safepilco_bench_trainer
  USES_TERMINAL
  COMMENT "Trainer numerical-core benchmarks -> ${CMAKE_BINARY_DIR}/bench/trainer.json")
