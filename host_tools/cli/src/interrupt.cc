#include "interrupt.h"

#include <unistd.h>

#include <csignal>

#include "safepilco/cli/exit_code.h"

namespace safepilco::cli {
namespace {

volatile std::sig_atomic_t g_requests = 0;
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

extern "C" void on_signal(int) {
  if (g_requests > 0) _exit(static_cast<int>(ExitCode::kInterrupted));
  g_requests = g_requests + 1;
  static const char kMessage[] =
      "\nsafepilco: interrupt: stopping at the next step (the last completed iteration is saved); press Ctrl-C again "
      "to quit now\n";
  const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  (void)ignored;
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_requests = 0;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &g_previous_int);
  sigaction(SIGTERM, &action, &g_previous_term);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

bool InterruptGuard::requested() { return g_requests > 0; }

void InterruptGuard::check() {
  if (requested()) throw Interrupted{};
}

}  // namespace safepilco::cli
