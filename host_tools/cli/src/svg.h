// What the run directory's plots (learning-curve.svg, rollout.svg) share: one look (fonts, text
// classes, white background, title), 1-2-5 ticks and text escaping. Plain SVG 1.1.
#ifndef SAFEPILCO_CLI_SRC_SVG_H_
#define SAFEPILCO_CLI_SRC_SVG_H_

#include <functional>
#include <limits>
#include <string>

namespace safepilco::cli::svg {

std::string escape(const std::string& text);

// A 1-2-5 tick step giving about `target` intervals over [lo, hi].
double tick_step(double lo, double hi, int target);

struct Range {
  double lo = std::numeric_limits<double>::infinity();  // empty until include()
  double hi = -std::numeric_limits<double>::infinity();
  void include(double v);
  // Padded and widened to whole ticks of about `ticks` intervals; [0, 1] when empty.
  Range nice(int ticks) const;
};

// The document up to and including the title (classes tick, label, legend, mark, title).
std::string begin(double width, double height, const std::string& title, double title_x);
inline constexpr const char* kEnd = "</svg>\n";

// Grid lines from x0 to x1 with value labels left of x0 at the ticks of `range`; `y` maps a
// value to its pixel row.
void y_ticks(std::string& svg, const Range& range, int ticks, double x0, double x1,
             const std::function<double(double)>& y);

}  // namespace safepilco::cli::svg

#endif  // SAFEPILCO_CLI_SRC_SVG_H_
