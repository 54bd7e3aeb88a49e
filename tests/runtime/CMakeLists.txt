# One set of runtime tests, built for the host and for each board (run under qemu-system-arm via
# CMAKE_CROSSCOMPILING_EMULATOR). Each program prints a line per check and exits with the number
# of failed checks; CTest judges by exit status only (no PASS_REGULAR_EXPRESSION).
add_library(safepilco_runtime_test_support STATIC harness.cc spec.cc independent_writer.cc)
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
  # The board's header here; each image links its board (start-up code, linker script,
  # semihosting console and exit status); %e/%f in check lines.
  target_link_libraries(safepilco_runtime_test_support PUBLIC safepilco_board_api safepilco::board_printf_float)
endif()

# On a cross build, one image per board of the preset (cmake/SafepilcoBoards.cmake) from the same
# objects: runtime.<test> on the preset's board, runtime.<test>.<board> on the others.
function(safepilco_runtime_test name timeout)
  if(NOT CMAKE_CROSSCOMPILING)
    add_executable(${name}_test ${name}_test.cc)
    target_link_libraries(${name}_test PRIVATE safepilco_runtime_test_support safepilco::warnings)
    add_test(NAME runtime.${name} COMMAND ${name}_test)
    set_tests_properties(runtime.${name} PROPERTIES TIMEOUT ${timeout} LABELS runtime)
    return()
  endif()
  add_library(${name}_objects OBJECT ${name}_test.cc)
  # Emulated soft-float double references are slow: sample less densely on the boards.
  target_compile_definitions(${name}_objects PRIVATE SAFEPILCO_FAST_MATH_SAMPLES=20000)
  target_link_libraries(${name}_objects PRIVATE safepilco_runtime_test_support safepilco::warnings)
  safepilco_preset_boards(boards)
  foreach(board ${boards})
    safepilco_board_suffix(${board} suffix)
    add_executable(${name}_test${suffix} $<TARGET_OBJECTS:${name}_objects>)
    target_link_libraries(${name}_test${suffix} PRIVATE safepilco_runtime_test_support)
    safepilco_use_board(${name}_test${suffix} ${board})
    if(board STREQUAL "netduinoplus2" AND (name STREQUAL "gate" OR name STREQUAL "predictive_gate"))
      # gate_test keeps ten Controllers (11.8 KB each) statically, 134 KB of .bss: more than the
      # chip's 128 KiB at 0x20000000, within the 192 KiB QEMU's model maps there
      # (ports/stm32f4/stm32f405.ld). predictive_gate_test keeps two GateModels (37 KB each at M = 40),
      # a model spec and a 34 KB blob buffer. The other tests and the PIL firmware fit the real 128 KiB.
      target_link_options(${name}_test${suffix} PRIVATE -Wl,--defsym=__ram_size__=192K)
    endif()
    if(suffix)
      set(test runtime.${name}.${board})
    else()
      set(test runtime.${name})
    endif()
    add_test(NAME ${test} COMMAND ${name}_test${suffix})
    set_tests_properties(${test} PROPERTIES TIMEOUT ${timeout} LABELS runtime)
  endforeach()
endfunction()

safepilco_runtime_test(policy 60)
safepilco_runtime_test(blob 120)
safepilco_runtime_test(gate 60)
safepilco_runtime_test(step_paths 120)
safepilco_runtime_test(fast_math 120)
safepilco_runtime_test(predictive_gate 120)

# The policy store on a simulated NOR flash, power cut at every step (host: the nested cut loops
# are many thousands of reboots; the store's code is the same freestanding code on the boards).
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(policy_store_test policy_store_test.cc)
  target_link_libraries(policy_store_test PRIVATE safepilco_runtime_test_support safepilco::policy_store safepilco::warnings)
  add_test(NAME runtime.policy_store COMMAND policy_store_test)
  set_tests_properties(runtime.policy_store PROPERTIES TIMEOUT 120 LABELS runtime)
endif()

# Install + find_package and add_subdirectory(lib) from a separate consumer project: host only,
# and not again in the sanitizer build (it tests packaging, and costs two extra builds of lib).
if(NOT CMAKE_CROSSCOMPILING AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME runtime.package
    COMMAND ${CMAKE_COMMAND} -DLIB_DIR=${PROJECT_SOURCE_DIR}/lib -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test -P ${CMAKE_CURRENT_SOURCE_DIR}/package_test.cmake)
  set_tests_properties(runtime.package PROPERTIES TIMEOUT 480 LABELS runtime)
endif()
