# The `safepilco` command line: task files, training runs, export, inspection, evaluation, PIL,
# sweeps over tasks x seeds and the report over their runs.
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

# The built-in task files, compiled in so that the binary works wherever it is installed.
set(SAFEPILCO_BUILTIN_TASKS
    mountain-car inverted-pendulum pendulum-swingup double-pendulum swimmer safe-cars bas safe-swimmer)
set(task_files "")
foreach(task IN LISTS SAFEPILCO_BUILTIN_TASKS)
  list(APPEND task_files ${CMAKE_CURRENT_SOURCE_DIR}/tasks/${task}.toml)
endforeach()
set(builtin_tasks_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_tasks.cc)
add_custom_command(
  OUTPUT ${builtin_tasks_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${builtin_tasks_cpp} -DTASK_DIR=${CMAKE_CURRENT_SOURCE_DIR}/tasks
          "-DNAMES=${SAFEPILCO_BUILTIN_TASKS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_tasks.cmake
  DEPENDS ${task_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_tasks.cmake
  COMMENT "Embedding the built-in task files"
  VERBATIM)

add_library(safepilco_cli_lib STATIC
  src/atomic_file.cc
  src/blob_description.cc
  src/blob_file.cc
  src/c_array.cc
  src/evaluation.cc
  src/exporter.cc
  src/feasibility.cc
  src/gate_model.cc
  src/inducing_points_hint.cc
  src/learning_curve.cc
  src/pil_comparison.cc
  src/progress.cc
  src/report.cc
  src/rollout_plot.cc
  src/run_directory.cc
  src/svg.cc
  src/task_file.cc
  src/task_overrides.cc
  src/toml_reader.cc
  ${builtin_tasks_cpp})
add_library(safepilco::cli_lib ALIAS safepilco_cli_lib)
target_include_directories(safepilco_cli_lib PUBLIC include PRIVATE src)
target_compile_definitions(safepilco_cli_lib PRIVATE SAFEPILCO_VERSION="${PROJECT_VERSION}")
target_link_libraries(safepilco_cli_lib
  PUBLIC safepilco::learn safepilco::core safepilco::envs safepilco::runtime tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
         fmt::fmt
  PRIVATE safepilco::pil safepilco::gp safepilco::warnings)

# The commands live beside main(): only the binary uses them.
add_executable(safepilco
  src/cmd_eval.cc
  src/cmd_export.cc
  src/cmd_inspect.cc
  src/cmd_pil.cc
  src/cmd_report.cc
  src/cmd_sweep.cc
  src/cmd_tasks.cc
  src/cmd_train.cc
  src/cmd_upload.cc
  src/eval_output.cc
  src/interrupt.cc
  src/main.cc
  src/openmp_wait_policy.cc
  src/training_session.cc)
target_compile_definitions(safepilco PRIVATE SAFEPILCO_VERSION="${PROJECT_VERSION}")
target_link_libraries(safepilco PRIVATE safepilco_cli_lib safepilco::pil safepilco::policy_store CLI11::CLI11 safepilco::warnings)
set_target_properties(safepilco PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS safepilco RUNTIME DESTINATION bin)
