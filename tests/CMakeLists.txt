# Runtime tests build for the host and for every cross target (run under QEMU); the other test
# sets need the host tools.
add_subdirectory(runtime)
if(SAFEPILCO_BUILD_HOST_TOOLS)
  # The include rules of README.md's Architecture section (also run first by .ci/test).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME layout.includes COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/check-includes)
  add_test(NAME layout.includes_self_test
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/.ci/check-includes --self-test)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(optimiser)
  add_subdirectory(core)
  add_subdirectory(gp)
  add_subdirectory(refcheck)
  add_subdirectory(envs)
  add_subdirectory(learn)
  add_subdirectory(cli)
  add_subdirectory(pil)
endif()
