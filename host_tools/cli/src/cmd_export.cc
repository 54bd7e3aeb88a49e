// safepilco export RUN_DIR: the run's final policy as a certified blob (and a C array).
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <optional>
#include <fmt/format.h>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "commands.h"
#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/c_array.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/exporter.h"
#include "safepilco/cli/run_directory.h"
#include "safepilco/config.h"
#include "safepilco/learn/json.h"
#include "safepilco/learn/safety_schedule.h"

namespace safepilco::cli {
namespace {

struct ExportArgs {
  std::string run_dir;
  std::string out;
  bool c_array = false;
  std::string symbol = "safepilco_blob";
  bool force = false;
  std::string gate_model_points;  // --gate-model-points as given; "auto": given without a value
};

// --gate-model-points read once: M (0 when not given: no model section, a v1 blob), or nullopt
// for "as many points as the runtime holds and the run has transitions" (the option without a
// value). M is range-checked by build_gate_model.
std::optional<int> requested_gate_points(const std::string& text) {
  if (text.empty()) return 0;
  if (text == "auto") return std::nullopt;
  int points = 0;
  const char* end = text.data() + text.size();
  const auto [at, error] = std::from_chars(text.data(), end, points);
  if (error != std::errc() || at != end) {
    throw CliError(ExitCode::kUsage,
                   fmt::format("--gate-model-points {}: not a number of inducing points (give M, or no value for "
                               "as many as the runtime holds)",
                               text));
  }
  return points;
}

// Every file an export writes: the blob, with --c-array <stem>.h and <stem>.c, with a gate model
// <stem>.gate-model.json (its prediction error against the full GP).
struct Outputs {
  std::string blob, header, source, model_report;
};

// Checked before anything is written: the symbol, that no output overwrites another, that each
// can be written.
Outputs plan_outputs(const ExportArgs& args, bool with_gate_model) {
  check_c_symbol(args.symbol);
  Outputs outputs;
  outputs.blob = args.out.empty() ? run_path(args.run_dir, run_file::kBlob) : args.out;
  std::filesystem::path stem(outputs.blob);
  stem.replace_extension();
  // Every extra output with the option that asks for it (for the message).
  std::vector<std::pair<std::string, const char*>> extras;
  if (args.c_array) {
    outputs.header = stem.string() + ".h";
    outputs.source = stem.string() + ".c";
    extras.emplace_back(outputs.header, "--c-array");
    extras.emplace_back(outputs.source, "--c-array");
  }
  if (with_gate_model) {
    outputs.model_report = stem.string() + ".gate-model.json";
    extras.emplace_back(outputs.model_report, "--gate-model-points");
  }
  const auto same = [](const std::string& a, const std::string& b) {
    std::error_code error;
    return std::filesystem::weakly_canonical(a, error) == std::filesystem::weakly_canonical(b, error);
  };
  std::vector<std::string> files = {outputs.blob};
  for (const auto& [file, option] : extras) {
    if (same(outputs.blob, file)) {
      throw CliError(ExitCode::kUsage, "-o " + outputs.blob + ": " + option + " would write " + file +
                                           " over the blob; give the blob another extension (e.g. .blob)");
    }
    files.push_back(file);
  }
  for (const std::string& file : files) check_output_file(file);
  return outputs;
}

void write_c_array(const std::vector<std::uint8_t>& bytes, const Outputs& outputs, const ExportArgs& args,
                   const std::string& comment) {
  const CArraySource files =
      render_c_array(bytes, args.symbol, std::filesystem::path(outputs.header).filename().string(), comment);
  write_file_atomically(outputs.header, files.header);
  write_file_atomically(outputs.source, files.source);
  std::printf("wrote %s and %s (symbols %s, %s_size)\n", outputs.header.c_str(), outputs.source.c_str(),
              args.symbol.c_str(), args.symbol.c_str());
}

void run(const ExportArgs& args) {
  const TaskFile task = load_run_task(args.run_dir);
  const RunDirectoryLock lock(args.run_dir);
  const std::optional<int> gate_points = requested_gate_points(args.gate_model_points);
  const bool with_gate_model = gate_points != 0;  // nullopt (as many as fit) or M != 0
  const Outputs outputs = plan_outputs(args, with_gate_model);
  const nlohmann::json policy_file = load_run_json(args.run_dir, run_file::kPolicy);
  const nlohmann::json run = load_run_json(args.run_dir, run_file::kRun);
  const std::string policy_source = run_path(args.run_dir, run_file::kPolicy);
  const learn::ExportedPolicy policy =
      exported_policy_from_json(policy_file.value("policy", nlohmann::json()), policy_source);
  if (policy.state_dim != task.state_dim || policy.action_dim != task.action_dim) {
    throw CliError(ExitCode::kMismatch,
                   fmt::format("{}: policy has D={}, U={} but the run's task has D={}, U={}", policy_source,
                               policy.state_dim, policy.action_dim, task.state_dim, task.action_dim));
  }
  ExportRequest request;
  request.policy = &policy;
  request.task = &task;
  request.seed = seed_field(run, "seed", run_path(args.run_dir, run_file::kRun));
  request.predicted_risk = number_field(policy_file, "predicted_risk", policy_source, 0.0, 1.0);
  request.force = args.force;
  ExportedGateModel gate_model;
  if (with_gate_model) {
    const learn::TrainingState state =
        learn::training_state_from_json(load_run_json(args.run_dir, run_file::kCheckpoint));
    const Eigen::Index fitting = std::min(static_cast<Eigen::Index>(kMaxGatePoints), state.data.size());
    gate_model = build_gate_model(state, gate_points.value_or(static_cast<int>(fitting)), request.seed);
    request.gate_model = &gate_model.model;
  }
  const std::vector<std::uint8_t> bytes = build_blob(request);
  write_file_atomically(outputs.blob, std::string(bytes.begin(), bytes.end()));
  const bool certified = learn::certified(request.predicted_risk, task.config.epsilon);
  const std::string verdict =
      fmt::format("{}: predicted risk {:.4g}, epsilon {:.3g}", certified ? "certified" : "NOT certified, forced",
                  request.predicted_risk, task.config.epsilon);
  std::printf("wrote %s (%zu bytes; task %s; %s)\n", outputs.blob.c_str(), bytes.size(), task.config.name.c_str(),
              verdict.c_str());
  if (with_gate_model) {
    const GateModelReport& r = gate_model.report;
    std::printf("gate model: %d inducing points (%s) on %d transitions; against the full GP, per state dimension:\n",
                r.points, r.reused ? "the training model's" : "fitted for the export", r.data_points);
    for (std::size_t a = 0; a < r.mean_rmse.size(); ++a) {
      std::printf("  x%zu: mean RMS error %.4g (max %.4g), std RMS error %.4g; data std of the change %.4g\n", a,
                  r.mean_rmse[a], r.mean_max_error[a], r.std_rmse[a], r.target_std[a]);
    }
    nlohmann::json report = r.json();
    report["blob"] = outputs.blob;
    write_file_atomically(outputs.model_report, report.dump(2) + "\n");
    std::printf("wrote %s\n", outputs.model_report.c_str());
  }
  if (args.c_array)
    write_c_array(bytes, outputs, args, fmt::format("Task {}, seed {}; {}.", task.config.name, request.seed, verdict));
}

}  // namespace

void add_export_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("export", "Write a run's final policy as a certified blob for the device runtime");
  auto args = std::make_shared<ExportArgs>();
  cmd->add_option("RUN_DIR", args->run_dir, "Run directory written by `safepilco train`")->required();
  cmd->add_option("-o,--out", args->out, "Blob file to write (default RUN_DIR/policy.blob)");
  cmd->add_flag("--c-array", args->c_array, "Also write <out>.h and <out>.c holding the blob as a const byte array");
  cmd->add_option("--symbol", args->symbol, "C symbol of the array")->capture_default_str();
  cmd->add_flag("--force", args->force,
                "Export even when the predicted risk is not below epsilon (recorded in the blob)");
  cmd->add_option("--gate-model-points", args->gate_model_points,
                  fmt::format("Add the predictive gate's dynamics model with M inducing points (a v2 blob); without a "
                              "value M = min({}, the run's transitions), {} being the runtime's "
                              "SAFEPILCO_MAX_GATE_POINTS; 0: none",
                              kMaxGatePoints, kMaxGatePoints))
      ->expected(0, 1)
      ->default_str("auto");
  cmd->callback([args] { run(*args); });
}

}  // namespace safepilco::cli
