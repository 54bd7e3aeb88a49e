// The learning-curve plot of a run (learning-curve.svg): return per iteration against the
// random-policy band, with blocked iterations and constraint violations marked. Plain SVG 1.1,
// no scripts or external resources, so any browser or rsvg-convert renders it.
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
  bool blocked = false;
  int violations = 0;  // violating episodes in this iteration
};

struct LearningCurve {
  std::string title;
  std::vector<CurvePoint> points;
  std::optional<double> random_mean;  // random-policy return band: mean +- std
  double random_std = 0.0;
};

std::string render_learning_curve_svg(const LearningCurve& curve);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_LEARNING_CURVE_H_
