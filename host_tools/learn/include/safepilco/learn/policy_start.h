// Where a policy search starts with policy_optimiser.start = "best" (task.h PolicyStart): the
// last policy, or the policy that ran on the system whose J under the current model is highest.
// A model refitted on more data can make the last policy's neighbourhood worse than an earlier
// policy's; the reference always starts from the last one.
#ifndef SAFEPILCO_LEARN_POLICY_START_H_
#define SAFEPILCO_LEARN_POLICY_START_H_

#include <vector>

namespace safepilco::learn {

// The index into `executed` (J of each policy that ran, in order) of the start, or -1 for the
// last policy (J `last`): an executed policy must beat it strictly, the first of equal ones
// wins, and a J that is not a number never does (a policy the model cannot predict), while any
// number beats a NaN `last`.
int best_start(double last, const std::vector<double>& executed);

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_POLICY_START_H_
