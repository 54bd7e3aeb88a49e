// safepilco report RUN_DIR...: the runs grouped by task, as report.md, report.json and one SVG per
// task (safepilco/cli/report.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>

#include "commands.h"
#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/report.h"

namespace safepilco::cli {
namespace {

struct ReportArgs {
  std::vector<std::string> runs;
  std::string out = "report";
};

void run(const ReportArgs& args) {
  std::vector<ReportRun> runs;
  std::vector<std::filesystem::path> seen;
  for (const std::string& directory : args.runs) {
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(directory);
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) continue;  // the same run given twice
    seen.push_back(canonical);
    runs.push_back(read_report_run(directory));
  }
  const std::vector<TaskReport> report = build_report(runs);
  ensure_writable_directory(args.out);
  const std::filesystem::path out(args.out);
  for (const TaskReport& task : report) {
    write_file_atomically((out / report_svg_name(task)).string(), render_learning_curve_svg(report_curve(task)));
  }
  write_file_atomically((out / "report.json").string(), report_json(report).dump(2) + "\n");
  write_file_atomically((out / "report.md").string(), report_markdown(report));
  std::printf("%s\n", fmt::format("{}: report.md, report.json and {} SVG file{} for {} run{}", args.out, report.size(),
                                  report.size() == 1 ? "" : "s", runs.size(), runs.size() == 1 ? "" : "s")
                          .c_str());
}

}  // namespace

void add_report_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Aggregate run directories by task: learning curves over seeds, Table-2 metrics, wall times (md, json, svg)");
  auto args = std::make_shared<ReportArgs>();
  cmd->add_option("RUN_DIR", args->runs, "Run directories (e.g. runs/sweep/*/)")->required();
  cmd->add_option("-o,--out", args->out, "Output directory (default report)");
  cmd->callback([args] { run(*args); });
}

}  // namespace safepilco::cli
