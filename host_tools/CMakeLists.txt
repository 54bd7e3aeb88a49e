# The host side: numerical core (moment matching), GP fitting, environments, MATLAB-parity tool,
# learning loop, processor-in-the-loop driver, CLI. Each module may include only the modules
# README.md's architecture table lists for it (checked by .ci/check-includes); a module is added
# after the ones it uses.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP)
add_subdirectory(envs)
add_subdirectory(optimiser)
add_subdirectory(core)
add_subdirectory(gp)
add_subdirectory(refcheck)
add_subdirectory(learn)
add_subdirectory(pil)
add_subdirectory(cli)
if(SAFEPILCO_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
