#include "safepilco/cli/exporter.h"

#include <fmt/format.h>

#include "safepilco/blob_encoder.h"
#include "safepilco/cli/blob_file.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/learn/safety_schedule.h"

#ifndef SAFEPILCO_VERSION
#error "SAFEPILCO_VERSION must be defined by the build"
#endif

namespace safepilco::cli {
namespace {

struct PolicyArrays {
  const char* name;
  std::vector<float> learn::ExportedPolicy::*member;
};

constexpr PolicyArrays kArrays[] = {
    {"input_mean", &learn::ExportedPolicy::input_mean},
    {"input_scale", &learn::ExportedPolicy::input_scale},
    {"amplitude", &learn::ExportedPolicy::amplitude},
    {"linear_weights", &learn::ExportedPolicy::linear_weights},
    {"linear_bias", &learn::ExportedPolicy::linear_bias},
    {"rbf_centres", &learn::ExportedPolicy::rbf_centres},
    {"rbf_lengthscales", &learn::ExportedPolicy::rbf_lengthscales},
    {"rbf_weights", &learn::ExportedPolicy::rbf_weights},
};

// Expected length of each array for the policy's kind and dims (0: unused by the kind).
std::size_t expected_size(const learn::ExportedPolicy& p, const std::string& name) {
  const auto D = static_cast<std::size_t>(p.state_dim), U = static_cast<std::size_t>(p.action_dim),
             N = static_cast<std::size_t>(p.basis_count);
  const bool rbf = p.kind == blob::PolicyKind::kRbf;
  if (name == "input_mean" || name == "input_scale") return D;
  if (name == "amplitude") return U;
  if (name == "linear_weights") return rbf ? 0 : U * D;
  if (name == "linear_bias") return rbf ? 0 : U;
  if (name == "rbf_centres") return rbf ? N * D : 0;
  if (name == "rbf_lengthscales") return rbf ? U * D : 0;
  return rbf ? U * N : 0;  // rbf_weights
}

}  // namespace

std::vector<std::uint8_t> build_blob(const ExportRequest& request) {
  const TaskFile& task = *request.task;
  const double epsilon = task.config.epsilon;
  // The trainer's rule (learn::certified): a risk at epsilon is not certified.
  const bool certified = learn::certified(request.predicted_risk, epsilon);
  if (!certified && !request.force) {
    throw CliError(ExitCode::kRiskAboveEpsilon,
                   fmt::format("refusing to export: predicted risk {:.4g} is not below the task's epsilon {:.4g} "
                               "(use --force to export anyway; the blob will record the override)",
                               request.predicted_risk, epsilon));
  }
  BlobContents contents;
  contents.policy = request.policy->description();
  contents.gate.fallback_kind = blob::FallbackKind::kFirmware;
  contents.gate.safe_set = task.config.constraints;
  contents.metadata.task_name = task.config.name.c_str();
  contents.metadata.trainer_version = SAFEPILCO_VERSION;
  contents.metadata.seed = request.seed;
  contents.metadata.predicted_risk = static_cast<float>(request.predicted_risk);
  contents.metadata.risk_threshold = static_cast<float>(epsilon);
  // The flag records the decision taken on the double values; the float32 copies may round
  // across each other, so nothing downstream re-derives it from them.
  contents.metadata.export_forced = !certified;
  if (request.gate_model != nullptr) contents.model = request.gate_model->description();

  std::vector<std::uint8_t> bytes(encoded_blob_size(contents));
  if (bytes.empty()) throw CliError(ExitCode::kInternal, "the policy's dimensions are invalid for the blob format");
  const EncodeResult result = encode_blob(contents, bytes.data(), bytes.size());
  if (!result.ok()) {
    std::string why = to_string(result.error);
    if (result.error == EncodeError::kInvalidContents) why += ": " + describe_load_error(result.validation);
    throw CliError(ExitCode::kInternal, "the runtime encoder refused the policy: " + why);
  }
  bytes.resize(result.size);
  return bytes;
}

nlohmann::json exported_policy_json(const learn::ExportedPolicy& policy) {
  nlohmann::json json = {{"kind", policy.kind == blob::PolicyKind::kRbf ? "rbf" : "linear"},
                         {"state_dim", policy.state_dim},
                         {"action_dim", policy.action_dim},
                         {"basis_count", policy.basis_count}};
  for (const PolicyArrays& array : kArrays) json[array.name] = policy.*array.member;
  return json;
}

learn::ExportedPolicy exported_policy_from_json(const nlohmann::json& json, const std::string& source) {
  learn::ExportedPolicy policy;
  try {
    const std::string kind = json.at("kind").get<std::string>();
    if (kind != "rbf" && kind != "linear")
      throw CliError(ExitCode::kInputFile, source + ": kind: unknown '" + kind + "'");
    policy.kind = kind == "rbf" ? blob::PolicyKind::kRbf : blob::PolicyKind::kLinear;
    policy.state_dim = json.at("state_dim").get<int>();
    policy.action_dim = json.at("action_dim").get<int>();
    policy.basis_count = json.at("basis_count").get<int>();
    if (policy.state_dim < 1 || policy.state_dim > 255 || policy.action_dim < 1 || policy.action_dim > 255 ||
        policy.basis_count < 0 || policy.basis_count > 65535) {
      throw CliError(ExitCode::kInputFile, source + ": dimensions out of range");
    }
    for (const PolicyArrays& array : kArrays) {
      policy.*array.member = json.at(array.name).get<std::vector<float>>();
      if ((policy.*array.member).size() != expected_size(policy, array.name)) {
        throw CliError(ExitCode::kInputFile,
                       fmt::format("{}: {}: expected {} values, got {}", source, array.name,
                                   expected_size(policy, array.name), (policy.*array.member).size()));
      }
    }
  } catch (const nlohmann::json::exception& error) {
    throw CliError(ExitCode::kInputFile, source + ": not a policy description: " + error.what());
  }
  return policy;
}

}  // namespace safepilco::cli
