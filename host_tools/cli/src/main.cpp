// safepilco: the command line of SafePILCO-C++ (README.md, "Command line").
#include <CLI/CLI.hpp>
#include <cstdio>

#include "safepilco/cli/builtin_tasks.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/task_file.h"

using safepilco::cli::CliError;
using safepilco::cli::ExitCode;

int main(int argc, char** argv) {
  CLI::App app{"SafePILCO-C++: safe, data-efficient policy search for Cortex-M controllers"};
  app.require_subcommand(1);
  CLI::App* tasks = app.add_subcommand("tasks", "List the built-in tasks");
  tasks->callback([] {
    for (const auto& task : safepilco::cli::builtin_tasks()) {
      const auto file = safepilco::cli::parse_task_file(task.toml, "built-in:" + std::string(task.name));
      std::printf("%-18s %s\n", std::string(task.name).c_str(), file.description.c_str());
    }
  });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const CliError& e) {
    std::fprintf(stderr, "safepilco: error: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  return 0;
}
