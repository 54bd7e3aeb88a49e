# Numerical-core tests: finite-difference checks of every block. Parity with MATLAB PILCO is
# tests/refcheck.

add_executable(core_tests
  controller_test.cpp
  moment_matching_test.cpp
  propagation_test.cpp
  state_cost_test.cpp
  trig_moments_test.cpp
)
target_link_libraries(core_tests PRIVATE safepilco::core GTest::gtest_main safepilco::warnings)
gtest_discover_tests(core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)
