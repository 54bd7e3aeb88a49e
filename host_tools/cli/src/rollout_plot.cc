#include "safepilco/cli/rollout_plot.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "svg.h"

namespace safepilco::cli {
namespace {

constexpr double kWidth = 720, kLeft = 78, kRight = 24, kTop = 48, kPanelH = 112, kGap = 34, kLegendH = 44;
constexpr double kPlotW = kWidth - kLeft - kRight;
constexpr const char* kPredicted = "#1f5fa8";
constexpr const char* kExecuted = "#ef8a00";
constexpr const char* kBound = "#c62828";

struct Bound {
  double value;
  std::string text;  // e.g. "<= 20.5"
};

// The finite bounds of every literal on dimension d (a clause is an OR across dimensions, so a
// line marks where that literal stops holding, not always where the set ends).
std::vector<Bound> bounds_on(const SafeSet& set, int d) {
  std::vector<Bound> out;
  for (int c = 0; c < set.count; ++c) {
    for (int l = 0; l < set.clauses[c].count; ++l) {
      const Literal& literal = set.clauses[c].literals[l];
      if (literal.dim != d) continue;
      const double lo = literal.lo, hi = literal.hi;
      switch (literal.relation) {
        case Relation::kAtMost: out.push_back({hi, fmt::format("x{} <= {:g}", d, hi)}); break;
        case Relation::kAtLeast: out.push_back({lo, fmt::format("x{} >= {:g}", d, lo)}); break;
        case Relation::kInside:
        case Relation::kOutside: {
          const char* word = literal.relation == Relation::kInside ? "inside" : "outside";
          out.push_back({lo, ""});
          out.push_back({hi, fmt::format("x{} {} [{:g}, {:g}]", d, word, lo, hi)});
          break;
        }
      }
    }
  }
  return out;
}

class Panel {
 public:
  Panel(int index, int steps, svg::Range y)
      : top_(kTop + index * (kPanelH + kGap)), steps_(std::max(1, steps)), y_(y) {}
  double x(double t) const { return kLeft + kPlotW * t / steps_; }
  double y(double v) const { return top_ + kPanelH * (y_.hi - v) / (y_.hi - y_.lo); }
  double top() const { return top_; }
  const svg::Range& range() const { return y_; }
  int steps() const { return steps_; }

 private:
  double top_;
  int steps_;
  svg::Range y_;
};

void draw_panel(std::string& out, const Panel& p, int d, const learn::PlannedRollout& r,
                const std::vector<Bound>& bounds) {
  out += fmt::format(R"(<g class="panel" id="x{}">)", d);
  out += "\n";
  svg::y_ticks(out, p.range(), 4, kLeft, kLeft + kPlotW, [&](double v) { return p.y(v); });
  const int every = std::max(1, p.steps() / 10);
  for (int t = 0; t <= p.steps(); t += every)
    out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" class="tick">{}</text>)", p.x(t),
                       p.top() + kPanelH + 14, t);
  out += fmt::format(
      R"svg(<text transform="translate(18,{:.1f}) rotate(-90)" text-anchor="middle" class="label">x{}</text>)svg",
      p.top() + kPanelH / 2, d);
  out += "\n";
  // The band: mean + 2 std forward, mean - 2 std backward.
  std::string band, mean;
  const Eigen::Index steps = r.mean.rows();
  for (Eigen::Index t = 0; t < steps; ++t) {
    const double sd = std::sqrt(std::max(0.0, r.variance(t, d)));
    band += fmt::format("{}{:.1f},{:.1f} ", t == 0 ? "M" : "L", p.x(t), p.y(r.mean(t, d) + 2 * sd));
    mean += fmt::format("{}{:.1f},{:.1f} ", t == 0 ? "M" : "L", p.x(t), p.y(r.mean(t, d)));
  }
  for (Eigen::Index t = steps - 1; t >= 0; --t)
    band += fmt::format("L{:.1f},{:.1f} ", p.x(t), p.y(r.mean(t, d) - 2 * std::sqrt(std::max(0.0, r.variance(t, d)))));
  out += fmt::format(R"(<path d="{}Z" fill="{}" fill-opacity="0.2" stroke="none"/>)", band, kPredicted);
  out += fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="2"/>)", mean, kPredicted);
  out += "\n";
  std::string executed;
  for (Eigen::Index t = 0; t < r.executed.rows(); ++t)
    executed += fmt::format("{}{:.1f},{:.1f} ", t == 0 ? "M" : "L", p.x(t), p.y(r.executed(t, d)));
  out += fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="1.5"/>)", executed, kExecuted);
  for (Eigen::Index t = 0; t < r.executed.rows(); ++t)
    out +=
        fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="2.5" fill="{}"/>)", p.x(t), p.y(r.executed(t, d)), kExecuted);
  out += "\n";
  for (const Bound& b : bounds) {
    out += fmt::format(
        R"(<line class="bound" x1="{0}" y1="{1:.1f}" x2="{2}" y2="{1:.1f}" stroke="{3}" stroke-width="1.5" )"
        R"(stroke-dasharray="6,4"/>)",
        kLeft, p.y(b.value), kLeft + kPlotW, kBound);
    if (!b.text.empty())
      out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" text-anchor="end" class="legend" fill="{}">{}</text>)",
                         kLeft + kPlotW - 4, p.y(b.value) - 4, kBound, svg::escape(b.text));
  }
  out += fmt::format(R"(<rect x="{}" y="{:.1f}" width="{}" height="{}" fill="none" stroke="#444"/>)", kLeft, p.top(),
                     kPlotW, kPanelH);
  out += "</g>\n";
}

