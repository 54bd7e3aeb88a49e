// The trainer's offline entry point (trainer.cc), for train_from_data.cc: the same model fit,
// policy optimisation and safety check as an iteration of the loop, on logged data.
#ifndef SAFEPILCO_LEARN_OFFLINE_TRAINING_H_
#define SAFEPILCO_LEARN_OFFLINE_TRAINING_H_

#include "safepilco/envs/dataset.h"
#include "safepilco/learn/task.h"
#include "safepilco/learn/trainer.h"

namespace safepilco::learn::detail {

// `raw` is non-empty and has the task's dimensions; max_attempts >= 1.
RunResult train_offline(const TaskConfig& task, const envs::TransitionDataset& raw, const RunOptions& options,
                        int max_attempts);

}  // namespace safepilco::learn::detail

#endif  // SAFEPILCO_LEARN_OFFLINE_TRAINING_H_
