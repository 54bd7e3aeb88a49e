# The device runtime: policies, blob loader and encoder, safety gate, Controller facade; and the
# PIL link protocol (safepilco::pil_protocol).
# Freestanding C++17: float32, fixed-capacity Eigen, no heap, no exceptions, no RTTI, libm-free.
# Works as part of this repository, as `add_subdirectory(lib)` from a firmware project, or as a
# top-level project; installs a CMake package so that firmware can `find_package(safepilco)`.
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(safepilco_runtime VERSION 0.1.0 LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()
if(NOT DEFINED PROJECT_VERSION OR PROJECT_VERSION STREQUAL "")
  set(PROJECT_VERSION 0.1.0)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Capacity, chosen by the firmware at configure time (see include/safepilco/config.h).
set(SAFEPILCO_MAX_STATE_DIM 10 CACHE STRING "Largest state dimension a blob may have")
set(SAFEPILCO_MAX_ACTION_DIM 2 CACHE STRING "Largest action dimension a blob may have")
set(SAFEPILCO_MAX_BASIS 40 CACHE STRING "Largest number of RBF basis functions a blob may have")
set(SAFEPILCO_MAX_CLAUSES 8 CACHE STRING "Largest number of safe-set clauses a blob may have")
set(SAFEPILCO_MAX_LITERALS_PER_CLAUSE 4 CACHE STRING "Largest number of literals in one safe-set clause")
set(SAFEPILCO_MAX_GATE_POINTS 40 CACHE STRING "Largest number of inducing inputs of a blob's gate model (v2)")

# Eigen settings for M-profile targets (docs/embedded.md section 2): no 16-byte padding of
# fixed-size members, no iostream machinery. They change Eigen's ABI, so they are PUBLIC (every
# translation unit that sees lib's types agrees). On the host they stay off by default: host
# tools mix lib's consumers with Eigen code that does not link lib, and must all agree too.
if(CMAKE_CROSSCOMPILING)
  set(SAFEPILCO_EMBEDDED_EIGEN_DEFAULT ON)
else()
  set(SAFEPILCO_EMBEDDED_EIGEN_DEFAULT OFF)
endif()
option(SAFEPILCO_EMBEDDED_EIGEN "EIGEN_MAX_STATIC_ALIGN_BYTES=0 and EIGEN_NO_IO (PUBLIC)"
       ${SAFEPILCO_EMBEDDED_EIGEN_DEFAULT})

# The freestanding rules every archive of lib/ is built under: no exceptions, no RTTI, no guard
# variables; on the device a static, small stack per function (a VLA, alloca or big temporary
# fails the build); and the device warnings where the enclosing project defines them.
function(safepilco_freestanding_archive target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti -fno-threadsafe-statics)
  if(CMAKE_CROSSCOMPILING)
    target_compile_options(${target} PRIVATE -fstack-usage -Wstack-usage=512)
  endif()
  if(TARGET safepilco_device_warnings)
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:safepilco_device_warnings>)
  endif()
endfunction()

# An archive beside the runtime, built on it under the same rules: safepilco::<name>, installed
# as libsafepilco_<name>.a.
function(safepilco_runtime_archive name)
  add_library(safepilco_${name} STATIC ${ARGN})
  add_library(safepilco::${name} ALIAS safepilco_${name})
  set_target_properties(safepilco_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME safepilco_${name})
  target_link_libraries(safepilco_${name} PUBLIC safepilco_runtime)
  safepilco_freestanding_archive(safepilco_${name})
endfunction()

