# Warnings are errors in our own code. Third-party headers come in as SYSTEM includes.
add_library(safepilco_warnings INTERFACE)
add_library(safepilco::warnings ALIAS safepilco_warnings)
target_compile_options(safepilco_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

# The device runtime additionally forbids silent float -> double promotion (soft-float on M4F).
add_library(safepilco_device_warnings INTERFACE)
target_link_libraries(safepilco_device_warnings INTERFACE safepilco_warnings)
target_compile_options(safepilco_device_warnings INTERFACE -Wdouble-promotion -Wshadow -Wundef)
