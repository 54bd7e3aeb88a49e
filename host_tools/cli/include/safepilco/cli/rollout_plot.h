// The planned rollout against the executed one (rollout.svg): for the last executed policy, one
// panel per state dimension with the model's predicted mean +- 2 std over the horizon, the
// states the episode visited, and the bounds of the safe set's literals on that dimension.
// Raw plant coordinates. The plot PILCO users judge the model by.
#ifndef SAFEPILCO_CLI_ROLLOUT_PLOT_H_
#define SAFEPILCO_CLI_ROLLOUT_PLOT_H_

#include <string>

#include "safepilco/learn/trainer.h"
#include "safepilco/safe_set.h"

namespace safepilco::cli {

std::string render_rollout_svg(const learn::PlannedRollout& rollout, const SafeSet& safe_set, const std::string& title);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_ROLLOUT_PLOT_H_
