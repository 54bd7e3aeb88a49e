# Tests of host_tools/learn. Unit tests run in seconds; learn_training_tests run the full loop
# (minutes each): a high COST makes `ctest -j` start them first, so they overlap the short tests
# instead of finishing last. One OpenMP thread each: `ctest -j` runs them side by side, and
# threads spinning on a busy core only cost time.
add_executable(learn_unit_tests
  controllers_test.cc
  gaussian_test.cc
  horizon_risk_test.cc
  initial_risk_test.cc
  objective_test.cc
  policy_optimiser_test.cc
  safe_probability_test.cc
  safety_schedule_test.cc
  trainer_test.cc
)
target_link_libraries(learn_unit_tests PRIVATE safepilco::learn GTest::gtest_main safepilco::warnings)
gtest_discover_tests(learn_unit_tests TEST_PREFIX "learn." DISCOVERY_TIMEOUT 60)

if(SAFEPILCO_BUILD_TRAINING_TESTS)
  add_executable(learn_training_tests learning_test.cc)
  target_link_libraries(learn_training_tests PRIVATE safepilco::learn GTest::gtest_main safepilco::warnings)
  gtest_discover_tests(learn_training_tests TEST_PREFIX "learn." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS training TIMEOUT 1800 COST 1000
                       ENVIRONMENT OMP_NUM_THREADS=1)
endif()
