#include "safepilco/cli/inducing_points_hint.h"

#include <fmt/format.h>

namespace safepilco::cli {

namespace {
constexpr double kSlowEvaluationSeconds = 0.5;  // several minutes per iteration at ~300 evaluations
}  // namespace

std::optional<std::string> inducing_points_hint(int data_points, int inducing_points, double seconds_per_evaluation) {
  if (inducing_points != 0 || data_points < 2 * kSuggestedInducingPoints) return std::nullopt;
  if (!(seconds_per_evaluation >= kSlowEvaluationSeconds)) return std::nullopt;  // also NaN
  return fmt::format(
      "hint: the model has {} data points and one objective evaluation took {:.2g} s; a full GP costs n^2 per "
      "evaluation, a sparse one M^2: `[model] inducing_points = {}` in the task file (or --set "
      "model.inducing_points={}) makes each step about n-independent",
      data_points, seconds_per_evaluation, kSuggestedInducingPoints, kSuggestedInducingPoints);
}

}  // namespace safepilco::cli
