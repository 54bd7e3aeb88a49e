// SIGINT/SIGTERM during training: the first signal asks the run to stop at the next progress
// report (the trainer's state of the last completed iteration is already on disk); a second one
// exits at once. Either way no file is half-written, because every file is replaced atomically.
#ifndef SAFEPILCO_CLI_INTERRUPT_H_
#define SAFEPILCO_CLI_INTERRUPT_H_

namespace safepilco::cli {

// Thrown from a progress hook once an interrupt was requested.
struct Interrupted {};

// Installs the handlers for its lifetime (restores the previous ones after).
class InterruptGuard {
 public:
  InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
  ~InterruptGuard();

  static bool requested();
  // Throws Interrupted when requested().
  static void check();
};

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_INTERRUPT_H_
