# Tests of host_tools/learn, in seconds. The end-to-end learning runs train the shipped task
# files through the CLI (tests/cli/shipped_tasks_test.cc).
add_executable(learn_unit_tests
  controllers_test.cc
  gaussian_test.cc
  horizon_risk_test.cc
  initial_risk_test.cc
  objective_test.cc
  policy_start_test.cc
  safe_probability_test.cc
  safety_schedule_test.cc
  trainer_test.cc
)
target_link_libraries(learn_unit_tests PRIVATE safepilco::learn GTest::gtest_main safepilco::warnings)
gtest_discover_tests(learn_unit_tests TEST_PREFIX "learn." DISCOVERY_TIMEOUT 60)
