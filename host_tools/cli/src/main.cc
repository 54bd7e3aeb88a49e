// safepilco: the command line of SafePILCO-C++ (README.md, "Command line").
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <string>
#include <exception>

#include "commands.h"
#include "openmp_wait_policy.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/envs/external_env.h"

namespace {

using safepilco::cli::ExitCode;

constexpr const char* kExitCodes =
    "Exit codes: 0 ok, 1 internal error, 2 usage, 3 input file missing or unreadable, 4 invalid or infeasible task,\n"
    "5 invalid blob, 6 task/blob/data mismatch, 7 output not writable, 8 export refused (risk not below epsilon),\n"
    "9 processor-in-the-loop or device upload failed, 10 device and host disagree, 11 training failed (sweep: a cell "
    "failed),\n"
    "12 external environment failed, 13 a required program is missing (GNU parallel), 130 interrupted.";

int code(ExitCode c) { return static_cast<int>(c); }

}  // namespace

int main(int argc, char** argv) {
  safepilco::cli::ensure_passive_openmp_wait(argv);
  // A file-size limit (ulimit -f) then fails the write with EFBIG, reported as exit 7, instead
  // of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"SafePILCO-C++: safe, data-efficient policy search for Cortex-M controllers", "safepilco"};
  app.set_version_flag("--version", "safepilco " SAFEPILCO_VERSION);
  app.require_subcommand(1);
  app.footer(kExitCodes);
  safepilco::cli::add_train_command(app);
  safepilco::cli::add_eval_command(app);
  safepilco::cli::add_export_command(app);
  safepilco::cli::add_inspect_command(app);
  safepilco::cli::add_tasks_command(app);
  safepilco::cli::add_pil_command(app);
  safepilco::cli::add_upload_command(app);
  safepilco::cli::add_sweep_command(app);
  safepilco::cli::add_report_command(app);
  const auto named = [&](CLI::App* command) { return command->check_name(argv[1]); };
  if (argc > 1 && argv[1][0] != '-' && app.get_subcommands(named).empty()) {
    std::string commands;
    for (const CLI::App* command : app.get_subcommands([](CLI::App*) { return true; })) {
      commands += (commands.empty() ? "" : ", ") + command->get_name();
    }
    std::fprintf(stderr, "safepilco: error: unknown command '%s' (%s; see --help)\n", argv[1], commands.c_str());
    return code(ExitCode::kUsage);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return code(ExitCode::kUsage);
  } catch (const safepilco::cli::CliError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "safepilco: error: %s\n", e.what());
    return code(e.code());
  } catch (const safepilco::envs::ExternalEnvError& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "safepilco: error: environment failed: %s\n", e.what());
    return code(ExitCode::kEnvironment);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "safepilco: internal error: %s\n", e.what());
    return code(ExitCode::kInternal);
  }
  // Output to a full disk or a closed pipe is an output failure too, not a silent success.
  if (std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    std::fprintf(stderr, "safepilco: error: standard output: write failed\n");
    return code(ExitCode::kOutput);
  }
  return code(ExitCode::kOk);
}
