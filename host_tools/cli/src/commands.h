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
void add_upload_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_report_command(CLI::App& app);

// --seed: an integer in 0 .. 2^64-1 written as one (without it CLI11 wraps -1 to 2^64-1).
inline CLI::Validator seed_validator() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        const std::size_t first = text.find_first_not_of('0');
        const std::string digits = first == std::string::npos ? "0" : text.substr(first);
        const bool integer = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        const std::string max = "18446744073709551615";
        if (integer && (digits.size() < max.size() || (digits.size() == max.size() && digits <= max))) return "";
        return "expected an integer in 0 .. " + max + ", got '" + text + "'";
      },
      "UINT64");
}

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_COMMANDS_H_
