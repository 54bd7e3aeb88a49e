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
set(builtin_tasks_cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_tasks.cpp)
add_custom_command(
  OUTPUT ${builtin_tasks_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${builtin_tasks_cpp} -DTASK_DIR=${CMAKE_CURRENT_SOURCE_DIR}/tasks
          "-DNAMES=${SAFEPILCO_BUILTIN_TASKS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_tasks.cmake
  DEPENDS ${task_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_tasks.cmake
  COMMENT "Embedding the built-in task files"
  VERBATIM)

add_library(safepilco_cli_lib STATIC
  src/atomic_file.cpp
  src/blob_description.cpp
  src/blob_file.cpp
  src/c_array.cpp
  src/evaluation.cpp
  src/exporter.cpp
  src/feasibility.cpp
  src/inducing_points_hint.cpp
  src/learning_curve.cpp
  src/pil_comparison.cpp
  src/progress.cpp
  src/report.cpp
  src/rollout_plot.cpp
  src/run_directory.cpp
  src/svg.cpp
  src/task_file.cpp
  src/task_overrides.cpp
  src/toml_reader.cpp
  ${builtin_tasks_cpp})
add_library(safepilco::cli_lib ALIAS safepilco_cli_lib)
target_include_directories(safepilco_cli_lib PUBLIC include PRIVATE src)
target_compile_definitions(safepilco_cli_lib PRIVATE SAFEPILCO_VERSION="${PROJECT_VERSION}")
target_link_libraries(safepilco_cli_lib
  PUBLIC safepilco::learn safepilco::core safepilco::envs safepilco::runtime tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
         fmt::fmt
  PRIVATE safepilco::pil safepilco::warnings)

# The commands live beside main(): only the binary uses them.
add_executable(safepilco
  src/cmd_eval.cpp
  src/cmd_export.cpp
  src/cmd_inspect.cpp
  src/cmd_pil.cpp
  src/cmd_report.cpp
  src/cmd_sweep.cpp
  src/cmd_tasks.cpp
  src/cmd_train.cpp
  src/cmd_upload.cpp
  src/eval_output.cpp
  src/interrupt.cpp
  src/main.cpp
  src/openmp_wait_policy.cpp
  src/training_session.cpp)
target_compile_definitions(safepilco PRIVATE SAFEPILCO_VERSION="${PROJECT_VERSION}")
target_link_libraries(safepilco PRIVATE safepilco_cli_lib safepilco::pil safepilco::policy_store CLI11::CLI11 safepilco::warnings)
set_target_properties(safepilco PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS safepilco RUNTIME DESTINATION bin)
