# Trainer numerical core: moment matching (gp0/gp2), controllers, costs, propagation, objective
# and their reverse-mode gradients. Uses Eigen only (no other host_tools module); the parity tool
# against MATLAB PILCO is host_tools/refcheck.
add_library(safepilco_core
  src/gp_factorisation.cpp
  src/jacobian.cpp
  src/joint_gaussian.cpp
  src/linear_controller.cpp
  src/moment_matching.cpp
  src/moment_matching_pair.cpp
  src/objective.cpp
  src/propagation.cpp
  src/rbf_controller.cpp
  src/rollout.cpp
  src/squashed_controller.cpp
  src/state_cost.cpp
  src/trig_moments.cpp
)
add_library(safepilco::core ALIAS safepilco_core)
target_include_directories(safepilco_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(safepilco_core PUBLIC Eigen3::Eigen PRIVATE safepilco::warnings)
if(OpenMP_CXX_FOUND)
  target_link_libraries(safepilco_core PUBLIC OpenMP::OpenMP_CXX)
endif()
# Opt-in: AVX2 + FMA vector units (about 5x faster exp and matrix products than baseline x86-64).
# PUBLIC so that every target sharing Eigen code with the core is compiled the same way, and
# Eigen's heap alignment pinned to 16 bytes so that objects may cross into targets built without
# it. Binaries then need an AVX2/FMA CPU (x86-64-v3).
option(SAFEPILCO_CORE_AVX2 "Compile the numerical core and its users for AVX2 + FMA" OFF)
if(SAFEPILCO_CORE_AVX2)
  target_compile_options(safepilco_core PUBLIC -mavx2 -mfma)
  target_compile_definitions(safepilco_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16)
endif()
set_target_properties(safepilco_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS safepilco_core ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include FILES_MATCHING PATTERN "*.h")