add_library(safepilco_runtime STATIC
  src/assert_handler.cc
  src/blob_encoder.cc
  src/blob_loader.cc
  src/controller.cc
  src/controller_step.cc
  src/crc32.cc
  src/fast_math.cc
  src/names.cc
  src/policy.cc
  src/predictive_gate.cc
  src/safe_set.cc
)
add_library(safepilco::runtime ALIAS safepilco_runtime)
set_target_properties(safepilco_runtime PROPERTIES EXPORT_NAME runtime OUTPUT_NAME safepilco_runtime)
target_compile_features(safepilco_runtime PUBLIC cxx_std_17)
target_include_directories(safepilco_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The imported Eigen target brings its headers in as SYSTEM includes.
target_link_libraries(safepilco_runtime PUBLIC Eigen3::Eigen)
target_compile_definitions(safepilco_runtime
  PUBLIC
    SAFEPILCO_MAX_STATE_DIM=${SAFEPILCO_MAX_STATE_DIM}
    SAFEPILCO_MAX_ACTION_DIM=${SAFEPILCO_MAX_ACTION_DIM}
    SAFEPILCO_MAX_BASIS=${SAFEPILCO_MAX_BASIS}
    SAFEPILCO_MAX_CLAUSES=${SAFEPILCO_MAX_CLAUSES}
    SAFEPILCO_MAX_LITERALS_PER_CLAUSE=${SAFEPILCO_MAX_LITERALS_PER_CLAUSE}
    SAFEPILCO_MAX_GATE_POINTS=${SAFEPILCO_MAX_GATE_POINTS}
    $<$<BOOL:${SAFEPILCO_EMBEDDED_EIGEN}>:EIGEN_MAX_STATIC_ALIGN_BYTES=0>
    $<$<BOOL:${SAFEPILCO_EMBEDDED_EIGEN}>:EIGEN_NO_IO>
  PRIVATE
    SAFEPILCO_BUILDING_RUNTIME
    # A fixed-size Eigen temporary above this is a compile error, not a stack overflow.
    EIGEN_STACK_ALLOCATION_LIMIT=16384)
safepilco_freestanding_archive(safepilco_runtime)
if(CMAKE_CROSSCOMPILING)
  # The call graph feeds the maximum-stack-depth report of ports/bench (bench-embedded). A
  # compiler cache would restore the objects without their .ci files, so it stays off here.
  target_compile_options(safepilco_runtime PRIVATE -fcallgraph-info=su)
  set_target_properties(safepilco_runtime PROPERTIES CXX_COMPILER_LAUNCHER "")
endif()
# Let the compiler fuse a * b + c (VFMA on FPv4): the step's arithmetic is mostly that. Tests
# compare against double precision with a tolerance, never bit for bit.
target_compile_options(safepilco_runtime PRIVATE -ffp-contract=fast)
# The per-step code is built for speed, the rest (loader, encoder, set-up, names) for size.
set_source_files_properties(src/blob_encoder.cc src/blob_loader.cc src/controller.cc src/names.cc
  PROPERTIES COMPILE_OPTIONS -Os)
set_source_files_properties(src/policy.cc src/controller_step.cc src/safe_set.cc src/fast_math.cc
  src/predictive_gate.cc PROPERTIES COMPILE_OPTIONS -O2)

# The processor-in-the-loop link protocol (include/safepilco/pil_protocol.h): one codec for the
# PIL firmware (ports/pil) and the host driver (host_tools/pil). Same freestanding rules as the
# runtime; a separate archive so that firmware without a PIL link does not carry it.
safepilco_runtime_archive(pil_protocol src/pil_protocol.cc src/pil_plant_config.cc)

# Power-loss-safe policy storage in flash (include/safepilco/policy_store.h): two slots with a
# commit marker, behind the FlashDevice interface. Same rules; its own archive, linked only by
# firmware that stores policies in flash.
safepilco_runtime_archive(policy_store src/policy_store.cc)
target_compile_options(safepilco_policy_store PRIVATE -Os)

# Installed package: include/, lib/libsafepilco_runtime.a, lib/cmake/safepilco/.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(SAFEPILCO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/safepilco)
install(TARGETS safepilco_runtime safepilco_pil_protocol safepilco_policy_store EXPORT safepilcoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT safepilcoTargets NAMESPACE safepilco:: DESTINATION ${SAFEPILCO_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/safepilcoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/safepilcoConfig.cmake
  INSTALL_DESTINATION ${SAFEPILCO_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/safepilcoConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/safepilcoConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/safepilcoConfigVersion.cmake
  DESTINATION ${SAFEPILCO_INSTALL_CMAKEDIR})
