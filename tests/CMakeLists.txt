# Runtime tests build for the host and for every cross target (run under QEMU); the other test
# sets need the host tools.
add_subdirectory(runtime)
if(SAFEPILCO_BUILD_HOST_TOOLS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(core)
  add_subdirectory(gp)
  add_subdirectory(refcheck)
  add_subdirectory(envs)
  add_subdirectory(learn)
  add_subdirectory(cli)
  add_subdirectory(pil)
endif()
