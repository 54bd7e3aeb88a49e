# Numerical-core tests: finite-difference checks of every block, and the vector pair kernel (an
# internal unit of core, hence its source directory) on every instruction set. Parity with
# MATLAB PILCO is tests/refcheck.

add_executable(core_tests
  gp_factorisation_test.cc
  policy_block_test.cc
  moment_matching_test.cc
  moment_matching_pair_test.cc
  pair_block_kernel_test.cc
  propagation_test.cc
  state_cost_test.cc
  trig_moments_test.cc
)
target_link_libraries(core_tests PRIVATE safepilco::core safepilco::envs hwy::hwy GTest::gtest_main safepilco::warnings)
target_include_directories(core_tests PRIVATE ${PROJECT_SOURCE_DIR}/host_tools/core/src)
gtest_discover_tests(core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
