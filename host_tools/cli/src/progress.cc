#include "safepilco/cli/progress.h"

#include <unistd.h>

namespace safepilco::cli {
namespace {

constexpr auto kPlainInterval = std::chrono::seconds(5);
constexpr std::size_t kMaxStatusWidth = 118;

}  // namespace

Progress::Progress(std::FILE* out, Style style) : out_(out), style_(style) {}

Progress Progress::for_stream(std::FILE* out, bool quiet) {
  if (quiet) return Progress(out, Style::kQuiet);
  return Progress(out, ::isatty(::fileno(out)) != 0 ? Style::kTerminal : Style::kPlain);
}

void Progress::update(const std::string& status) {
  switch (style_) {
    case Style::kQuiet: return;
    case Style::kPlain: {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_plain_ < kPlainInterval) return;
      last_plain_ = now;
      std::fprintf(out_, "%s\n", status.c_str());
      break;
    }
    case Style::kTerminal: {
      const std::string shown = status.substr(0, kMaxStatusWidth);
      const std::size_t pad = shown_width_ > shown.size() ? shown_width_ - shown.size() : 0;
      std::fprintf(out_, "\r%s%*s", shown.c_str(), static_cast<int>(pad), "");
      shown_width_ = shown.size();
      break;
    }
  }
  std::fflush(out_);
}

void Progress::finish() {
  if (style_ == Style::kTerminal && shown_width_ > 0) {
    std::fprintf(out_, "\r%*s\r", static_cast<int>(shown_width_), "");
    std::fflush(out_);
    shown_width_ = 0;
  }
}

void Progress::line(const std::string& text) {
  if (style_ == Style::kQuiet) return;
  finish();
  std::fprintf(out_, "%s\n", text.c_str());
  std::fflush(out_);
}

}  // namespace safepilco::cli
