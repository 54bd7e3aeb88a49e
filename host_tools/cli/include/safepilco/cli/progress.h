// Progress of long steps (model fit, policy optimisation, rollouts). On a terminal one status
// line is rewritten in place (\r); otherwise (a log, CI) each update is a plain line, rate-limited
// so that an optimiser's thousand iterations do not flood the output. Quiet prints nothing.
#ifndef SAFEPILCO_CLI_PROGRESS_H_
#define SAFEPILCO_CLI_PROGRESS_H_

#include <chrono>
#include <cstdio>
#include <string>

namespace safepilco::cli {

class Progress {
 public:
  enum class Style { kTerminal, kPlain, kQuiet };

  Progress(std::FILE* out, Style style);
  // Terminal when `out` is a TTY, plain otherwise; quiet wins.
  static Progress for_stream(std::FILE* out, bool quiet);

  // A transient status ("iteration 2/8: policy optimisation, iter 14, objective -12.3").
  void update(const std::string& status);
  // A permanent line (an iteration summary): clears the status line first.
  void line(const std::string& text);
  // Clears a pending status line (before an error message, or at the end).
  void finish();

  Style style() const { return style_; }

 private:
  std::FILE* out_;
  Style style_;
  std::size_t shown_width_ = 0;
  std::chrono::steady_clock::time_point last_plain_{};
};

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_PROGRESS_H_
