#include "harness.h"

#include <cstdarg>
#include <cstdlib>

namespace harness {
namespace {
int passed = 0;
int failed = 0;
}  // namespace

bool check(bool ok, const char* format, ...) {
  std::printf("%s ", ok ? "PASS" : "FAIL");
  va_list args;
  va_start(args, format);
  std::vprintf(format, args);
  va_end(args);
  std::printf("\n");
  (ok ? passed : failed) += 1;
  return ok;
}

void note(const char* format, ...) {
  std::printf("     ");
  va_list args;
  va_start(args, format);
  std::vprintf(format, args);
  va_end(args);
  std::printf("\n");
}

int finish() {
  std::printf("%d passed, %d failed\n", passed, failed);
  std::fflush(stdout);
  return failed == 0 ? 0 : 1;
}

}  // namespace harness

// An Eigen assertion (e.g. a heap allocation inside a no-malloc region) or a runtime invariant
// failure ends the test program with a failure status instead of trapping.
extern "C" void safepilco_assert_failed(void) {
  std::printf("FAIL safepilco_assert_failed: Eigen assertion or runtime invariant violated\n");
  harness::finish();
  std::exit(100);
}
