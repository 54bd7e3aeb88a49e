# A minimal firmware-style consumer of the runtime, built two ways by package_test.cmake:
# against the installed package (find_package) and with add_subdirectory(lib).
cmake_minimum_required(VERSION 3.25)
project(safepilco_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
option(CONSUMER_ADD_SUBDIRECTORY "Use add_subdirectory(SAFEPILCO_LIB_DIR) instead of find_package" OFF)
if(CONSUMER_ADD_SUBDIRECTORY)
  add_subdirectory(${SAFEPILCO_LIB_DIR} safepilco)
else()
  find_package(safepilco 0.1 REQUIRED)
endif()
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE safepilco::runtime)
target_compile_definitions(consumer PRIVATE EXPECTED_MAX_BASIS=${EXPECTED_MAX_BASIS}
  EXPECTED_MAX_STATE_DIM=${EXPECTED_MAX_STATE_DIM})
