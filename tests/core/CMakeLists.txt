# Numerical-core tests: finite-difference checks of every block, and the vector pair kernel and
# the dense kernels (internal units of core, hence its source directory) on every instruction
# set. Parity with MATLAB PILCO is tests/refcheck.

add_executable(core_tests
  dense_kernels_test.cc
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
if(TARGET safepilco_core_dense_avx2_fma)
  add_test(NAME core.DenseKernels.Avx2BuildSharesNoSymbols
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_dense_avx2_symbols.sh ${CMAKE_NM}
                   $<TARGET_OBJECTS:safepilco_core_dense_avx2_fma>)
endif()
