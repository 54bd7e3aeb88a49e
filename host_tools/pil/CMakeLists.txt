# Processor-in-the-loop host driver: safepilco::pil (see docs/pil.md). Being filled in; the
# public header include/safepilco/pil/pil.h is the API.
add_library(safepilco_pil INTERFACE)
add_library(safepilco::pil ALIAS safepilco_pil)
target_include_directories(safepilco_pil INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
