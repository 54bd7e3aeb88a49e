# libFuzzer targets (SAFEPILCO_BUILD_FUZZERS, preset `fuzz`: clang with ASan + UBSan, whose
# flags build every library with -fsanitize=fuzzer-no-link). .ci/fuzz builds and runs them on
# the seed corpora in fuzz/corpus/<target>; docs/robustness.md says how to run them longer.
set(safepilco_fuzzers
  blob_loader_fuzzer=safepilco::runtime
  pil_frame_fuzzer=safepilco::pil_protocol
  task_file_fuzzer=safepilco::cli_lib
  csv_fuzzer=safepilco::envs
  external_reply_fuzzer=safepilco::envs)
foreach(entry ${safepilco_fuzzers})
  string(REPLACE "=" ";" pair ${entry})
  list(GET pair 0 name)
  list(GET pair 1 library)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${library} safepilco::warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
