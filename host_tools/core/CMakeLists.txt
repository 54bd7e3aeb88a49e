# Trainer numerical core: moment matching (gp0/gp2), controllers, costs, propagation, objective
# and their reverse-mode gradients. Uses Eigen and Highway (no other host_tools module); the
# parity tool against MATLAB PILCO is host_tools/refcheck.
add_library(safepilco_core
  src/dense_kernels.cc
  src/dense_kernels_dispatch.cc
  src/gp_factorisation.cc
  src/jacobian.cc
  src/joint_gaussian.cc
  src/linear_policy_block.cc
  src/moment_matching.cc
  src/moment_matching_pair.cc
  src/objective.cc
  src/pair_block_kernel.cc
  src/propagation.cc
  src/rbf_policy_block.cc
  src/rollout.cc
  src/squashed_policy_block.cc
  src/state_cost.cc
  src/trig_moments.cc
)
add_library(safepilco::core ALIAS safepilco_core)
target_include_directories(safepilco_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(safepilco_core PUBLIC Eigen3::Eigen PRIVATE safepilco::warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(safepilco_core PUBLIC OpenMP::OpenMP_CXX)
endif()
# The pair kernel is compiled for AVX-512, AVX2 + FMA, SSE4 and a portable fallback and picks one
# at run time (Highway), so the default build is fast on every x86-64 CPU. SSSE3 adds nothing
# over the fallback for this kernel.
target_link_libraries(safepilco_core PRIVATE hwy::hwy)
target_include_directories(safepilco_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # HWY_TARGET_INCLUDE
set_source_files_properties(src/pair_block_kernel.cc PROPERTIES COMPILE_DEFINITIONS "HWY_DISABLED_TARGETS=HWY_SSSE3")
# The dense kernels (GP fitting's Cholesky, inverse and kernel matrix) are Eigen code, compiled for
# the baseline and, on x86-64, again for AVX2 + FMA (src/dense_kernels.h); dense_kernels_dispatch
# picks one at run time. The AVX2 file is an object library of its own so that the test
# core.DenseKernels.Avx2BuildSharesNoSymbols can read its symbols.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_library(safepilco_core_dense_avx2_fma OBJECT src/dense_kernels_avx2_fma.cc)
  target_link_libraries(safepilco_core_dense_avx2_fma PRIVATE Eigen3::Eigen safepilco::warnings)
  target_compile_options(safepilco_core_dense_avx2_fma PRIVATE -mavx2 -mfma)
  set_target_properties(safepilco_core_dense_avx2_fma PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(safepilco_core PRIVATE $<TARGET_OBJECTS:safepilco_core_dense_avx2_fma>)
endif()
set_target_properties(safepilco_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS safepilco_core ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include FILES_MATCHING PATTERN "*.h")
