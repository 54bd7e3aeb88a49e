#include "safepilco/cli/learning_curve.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <iterator>

#include "svg.h"

namespace safepilco::cli {
namespace {

constexpr double kWidth = 720, kHeight = 420;
constexpr double kLeft = 78, kRight = 24, kTop = 48, kBottom = 92;
constexpr double kPlotW = kWidth - kLeft - kRight, kPlotH = kHeight - kTop - kBottom;

using svg::Range;

Range y_range(const LearningCurve& curve) {
  Range r;
  for (const std::vector<CurvePoint>* series : {&curve.points, &curve.best_so_far}) {
    for (const CurvePoint& p : *series) {
      if (!p.mean_return) continue;
      r.include(*p.mean_return - p.std_return);
      r.include(*p.mean_return + p.std_return);
    }
  }
  for (const ReturnBand& band : curve.bands) {
    r.include(band.mean - band.std);
    r.include(band.mean + band.std);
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
    svg += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" class="tick">{}</text>)", c.x(i),
                       kTop + kPlotH + 16, i);
  }
  svg += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#444"/>)", kLeft, kTop, kPlotW,
                     kPlotH);
  svg += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" class="label">iteration</text>)",
                     kLeft + kPlotW / 2, kTop + kPlotH + 34);
  svg += fmt::format(
      R"svg(<text transform="translate(18,{:.1f}) rotate(-90)" text-anchor="middle" class="label">return</text>)svg",
      kTop + kPlotH / 2);
  svg += "\n";
}

struct BandStyle {
  const char* fill;
  double opacity;
  const char* stroke;
};
constexpr BandStyle kBandStyles[] = {{"#bbbbbb", 0.35, "#888"}, {"#e57373", 0.18, "#c62828"}};

void draw_bands(std::string& svg, const Canvas& c, const LearningCurve& curve) {
  for (std::size_t i = 0; i < curve.bands.size() && i < std::size(kBandStyles); ++i) {
    const ReturnBand& band = curve.bands[i];
    const BandStyle& style = kBandStyles[i];
    const double top = c.y(band.mean + band.std);
    const double bottom = c.y(band.mean - band.std);
    svg += fmt::format(R"(<rect x="{}" y="{:.1f}" width="{}" height="{:.1f}" fill="{}" fill-opacity="{}"/>)", kLeft,
                       top, kPlotW, std::max(0.5, bottom - top), style.fill, style.opacity);
    svg += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="{}" stroke-dasharray="6,4"/>)", kLeft,
                       c.y(band.mean), kLeft + kPlotW, c.y(band.mean), style.stroke);
    svg += "\n";
  }
}

constexpr const char* kMainColour = "#1f5fa8";
constexpr const char* kBestColour = "#2e7d32";

void draw_series(std::string& svg, const Canvas& c, const std::vector<CurvePoint>& points, const char* colour) {
  std::string path;
  for (const CurvePoint& p : points) {
    if (!p.mean_return) continue;
    const double px = c.x(p.iteration), py = c.y(*p.mean_return);
    path += fmt::format("{}{:.1f},{:.1f} ", path.empty() ? "M" : "L", px, py);
    if (p.std_return > 0.0) {
      svg +=
          fmt::format(R"(<line x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}" stroke="{3}" stroke-width="1.2"/>)",
                      px, c.y(*p.mean_return + p.std_return), c.y(*p.mean_return - p.std_return), colour);
    }
  }
  if (!path.empty()) svg += fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="2"/>)", path, colour);
  for (const CurvePoint& p : points) {
    if (p.mean_return) {
      svg += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="4" fill="{}"/>)", c.x(p.iteration), c.y(*p.mean_return),
                         colour);
    }
  }
  svg += "\n";
}

