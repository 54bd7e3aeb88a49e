// JSON forms of the learning loop's records (nlohmann::json): the per-iteration log the CLI
// writes, and the checkpoint that --resume reads back. Doubles round-trip exactly.
#ifndef SAFEPILCO_LEARN_JSON_H_
#define SAFEPILCO_LEARN_JSON_H_

#include <nlohmann/json.hpp>

#include "safepilco/learn/trainer.h"

namespace safepilco::learn {

nlohmann::json to_json(const ModelFitLog& log);
nlohmann::json to_json(const PolicyOptimisationLog& log);
nlohmann::json to_json(const EpisodeLog& log);
nlohmann::json to_json(const IterationLog& log);
nlohmann::json log_to_json(const std::vector<IterationLog>& log);
nlohmann::json to_json(const PlannedRollout& rollout);

// Checkpoint. from_json throws std::invalid_argument naming the missing or malformed key.
nlohmann::json to_json(const TrainingState& state);
TrainingState training_state_from_json(const nlohmann::json& j);

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_JSON_H_
