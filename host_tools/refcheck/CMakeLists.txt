# Parity with MATLAB PILCO: reads the Octave reference vectors and recomputes every quantity with
# the numerical core and the GP code (library safepilco::refcheck, shared by the parity tests and
# the benchmarks, and the safepilco-refcheck tool). Above core and gp: it uses both, and nothing
# below it uses it.

# CI has ../shared beside the clone; a worktree elsewhere points at it with
# -DSAFEPILCO_CORE_REFERENCE_DIR=/path/to/shared/reference/octave (parity tests, benchmarks).
set(SAFEPILCO_CORE_REFERENCE_DIR ${PROJECT_SOURCE_DIR}/../shared/reference/octave
    CACHE PATH "Octave reference vectors (MATLAB PILCO) for the parity tests and benchmarks")

add_library(safepilco_refcheck src/reference_file.cc src/refcheck.cc)
add_library(safepilco::refcheck ALIAS safepilco_refcheck)
target_include_directories(safepilco_refcheck PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(safepilco_refcheck PUBLIC safepilco::core nlohmann_json::nlohmann_json
                                         PRIVATE safepilco::gp safepilco::warnings)

add_executable(safepilco-refcheck tools/refcheck_main.cc)
target_link_libraries(safepilco-refcheck PRIVATE safepilco::refcheck safepilco::warnings)
set_target_properties(safepilco-refcheck PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
install(TARGETS safepilco-refcheck RUNTIME DESTINATION bin)
