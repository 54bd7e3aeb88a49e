// The learning-curve plot of a run (learning-curve.svg) and of a task over seeds (safepilco
// report): return per iteration against random-policy bands, with blocked iterations and
// constraint violations marked. Plain SVG 1.1, no scripts or external resources, so any browser
// or rsvg-convert renders it.
#ifndef SAFEPILCO_CLI_LEARNING_CURVE_H_
#define SAFEPILCO_CLI_LEARNING_CURVE_H_

#include <optional>
#include <string>
#include <vector>

namespace safepilco::cli {

struct CurvePoint {
  int iteration = 0;
  // Mean and std of the evaluation returns after this iteration; unset when the iteration was
  // blocked by the safety check and no policy ran.
  std::optional<double> mean_return;
  double std_return = 0.0;
  int blocked = 0;     // blocked episodes in this iteration (one run: 0 or 1; a report: over its runs)
  int violations = 0;  // violating episodes in this iteration
};

// A return band drawn across the plot: mean +- std of a reference policy (the random policy).
struct ReturnBand {
  std::string label;
  double mean = 0.0;
  double std = 0.0;
};

struct LearningCurve {
  std::string title;
  std::string points_label = "evaluation return (mean ± 1 std)";
  std::vector<CurvePoint> points;  // the main series, with the blocked and violation marks
  // A second series without marks (the swimmer's best return so far); empty: not drawn.
  std::string best_so_far_label;
  std::vector<CurvePoint> best_so_far;
  std::vector<ReturnBand> bands;  // at most two: the first grey, the second red
};

std::string render_learning_curve_svg(const LearningCurve& curve);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_LEARNING_CURVE_H_
