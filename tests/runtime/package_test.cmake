# cmake -DLIB_DIR=... -DCONSUMER_DIR=... -DWORK_DIR=... -P package_test.cmake
# 1. builds lib/ as a top-level project with a non-default capacity (more basis functions, and a
#    state capacity above the linear kernel's unrolled 16 terms) and installs it;
# 2. builds and runs a consumer that uses find_package(safepilco);
# 3. builds and runs the same consumer with add_subdirectory(lib).
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${LIB_DIR} -B ${WORK_DIR}/lib -DCMAKE_BUILD_TYPE=Release -DSAFEPILCO_MAX_BASIS=50
    -DSAFEPILCO_MAX_STATE_DIM=20 -DCMAKE_INSTALL_PREFIX=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/lib -j2)
run(${CMAKE_COMMAND} --install ${WORK_DIR}/lib)
foreach(file include/safepilco/blob_layout.h include/safepilco/controller.h lib/libsafepilco_runtime.a
        lib/cmake/safepilco/safepilcoConfig.cmake lib/cmake/safepilco/safepilcoConfigVersion.cmake)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${file}")
  endif()
endforeach()
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/find -DCMAKE_PREFIX_PATH=${prefix} -DEXPECTED_MAX_BASIS=50
    -DEXPECTED_MAX_STATE_DIM=20)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/find -j2)
run(${WORK_DIR}/find/consumer)
run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/subdir -DCONSUMER_ADD_SUBDIRECTORY=ON
    -DSAFEPILCO_LIB_DIR=${LIB_DIR} -DEXPECTED_MAX_BASIS=40 -DEXPECTED_MAX_STATE_DIM=10)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/subdir -j2)
run(${WORK_DIR}/subdir/consumer)
message(STATUS "package test passed")
