// Umbrella header of the trainer's numerical core.
#ifndef SAFEPILCO_CORE_CORE_H_
#define SAFEPILCO_CORE_CORE_H_

#include "safepilco/core/policy_block.h"
#include "safepilco/core/gp_factorisation.h"
#include "safepilco/core/gp_posterior.h"
#include "safepilco/core/jacobian.h"
#include "safepilco/core/linear_policy_block.h"
#include "safepilco/core/moment_matching.h"
#include "safepilco/core/objective.h"
#include "safepilco/core/propagation.h"
#include "safepilco/core/rbf_policy_block.h"
#include "safepilco/core/rollout.h"
#include "safepilco/core/squashed_policy_block.h"
#include "safepilco/core/state_cost.h"
#include "safepilco/core/trig_moments.h"

#endif  // SAFEPILCO_CORE_CORE_H_
