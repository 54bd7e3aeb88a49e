# GP dynamics models: MAP fitting of full and FITC sparse multi-output GPs, MATLAB parity
# functions (gpr, hypCurb, train, gp0/gp1 factorisations).
add_library(safepilco_gp
  src/cholesky.cc
  src/fit_gp.cc
  src/fit_sparse_gp.cc
  src/fit_common.cc
  src/fitc.cc
  src/full_gp.cc
  src/hyper_transform.cc
  src/kernel.cc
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
# GpPosterior lives in host_tools/core; link its target once it exists, else use the header only.
if(TARGET safepilco::core)
  target_link_libraries(safepilco_gp PUBLIC safepilco::core)
else()
  target_include_directories(safepilco_gp PUBLIC ${PROJECT_SOURCE_DIR}/host_tools/core/include)
endif()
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
