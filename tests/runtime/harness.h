// A tiny test harness that runs the same way on the host and on the emulated boards (GoogleTest
// does not cross-build): one line per check, a final "N passed, N failed" line, and main()
// returns the failure count, which QEMU's semihosting exit turns into the process exit status.
#ifndef SAFEPILCO_TESTS_RUNTIME_HARNESS_H_
#define SAFEPILCO_TESTS_RUNTIME_HARNESS_H_

#include <cstdio>

namespace harness {

// Records one check; the message is printf-formatted. Returns `ok`.
bool check(bool ok, const char* format, ...) __attribute__((format(printf, 2, 3)));
// Prints a detail line under the current check (e.g. the first failing case of a loop).
void note(const char* format, ...) __attribute__((format(printf, 1, 2)));
// Prints the summary line and returns the number of failed checks.
int finish();

}  // namespace harness

#endif  // SAFEPILCO_TESTS_RUNTIME_HARNESS_H_
