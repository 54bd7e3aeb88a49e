// Certified export: a trained policy plus its task's safe set and the training metadata, encoded
// by the runtime's own encoder (lib/, which validates the result with the device loader). A policy
// whose predicted risk is not below the task's epsilon (learn::certified, the trainer's rule) is refused unless the
// export is forced; the risk, epsilon and the override travel in the blob's metadata.
#ifndef SAFEPILCO_CLI_EXPORTER_H_
#define SAFEPILCO_CLI_EXPORTER_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "safepilco/cli/gate_model.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/learn/controllers.h"

namespace safepilco::cli {

struct ExportRequest {
  const learn::ExportedPolicy* policy = nullptr;
  const TaskFile* task = nullptr;
  std::uint64_t seed = 0;
  double predicted_risk = 0.0;
  bool force = false;                        // export even when predicted_risk > epsilon (recorded in the blob)
  const CompactModel* gate_model = nullptr;  // the predictive gate's model: a v2 blob (none: v1)
};

// Throws CliError(kRiskAboveEpsilon) for an uncertified policy without force, CliError(kInternal)
// when the encoder refuses the content (naming the loader's reason).
std::vector<std::uint8_t> build_blob(const ExportRequest& request);

// policy.json in a run directory: the float32 device-form parameters, exactly (float -> double
// -> float round-trips).
nlohmann::json exported_policy_json(const learn::ExportedPolicy& policy);
// Throws CliError(kInputFile) naming `source` and the bad field.
learn::ExportedPolicy exported_policy_from_json(const nlohmann::json& json, const std::string& source);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_EXPORTER_H_
