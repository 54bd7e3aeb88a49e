// OpenMP threads that wait by spinning (libgomp's default) take the CPU from everything else on
// a busy machine: beside other work, a 2-thread pendulum swing-up iteration took 3-13 times as
// long as with 1 thread, and with passive waiting as long as 1 thread (docs/BENCHMARKS.md).
// libgomp reads OMP_WAIT_POLICY once, before main(), so the default is set by running the binary
// again with it set; a user's own setting is kept.
#ifndef SAFEPILCO_CLI_SRC_OPENMP_WAIT_POLICY_H_
#define SAFEPILCO_CLI_SRC_OPENMP_WAIT_POLICY_H_

namespace safepilco::cli {

// Without OMP_WAIT_POLICY in the environment: sets it to PASSIVE and replaces the process with
// the same binary and arguments (same PID and open files). Returns only when the variable was
// already set, or when the exec failed (the run then only waits less politely).
void ensure_passive_openmp_wait(char** argv);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_SRC_OPENMP_WAIT_POLICY_H_
