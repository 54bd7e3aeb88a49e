// Default for the Eigen / invariant failure hook: stop here. Weak, so that a firmware (reset,
// log) or a test harness (report and exit) replaces it without touching lib/.
#include "safepilco/eigen.h"

extern "C" __attribute__((weak, noreturn)) void safepilco_assert_failed(void) { __builtin_trap(); }
