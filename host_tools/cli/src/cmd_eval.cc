// safepilco eval BLOB --task T: the blob through the device runtime on the task's simulator.
#include <cstdio>
#include <map>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "eval_output.h"
#include "safepilco/cli/blob_file.h"
#include "safepilco/cli/evaluation.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/task_file.h"

namespace safepilco::cli {

void add_eval_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "eval", "Run a blob through the device runtime (float32, safety gate) on the task's simulator");
  struct Args {
    std::string blob, task;
    EvalOverrides overrides;
    bool json = false;
    EvalGate gate = EvalGate::kPlain;
    std::vector<double> fallback;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("BLOB", args->blob, "The blob file")->required();
  cmd->add_option("--task", args->task, "Task file or built-in name (default: the built-in task named in the blob)");
  add_eval_overrides(*cmd, args->overrides);
  const std::map<std::string, EvalGate> gates = {{"plain", EvalGate::kPlain},
                                                 {"predictive", EvalGate::kPredictive},
                                                 {"predictive-shrink", EvalGate::kPredictiveShrink}};
  cmd->add_option("--gate", args->gate,
                  "plain: the state gate; predictive: also refuse actions whose predicted next state leaves the safe "
                  "set with probability above epsilon (fallback); predictive-shrink: shrink them toward the fallback "
                  "first (needs a blob with a gate model)")
      ->transform(CLI::CheckedTransformer(gates, CLI::ignore_case))
      ->default_str("plain");
  cmd->add_option("--fallback-action", args->fallback,
                  "The fallback's constant action, one value per action (default 0), inside the plant's bounds")
      ->delimiter(',');
  cmd->add_flag("--json", args->json, "Print the report as JSON");
  cmd->callback([args] {
    const BlobFile blob = read_blob_file(args->blob);
    const TaskFile task = load_task_for_blob(blob, args->task);
    const auto plant = make_plant(task);
    EvalOptions options = apply_overrides(default_eval_options(task), args->overrides);
    options.gate = args->gate;
    options.fallback_action = args->fallback;
    const EvalReport report = evaluate_blob(blob, task, *plant, options);
    const std::string text =
        args->json ? eval_report_json(report, task, options).dump(2) + "\n" : format_eval_report(report, task, options);
    std::fwrite(text.data(), 1, text.size(), stdout);
  });
}

}  // namespace safepilco::cli