void draw_legend(std::string& out, double y) {
  double x = kLeft;
  out += fmt::format(R"(<rect x="{0}" y="{1}" width="24" height="10" fill="{2}" fill-opacity="0.2"/>)"
                     R"(<line x1="{0}" y1="{3}" x2="{4}" y2="{3}" stroke="{2}" stroke-width="2"/>)"
                     R"(<text x="{5}" y="{6}" class="legend">predicted mean ± 2 std</text>)",
                     x, y - 5, kPredicted, y, x + 24, x + 30, y + 4);
  x += 200;
  out += fmt::format(
      R"(<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{3}" stroke-width="1.5"/>)"
      R"(<circle cx="{4}" cy="{1}" r="2.5" fill="{3}"/><text x="{5}" y="{6}" class="legend">executed episode</text>)",
      x, y, x + 24, kExecuted, x + 12, x + 30, y + 4);
  x += 165;
  out += fmt::format(
      R"(<line x1="{0}" y1="{1}" x2="{2}" y2="{1}" stroke="{3}" stroke-width="1.5" stroke-dasharray="6,4"/>)"
      R"(<text x="{4}" y="{5}" class="legend">bound of a safe-set literal</text>)",
      x, y, x + 24, kBound, x + 30, y + 4);
  out += "\n";
}

}  // namespace

std::string render_rollout_svg(const learn::PlannedRollout& r, const SafeSet& safe_set, const std::string& title) {
  const int D = static_cast<int>(r.mean.cols());
  const int steps = static_cast<int>(std::max(r.mean.rows(), r.executed.rows())) - 1;
  const double height = kTop + D * (kPanelH + kGap) + kLegendH;
  std::string out = svg::begin(kWidth, height, title, kLeft);
  for (int d = 0; d < D; ++d) {
    const std::vector<Bound> bounds = bounds_on(safe_set, d);
    svg::Range y;
    for (Eigen::Index t = 0; t < r.mean.rows(); ++t) {
      const double sd = std::sqrt(std::max(0.0, r.variance(t, d)));
      y.include(r.mean(t, d) - 2 * sd);
      y.include(r.mean(t, d) + 2 * sd);
    }
    for (Eigen::Index t = 0; t < r.executed.rows(); ++t) y.include(r.executed(t, d));
    for (const Bound& b : bounds) y.include(b.value);
    draw_panel(out, Panel(d, steps, y.nice(4)), d, r, bounds);
  }
  const double bottom = kTop + D * (kPanelH + kGap);
  out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" class="label">decision step t</text>)",
                     kLeft + kPlotW / 2, bottom - kGap + 30);
  out += "\n";
  draw_legend(out, bottom + kLegendH / 2);
  out += svg::kEnd;
  return out;
}

}  // namespace safepilco::cli
