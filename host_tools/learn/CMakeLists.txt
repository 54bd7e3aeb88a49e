# safepilco::learn: trainable controllers, the (safe) objective and its risk term, policy
# optimisation and the PILCO / SafePILCO learning loop.
find_package(nlohmann_json REQUIRED)
add_library(safepilco_learn
  src/controllers.cc
  src/episodes.cc
  src/gaussian.cc
  src/initial_risk.cc
  src/json.cc
  src/model_fit.cc
  src/mvn_qmc.cc
  src/objective.cc
  src/policy_start.cc
  src/safe_probability.cc
  src/safety_schedule.cc
  src/train_from_data.cc
  src/trainer.cc
)
add_library(safepilco::learn ALIAS safepilco_learn)
target_include_directories(safepilco_learn
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(safepilco_learn
  PUBLIC Eigen3::Eigen safepilco::runtime safepilco::core safepilco::gp safepilco::envs nlohmann_json::nlohmann_json
  PRIVATE safepilco::optimiser safepilco::warnings)
