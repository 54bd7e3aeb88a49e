# Tests of host_tools/optimiser (the L-BFGS layer of the GP fit and policy optimisation).
add_executable(optimiser_tests minimise_test.cc)
target_link_libraries(optimiser_tests PRIVATE safepilco::optimiser GTest::gtest_main safepilco::warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(optimiser_tests PRIVATE OpenMP::OpenMP_CXX)  # threads lent to a run left alone
endif()
gtest_discover_tests(optimiser_tests TEST_PREFIX "optimiser." DISCOVERY_TIMEOUT 60)
