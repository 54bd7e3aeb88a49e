# GP dynamics models: MAP fitting of full and FITC sparse multi-output GPs, MATLAB parity
# functions (gpr, hypCurb, train, gp0/gp1 factorisations).
add_library(safepilco_gp
  src/fit_gp.cc
  src/fit_sparse_gp.cc
  src/fit_common.cc
  src/fitc.cc
  src/full_gp.cc
  src/hyper_transform.cc
  src/jitter.cc
  src/kmeans.cc
  src/matlab_gp.cc
  src/normalisation.cc
  src/predict.cc
  src/training_data.cc
)
add_library(safepilco::gp ALIAS safepilco_gp)
target_include_directories(safepilco_gp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(safepilco_gp PUBLIC Eigen3::Eigen PRIVATE safepilco::envs safepilco::optimiser safepilco::warnings)
# GpPosterior, the SE kernel and the Cholesky primitives live in host_tools/core.
target_link_libraries(safepilco_gp PUBLIC safepilco::core)
if(OpenMP_CXX_FOUND)
  target_link_libraries(safepilco_gp PRIVATE OpenMP::OpenMP_CXX)
endif()
set_target_properties(safepilco_gp PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS safepilco_gp ARCHIVE DESTINATION lib)

if(SAFEPILCO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(safepilco_gp_bench bench/fit_benchmark.cc)
  target_include_directories(safepilco_gp_bench PRIVATE src)
  target_link_libraries(safepilco_gp_bench PRIVATE safepilco::gp safepilco::envs benchmark::benchmark safepilco::warnings)
endif()