// Blocked iterations: a red cross under the axis (with the count when more than one). Violations:
// an orange triangle with the count.
void draw_markers(std::string& svg, const Canvas& c, const LearningCurve& curve) {
  const double base = kTop + kPlotH - 10;
  for (const CurvePoint& p : curve.points) {
    const double px = c.x(p.iteration);
    if (p.blocked > 0) {
      svg += fmt::format(R"(<path d="M{0:.1f},{1:.1f} l10,10 m0,-10 l-10,10" stroke="#c62828" stroke-width="2.5"/>)",
                         px - 5, base - 5);
    }
    if (p.blocked > 1) {
      svg += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" class="mark" fill="#c62828">{}</text>)", px + 8, base + 4,
                         p.blocked);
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

// The width of a legend text at 12 px: about 6.9 px per character (UTF-8 continuation bytes do not count).
double text_width(const std::string& text) {
  const auto characters =
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
  return 6.9 * static_cast<double>(characters);
}

// Legend entries left to right, wrapping onto a second row when the first is full.
void draw_legend(std::string& svg, const LearningCurve& curve) {
  // `symbol`: a format string of x (the entry's left edge), the row's baseline y, offsets of both
  // ({2} x + 24, {3} x + 12, {4} y - 5, {5} y - 4, {6} y - 6, {7} x + 6) and {8} its colour.
  struct Entry {
    const char* symbol;
    const char* colour;
    std::string text;
    double text_dx;  // where the text starts, after the symbol
  };
  constexpr const char* kLine =
      R"(<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{8}" stroke-width="2"/><circle cx="{3}" cy="{1}" r="4" fill="{8}"/>)";
  std::vector<Entry> entries;
  entries.push_back({kLine, kMainColour, curve.points_label, 30.0});
  if (!curve.best_so_far.empty()) entries.push_back({kLine, kBestColour, curve.best_so_far_label, 30.0});
  for (std::size_t i = 0; i < curve.bands.size() && i < std::size(kBandStyles); ++i) {
    entries.push_back({R"(<rect x="{0}" y="{4}" width="24" height="10" fill="{8}" fill-opacity="0.6"/>)",
                       kBandStyles[i].fill, curve.bands[i].label, 30.0});
  }
  entries.push_back(
      {R"(<path d="M{0},{5} l8,8 m0,-8 l-8,8" stroke="{8}" stroke-width="2.5"/>)", "#c62828", "blocked", 14.0});
  entries.push_back({R"(<path d="M{7},{6} l6,10 h-12 z" fill="{8}"/>)", "#ef8a00", "violations", 16.0});
  constexpr double kGap = 16.0;
  auto width_of = [](const Entry& e) { return e.text_dx + text_width(e.text) + kGap; };
  double width = 0.0;
  for (const Entry& e : entries) width += width_of(e);
  const int rows = width > kWidth - kLeft - kRight + kGap ? 2 : 1;
  double x = kLeft, y = kHeight - 26 - 10.0 * (rows - 1);
  for (const Entry& e : entries) {
    if (x + width_of(e) > kWidth - kRight + kGap && x > kLeft) {
      x = kLeft;
      y += 20;
    }
    svg += fmt::format(fmt::runtime(e.symbol), x, y, x + 24, x + 12, y - 5, y - 4, y - 6, x + 6, e.colour);
    svg += fmt::format(R"(<text x="{}" y="{}" class="legend">{}</text>)", x + e.text_dx, y + 4, svg::escape(e.text));
    x += width_of(e);
  }
  svg += "\n";
}

}  // namespace

std::string render_learning_curve_svg(const LearningCurve& curve) {
  int iterations = 1;
  for (const CurvePoint& p : curve.points) iterations = std::max(iterations, p.iteration);
  const Canvas canvas(iterations, y_range(curve));
  std::string svg = svg::begin(kWidth, kHeight, curve.title, kLeft);
  draw_bands(svg, canvas, curve);
  draw_axes(svg, canvas);
  if (!curve.best_so_far.empty()) draw_series(svg, canvas, curve.best_so_far, kBestColour);
  draw_series(svg, canvas, curve.points, kMainColour);
  draw_markers(svg, canvas, curve);
  draw_legend(svg, curve);
  svg += svg::kEnd;
  return svg;
}

}  // namespace safepilco::cli
