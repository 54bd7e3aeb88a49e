#include "svg.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace safepilco::cli::svg {

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

double tick_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * magnitude >= raw) return m * magnitude;
  }
  return 10.0 * magnitude;
}

void Range::include(double v) {
  lo = std::min(lo, v);
  hi = std::max(hi, v);
}

Range Range::nice(int ticks) const {
  if (lo > hi) return {0.0, 1.0};
  const double pad = std::max(1e-9, (hi - lo) * 0.08 + (hi == lo ? std::max(1.0, std::fabs(hi) * 0.1) : 0.0));
  const double step = tick_step(lo - pad, hi + pad, ticks);
  return {std::floor((lo - pad) / step) * step, std::ceil((hi + pad) / step) * step};
}

std::string begin(double width, double height, const std::string& title, double title_x) {
  return fmt::format(
      R"(<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{0}" height="{1}" viewBox="0 0 {0} {1}" font-family="DejaVu Sans, Helvetica, Arial, sans-serif">
<style>.tick{{font-size:11px;fill:#333}} .label{{font-size:13px;fill:#222}} .legend{{font-size:12px;fill:#222}} .mark{{font-size:10px;fill:#ef8a00;font-weight:bold}} .title{{font-size:15px;fill:#111;font-weight:bold}}</style>
<rect width="100%" height="100%" fill="white"/>
<text x="{2}" y="28" class="title">{3}</text>
)",
      width, height, title_x, escape(title));
}

void y_ticks(std::string& svg, const Range& range, int ticks, double x0, double x1,
             const std::function<double(double)>& y) {
  const double step = tick_step(range.lo, range.hi, ticks);
  for (double v = std::ceil(range.lo / step - 1e-9) * step; v <= range.hi + step * 1e-6; v += step) {
    const double py = y(v);
    svg += fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="#e3e3e3"/>)"
                       R"(<text x="{:.1f}" y="{:.1f}" text-anchor="end" class="tick">{:g}</text>)",
                       x0, py, x1, py, x0 - 6, py + 4, std::fabs(v) < step * 1e-6 ? 0.0 : v);
    svg += "\n";
  }
}

}  // namespace safepilco::cli::svg
