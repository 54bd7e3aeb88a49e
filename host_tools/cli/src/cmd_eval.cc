// safepilco eval BLOB --task T: the blob through the device runtime on the task's simulator.
#include <cstdio>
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
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("BLOB", args->blob, "The blob file")->required();
  cmd->add_option("--task", args->task, "Task file or built-in name (default: the built-in task named in the blob)");
  add_eval_overrides(*cmd, args->overrides);
  cmd->add_flag("--json", args->json, "Print the report as JSON");
  cmd->callback([args] {
    const BlobFile blob = read_blob_file(args->blob);
    const TaskFile task = load_task_for_blob(blob, args->task);
    const auto plant = make_plant(task);
    const EvalOptions options = apply_overrides(default_eval_options(task), args->overrides);
    const EvalReport report = evaluate_blob(blob, task, *plant, options);
    const std::string text =
        args->json ? eval_report_json(report, task, options).dump(2) + "\n" : format_eval_report(report, task, options);
    std::fwrite(text.data(), 1, text.size(), stdout);
  });
}

}  // namespace safepilco::cli
