# One set of runtime tests, built for the host and for each board (run under qemu-system-arm via
# CMAKE_CROSSCOMPILING_EMULATOR). Each program prints a line per check and exits with the number
# of failed checks; CTest judges by exit status only (no PASS_REGULAR_EXPRESSION).
add_library(safepilco_runtime_test_support STATIC harness.cpp spec.cpp test_writer.cpp)
target_include_directories(safepilco_runtime_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(safepilco_runtime_test_support
  PUBLIC safepilco::runtime
  PRIVATE safepilco::warnings)
# Eigen's heap check (set_is_malloc_allowed) is compiled into the test code that uses lib's types.
target_compile_definitions(safepilco_runtime_test_support PUBLIC EIGEN_RUNTIME_NO_MALLOC)
if(CMAKE_CROSSCOMPILING)
  if(NOT TARGET safepilco::board)
    message(WARNING "runtime tests: no safepilco::board target (ports/); cross-built tests are skipped")
    return()
  endif()
  # Start-up code, linker script, semihosting console and exit status; %e/%f in check lines.
  target_link_libraries(safepilco_runtime_test_support PUBLIC safepilco::board safepilco::board_printf_float)
endif()

function(safepilco_runtime_test name timeout)
  add_executable(${name} ${name}.cpp)
  if(CMAKE_CROSSCOMPILING)
    # Emulated soft-float double references are slow: sample less densely on the boards.
    target_compile_definitions(${name} PRIVATE SAFEPILCO_FAST_MATH_SAMPLES=20000)
  endif()
  target_link_libraries(${name} PRIVATE safepilco_runtime_test_support safepilco::warnings)
  add_test(NAME runtime.${name} COMMAND ${name})
  set_tests_properties(runtime.${name} PROPERTIES TIMEOUT ${timeout} LABELS runtime)
endfunction()

safepilco_runtime_test(test_policy 60)
safepilco_runtime_test(test_blob 120)
safepilco_runtime_test(test_gate 60)
safepilco_runtime_test(test_step_paths 120)
safepilco_runtime_test(test_fast_math 120)

# Install + find_package and add_subdirectory(lib) from a separate consumer project: host only,
# and not again in the sanitizer build (it tests packaging, and costs two extra builds of lib).
if(NOT CMAKE_CROSSCOMPILING AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME runtime.package
    COMMAND ${CMAKE_COMMAND} -DLIB_DIR=${PROJECT_SOURCE_DIR}/lib -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
  set_tests_properties(runtime.package PROPERTIES TIMEOUT 480 LABELS runtime)
endif()
