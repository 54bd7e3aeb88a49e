// A tiny test harness that runs the same way on the host and on the emulated boards (GoogleTest
// does not cross-build): one line per check, a final "N passed, N failed" line, and main()
// returns finish(): 0 when every check passed, 1 otherwise, which QEMU's semihosting exit turns
// into the process exit status (a failure count would wrap: 256 failures would read as 0).
#ifndef SAFEPILCO_TESTS_RUNTIME_HARNESS_H_
#define SAFEPILCO_TESTS_RUNTIME_HARNESS_H_

#include <cstdio>

namespace harness {

// Records one check; the message is printf-formatted. Returns `ok`.
bool check(bool ok, const char* format, ...) __attribute__((format(printf, 2, 3)));
// Prints a detail line under the current check (e.g. the first failing case of a loop).
void note(const char* format, ...) __attribute__((format(printf, 1, 2)));
// Prints the summary line; returns 0 when every check passed, 1 otherwise.
int finish();

}  // namespace harness

#endif  // SAFEPILCO_TESTS_RUNTIME_HARNESS_H_
