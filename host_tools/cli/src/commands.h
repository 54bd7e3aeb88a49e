// The subcommands; each registers its options and a callback that throws CliError on failure.
#ifndef SAFEPILCO_CLI_COMMANDS_H_
#define SAFEPILCO_CLI_COMMANDS_H_

#include <CLI/CLI.hpp>

namespace safepilco::cli {

void add_tasks_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_pil_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_report_command(CLI::App& app);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_COMMANDS_H_
