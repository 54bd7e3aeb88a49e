// When to tell a user that a sparse model would make training much faster: a full GP's objective
// costs O(n^2) per evaluation (docs/BENCHMARKS.md, "Cost growth"), a FITC model with M inducing
// points O(M^2) whatever n.
#ifndef SAFEPILCO_CLI_INDUCING_POINTS_HINT_H_
#define SAFEPILCO_CLI_INDUCING_POINTS_HINT_H_

#include <optional>
#include <string>

namespace safepilco::cli {

// The M the hint proposes: about the cost of a full GP with 300 points, and below n, so it pays.
constexpr int kSuggestedInducingPoints = 200;

// A hint for the progress output, or nothing: only for a full GP (inducing_points 0) with
// clearly more points than the suggested M, once an objective evaluation has become slow
// (seconds_per_evaluation = the iteration's optimisation time over its evaluations; NaN or
// non-positive: nothing).
std::optional<std::string> inducing_points_hint(int data_points, int inducing_points, double seconds_per_evaluation);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_INDUCING_POINTS_HINT_H_
