# Trainer numerical core: moment matching (gp0/gp2), controllers, costs, propagation, objective
# and their reverse-mode gradients; reference-file checking (library + safepilco-refcheck).
add_library(safepilco_core
  src/gp_factorisation.cpp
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
