# Environments: the paper's tasks (native C++ and MuJoCo), wrappers, external environments over
# JSON lines, the episode driver (action repeat and safe-set check of training, eval and PIL),
# and transition datasets with their CSV format.
# mujoco, nlohmann_json and fmt are found by the top-level CMakeLists.txt.

# Embed the MJCF model files as strings, so that no file has to be found at run time.
set(model_dir ${CMAKE_CURRENT_SOURCE_DIR}/models)
foreach(model inverted_pendulum inverted_double_pendulum swimmer)
  string(TOUPPER ${model} upper)
  file(READ ${model_dir}/${model}.xml SAFEPILCO_XML_${upper})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${model_dir}/${model}.xml)
endforeach()
configure_file(src/embedded_models.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cc @ONLY)

add_library(safepilco_envs
  src/bas.cc
  src/csv.cc
  src/dataset.cc
  src/double_pendulum.cc
  src/env.cc
  src/episode_driver.cc
  src/external_env.cc
  src/input_file.cc
  src/inverted_pendulum.cc
  src/linear_cars.cc
  src/mountain_car.cc
  src/mujoco_env.cc
  src/mujoco_model.cc
  src/pendulum.cc
  src/random.cc
  src/registry.cc
  src/swimmer.cc
  src/wrappers.cc
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_models.cc
)
add_library(safepilco::envs ALIAS safepilco_envs)
target_include_directories(safepilco_envs
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(safepilco_envs
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json safepilco::runtime
  PRIVATE mujoco::mujoco fmt::fmt safepilco::warnings)
