# safepilco::optimiser: the one L-BFGS layer (LBFGSpp) with restarts, limits, a time budget and
# failure containment and concurrent runs (OpenMP), used by the GP fit (gp) and policy optimisation
# (learn).
add_library(safepilco_optimiser src/minimise.cc)
add_library(safepilco::optimiser ALIAS safepilco_optimiser)
target_include_directories(safepilco_optimiser PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(safepilco_optimiser PUBLIC Eigen3::Eigen PRIVATE safepilco::warnings)
set_target_properties(safepilco_optimiser PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(OpenMP_CXX_FOUND)
  target_link_libraries(safepilco_optimiser PRIVATE OpenMP::OpenMP_CXX)
endif()
