#include "safepilco/cli/learning_curve.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "svg.h"

namespace safepilco::cli {
namespace {

constexpr double kWidth = 720, kHeight = 420;
constexpr double kLeft = 78, kRight = 24, kTop = 48, kBottom = 92;
constexpr double kPlotW = kWidth - kLeft - kRight, kPlotH = kHeight - kTop - kBottom;

using svg::Range;

Range y_range(const LearningCurve& curve) {
  Range r;
  for (const CurvePoint& p : curve.points) {
    if (!p.mean_return) continue;
    r.include(*p.mean_return - p.std_return);
    r.include(*p.mean_return + p.std_return);
  }
  if (curve.random_mean) {
    r.include(*curve.random_mean - curve.random_std);
    r.include(*curve.random_mean + curve.random_std);
  }
  return r.nice(6);
}

class Canvas {
 public:
  Canvas(int iterations, Range y) : iterations_(std::max(1, iterations)), y_(y) {}
  double x(double iteration) const { return kLeft + kPlotW * (iteration - 0.5) / iterations_; }
  double y(double value) const { return kTop + kPlotH * (y_.hi - value) / (y_.hi - y_.lo); }
  const Range& range() const { return y_; }
  int iterations() const { return iterations_; }

 private:
  int iterations_;
  Range y_;
};

void draw_axes(std::string& svg, const Canvas& c) {
  svg::y_ticks(svg, c.range(), 6, kLeft, kLeft + kPlotW, [&](double v) { return c.y(v); });
  const int every = std::max(1, c.iterations() / 12);
  for (int i = 1; i <= c.iterations(); i += every) {
    svg += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" class="tick">{}</text>)",
                       c.x(i), kTop + kPlotH + 16, i);
  }
  svg += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#444"/>)", kLeft, kTop, kPlotW, kPlotH);
  svg += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" class="label">iteration</text>)",
                     kLeft + kPlotW / 2, kTop + kPlotH + 34);
  svg += fmt::format(R"svg(<text transform="translate(18,{:.1f}) rotate(-90)" text-anchor="middle" class="label">return</text>)svg",
                     kTop + kPlotH / 2);
  svg += "\n";
}

void draw_random_band(std::string& svg, const Canvas& c, const LearningCurve& curve) {
  if (!curve.random_mean) return;
  const double top = c.y(*curve.random_mean + curve.random_std);
  const double bottom = c.y(*curve.random_mean - curve.random_std);
  svg += fmt::format(R"(<rect x="{}" y="{:.1f}" width="{}" height="{:.1f}" fill="#bbbbbb" fill-opacity="0.35"/>)",
                     kLeft, top, kPlotW, std::max(0.5, bottom - top));
  svg += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="#888" stroke-dasharray="6,4"/>)",
                     kLeft, c.y(*curve.random_mean), kLeft + kPlotW, c.y(*curve.random_mean));
  svg += "\n";
}

void draw_returns(std::string& svg, const Canvas& c, const LearningCurve& curve) {
  std::string path;
  for (const CurvePoint& p : curve.points) {
    if (!p.mean_return) continue;
    const double px = c.x(p.iteration), py = c.y(*p.mean_return);
    path += fmt::format("{}{:.1f},{:.1f} ", path.empty() ? "M" : "L", px, py);
    if (p.std_return > 0.0) {
      svg += fmt::format(R"(<line x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}" stroke="#1f5fa8" stroke-width="1.2"/>)",
                         px, c.y(*p.mean_return + p.std_return), c.y(*p.mean_return - p.std_return));
    }
  }
  if (!path.empty()) svg += fmt::format(R"(<path d="{}" fill="none" stroke="#1f5fa8" stroke-width="2"/>)", path);
  for (const CurvePoint& p : curve.points) {
    if (p.mean_return) {
      svg += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="4" fill="#1f5fa8"/>)", c.x(p.iteration), c.y(*p.mean_return));
    }
  }
  svg += "\n";
}

// Blocked iterations: a red cross under the axis. Violations: an orange triangle with the count.
void draw_markers(std::string& svg, const Canvas& c, const LearningCurve& curve) {
  const double base = kTop + kPlotH - 10;
  for (const CurvePoint& p : curve.points) {
    const double px = c.x(p.iteration);
    if (p.blocked) {
      svg += fmt::format(R"(<path d="M{0:.1f},{1:.1f} l10,10 m0,-10 l-10,10" stroke="#c62828" stroke-width="2.5"/>)",
                         px - 5, base - 5);
    }
    if (p.violations > 0) {
      const double py = p.mean_return ? c.y(*p.mean_return) - 12 : base - 18;
      svg += fmt::format(R"(<path d="M{0:.1f},{1:.1f} l6,10 h-12 z" fill="#ef8a00"/>)"
                         R"(<text x="{0:.1f}" y="{2:.1f}" text-anchor="middle" class="mark">{3}</text>)",
                         px, py - 10, py - 13, p.violations);
    }
  }
  svg += "\n";
}

void draw_legend(std::string& svg, const LearningCurve& curve) {
  const double y = kHeight - 26;
  double x = kLeft;
  svg += fmt::format(R"(<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="#1f5fa8" stroke-width="2"/>)"
                     R"(<circle cx="{3}" cy="{1}" r="4" fill="#1f5fa8"/>)"
                     R"(<text x="{4}" y="{5}" class="legend">evaluation return (mean ± 1 std)</text>)",
                     x, y, x + 24, x + 12, x + 30, y + 4);
  x += 240;
  if (curve.random_mean) {
    svg += fmt::format(R"(<rect x="{}" y="{}" width="24" height="10" fill="#bbbbbb" fill-opacity="0.6"/>)"
                       R"(<text x="{}" y="{}" class="legend">random policy (mean ± std)</text>)",
                       x, y - 5, x + 30, y + 4);
    x += 225;
  }
  svg += fmt::format(R"(<path d="M{0},{1} l8,8 m0,-8 l-8,8" stroke="#c62828" stroke-width="2.5"/>)"
                     R"(<text x="{2}" y="{3}" class="legend">blocked</text>)",
                     x, y - 4, x + 14, y + 4);
  x += 75;
  svg += fmt::format(R"(<path d="M{0},{1} l6,10 h-12 z" fill="#ef8a00"/><text x="{2}" y="{3}" class="legend">violations</text>)",
                     x + 6, y - 6, x + 16, y + 4);
  svg += "\n";
}

}  // namespace

std::string render_learning_curve_svg(const LearningCurve& curve) {
  int iterations = 1;
  for (const CurvePoint& p : curve.points) iterations = std::max(iterations, p.iteration);
  const Canvas canvas(iterations, y_range(curve));
  std::string svg = svg::begin(kWidth, kHeight, curve.title, kLeft);
  draw_random_band(svg, canvas, curve);
  draw_axes(svg, canvas);
  draw_returns(svg, canvas, curve);
  draw_markers(svg, canvas, curve);
  draw_legend(svg, curve);
  svg += svg::kEnd;
  return svg;
}

}  // namespace safepilco::cli
