// Shared by `eval` and `pil`: the episode/step overrides and the printed evaluation report.
#ifndef SAFEPILCO_CLI_EVAL_OUTPUT_H_
#define SAFEPILCO_CLI_EVAL_OUTPUT_H_

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>
#include <string>

#include "safepilco/cli/evaluation.h"

namespace safepilco::cli {

struct EvalOverrides {
  std::optional<int> episodes;
  std::optional<int> steps;
  std::uint64_t seed = 0;
  EvalGate gate = EvalGate::kPlain;
  std::vector<double> fallback_action;
};

void add_eval_overrides(CLI::App& cmd, EvalOverrides& overrides);
EvalOptions apply_overrides(EvalOptions options, const EvalOverrides& overrides);

nlohmann::json eval_report_json(const EvalReport& report, const TaskFile& task, const EvalOptions& options);
std::string format_eval_report(const EvalReport& report, const TaskFile& task, const EvalOptions& options);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_EVAL_OUTPUT_H_
