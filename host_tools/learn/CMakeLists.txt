# safepilco::learn: trainable controllers, the (safe) objective and its risk term, policy
# optimisation and the PILCO / SafePILCO learning loop.
add_library(safepilco_learn
  src/gaussian.cc
  src/mvn_qmc.cc
  src/policy_optimiser.cc
  src/safe_probability.cc
  src/safety_schedule.cc
)
add_library(safepilco::learn ALIAS safepilco_learn)
target_include_directories(safepilco_learn
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/lib/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(safepilco_learn PUBLIC Eigen3::Eigen PRIVATE safepilco::warnings)
