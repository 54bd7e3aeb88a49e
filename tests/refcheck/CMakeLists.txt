# Parity with MATLAB PILCO (Octave vectors in ../shared): every reference file recomputed by the
# core and GP code through safepilco::refcheck, and the safepilco-refcheck CLI on good and bad files.
set(SAFEPILCO_REFERENCE_DIR ${SAFEPILCO_CORE_REFERENCE_DIR})
if(NOT EXISTS ${SAFEPILCO_REFERENCE_DIR}/losssat.json)
  message(WARNING "tests/refcheck: no reference vectors in ${SAFEPILCO_REFERENCE_DIR}; the parity tests will fail. "
                  "Set SAFEPILCO_CORE_REFERENCE_DIR.")
endif()

add_executable(refcheck_tests reference_parity_test.cc)
target_link_libraries(refcheck_tests PRIVATE safepilco::refcheck GTest::gtest_main safepilco::warnings)
target_compile_definitions(refcheck_tests PRIVATE SAFEPILCO_REFERENCE_DIR="${SAFEPILCO_REFERENCE_DIR}")
gtest_discover_tests(refcheck_tests TEST_PREFIX "refcheck." DISCOVERY_TIMEOUT 60)

# safepilco-refcheck on every reference file, then on bad input (exit status and message checked).
file(GLOB reference_files ${SAFEPILCO_REFERENCE_DIR}/*.json)
foreach(f IN LISTS reference_files)
  get_filename_component(name ${f} NAME_WE)
  add_test(NAME refcheck.file.${name} COMMAND safepilco-refcheck ${f})
endforeach()

set(bad ${CMAKE_CURRENT_BINARY_DIR}/refcheck_inputs)
file(MAKE_DIRECTORY ${bad})
file(WRITE ${bad}/malformed.json "{\"meta\": {\"description\": \"truncated\"}, \"data\": [1, 2,")
file(WRITE ${bad}/unknown_layout.json "{\"meta\": {}, \"shapes\": {\"foo\": [1, 1]}, \"data\": {\"foo\": 1}}")
file(WRITE ${bad}/bad_shape.json
  "{\"meta\": {}, \"shapes\": {\"gTrig_i\": [1, 2], \"gTrig_e\": [1, 2], \"m\": [2, 1], \"s\": [2, 2], \"gTrig\": {\"M\": [4, 1]}}, \"data\": {\"gTrig_i\": [1, 2], \"gTrig_e\": [1, 1], \"m\": [0, 0], \"s\": [[1, 0]], \"gTrig\": {\"M\": [0, 1, 0, 1]}}}")
if(EXISTS ${SAFEPILCO_REFERENCE_DIR}/losssat.json)
  file(READ ${SAFEPILCO_REFERENCE_DIR}/losssat.json losssat)
  string(REPLACE "\"L\": 0.90303184271812076" "\"L\": 0.90303194271812076" perturbed "${losssat}")
  if(perturbed STREQUAL losssat)
    message(FATAL_ERROR "tests/refcheck: could not perturb losssat.json (value not found)")
  endif()
else()
  set(perturbed "{}")
endif()
file(WRITE ${bad}/perturbed_losssat.json "${perturbed}")

function(refcheck_expect name status regex)
  add_test(NAME refcheck.bad.${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECTED=${status} -DREGEX=${regex}
                   "-DCOMMAND=$<TARGET_FILE:safepilco-refcheck>;${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endfunction()
refcheck_expect(missing_file 2 "cannot open file" ${bad}/does_not_exist.json)
refcheck_expect(malformed_json 2 "malformed JSON" ${bad}/malformed.json)
refcheck_expect(unknown_layout 2 "unknown layout" ${bad}/unknown_layout.json)
refcheck_expect(shape_mismatch 1 "cannot be computed" ${bad}/bad_shape.json)
refcheck_expect(perturbed_value 1 "FAIL .*cases\\[0\\]\\.L: max relative error" ${bad}/perturbed_losssat.json)
refcheck_expect(good_and_bad 2 "cannot open file" ${SAFEPILCO_REFERENCE_DIR}/gtrig_gsin.json ${bad}/does_not_exist.json)
refcheck_expect(no_arguments 64 "usage")
refcheck_expect(bad_tolerance 64 "--tol needs a positive number" --tol x ${SAFEPILCO_REFERENCE_DIR}/gtrig_gsin.json)
