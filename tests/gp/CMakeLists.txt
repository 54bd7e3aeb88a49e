# GP fitting tests: MATLAB/Octave parity, finite-difference gradient checks, fitting behaviour.
find_package(nlohmann_json 3 REQUIRED)
# CI has ../shared beside the clone; a worktree elsewhere can point at it with
# -DSAFEPILCO_GP_REFERENCE_DIR=/path/to/shared/reference/octave.
set(SAFEPILCO_GP_REFERENCE_DIR ${PROJECT_SOURCE_DIR}/../shared/reference/octave
    CACHE PATH "Octave reference vectors for the GP tests")

add_executable(safepilco_gp_tests
  fit_test.cc
  gradient_test.cc
  matlab_parity_test.cc
)
target_compile_definitions(safepilco_gp_tests PRIVATE
  SAFEPILCO_REFERENCE_DIR="${SAFEPILCO_GP_REFERENCE_DIR}")
# White-box gradient tests reach the library's internal headers.
target_include_directories(safepilco_gp_tests PRIVATE ${PROJECT_SOURCE_DIR}/host_tools/gp/src)
target_link_libraries(safepilco_gp_tests PRIVATE safepilco::gp safepilco::envs safepilco::optimiser nlohmann_json::nlohmann_json
                      GTest::gtest_main safepilco::warnings)
gtest_discover_tests(safepilco_gp_tests TEST_PREFIX "gp." DISCOVERY_TIMEOUT 60)
