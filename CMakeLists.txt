cmake_minimum_required(VERSION 3.25)
project(safepilco VERSION 0.1.0 LANGUAGES C CXX)

# One source tree, two worlds: the host build has everything (runtime, trainer, CLI, tests,
# benchmarks); a cross build (toolchains/*.cmake) has only the device runtime, the ports and the
# runtime tests, which run under qemu-system-arm through CMAKE_CROSSCOMPILING_EMULATOR.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SafepilcoWarnings)
include(SafepilcoBoards)

option(SAFEPILCO_BUILD_TESTS "Build the tests" ON)
if(CMAKE_CROSSCOMPILING)
  set(SAFEPILCO_HOST_TOOLS_DEFAULT OFF)
else()
  set(SAFEPILCO_HOST_TOOLS_DEFAULT ON)
endif()
option(SAFEPILCO_BUILD_HOST_TOOLS "Build the trainer, environments and CLI" ${SAFEPILCO_HOST_TOOLS_DEFAULT})
option(SAFEPILCO_BUILD_BENCHMARKS "Build the host benchmarks (Google Benchmark)" ${SAFEPILCO_HOST_TOOLS_DEFAULT})
# The end-to-end learning runs (label `training`, minutes of CPU each): off in the sanitizer
# preset, where they would take many times longer and add no path the unit tests miss.
option(SAFEPILCO_BUILD_TRAINING_TESTS "Build the end-to-end learning tests" ${SAFEPILCO_HOST_TOOLS_DEFAULT})
option(SAFEPILCO_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang; preset fuzz)" OFF)

if(SAFEPILCO_BUILD_TESTS)
  enable_testing()
endif()

if(SAFEPILCO_BUILD_HOST_TOOLS)
  # Host dependencies are found once here, so that their imported targets are visible to both
  # host_tools/ and tests/ (imported targets are directory-scoped).
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  # Eigen's heap blocks 64-byte aligned in every host translation unit (an ABI setting, hence on
  # the imported target all of them link): the AVX2 build of the dense kernels
  # (host_tools/core/src/dense_kernels.h) splits its loops at 32-byte boundaries, so the same
  # matrix at an address 16 bytes off would round differently from run to run.
  set_property(TARGET Eigen3::Eigen APPEND PROPERTY INTERFACE_COMPILE_DEFINITIONS EIGEN_MAX_ALIGN_BYTES=64)
  find_package(OpenMP)
  find_package(Threads REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  find_package(fmt REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(mujoco REQUIRED)
  find_package(hwy REQUIRED CONFIG)  # Highway: the pair kernel's runtime-dispatched vector code
endif()

add_subdirectory(lib)
add_subdirectory(ports)
if(SAFEPILCO_BUILD_HOST_TOOLS)
  add_subdirectory(host_tools)
endif()
if(SAFEPILCO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SAFEPILCO_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
