// End-to-end: `safepilco sweep` through GNU parallel and as a Slurm array script, and `safepilco
// report` on swept runs and on crafted run.json fixtures (tests/cli/data/report) whose metrics are
// known exactly. Exit codes and messages are the contract (README.md, "Command line").
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_process.h"

namespace safepilco::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CliResult;
using testing::contains;
using testing::run_cli;
using testing::slurp;
using testing::write;

const std::string kData = SAFEPILCO_CLI_TEST_DATA;
const std::string kTinySweep = kData + "/tiny-sweep.toml";
const std::string kFixtures = kData + "/report";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

json run_json(const fs::path& directory) { return json::parse(slurp(directory / "run.json")); }

// The record directories ROOT/sweeps/<time>-<pid>/ that the sweeps on `root` wrote, in name order.
std::vector<fs::path> records_of(const fs::path& root) {
  std::vector<fs::path> records;
  if (!fs::is_directory(root / "sweeps")) return records;
  for (const auto& entry : fs::directory_iterator(root / "sweeps")) records.push_back(entry.path());
  std::sort(records.begin(), records.end());
  return records;
}

// Mean and population std, as the report computes them.
std::pair<double, double> mean_std(const std::vector<double>& values) {
  double mean = 0.0, squares = 0.0;
  for (const double v : values) mean += v / static_cast<double>(values.size());
  for (const double v : values) squares += (v - mean) * (v - mean);
  return {mean, std::sqrt(squares / static_cast<double>(values.size()))};
}

class SweepReport : public testing::WorkDirectoryTest<SweepReport> {
 public:
  static constexpr const char* kWorkName = "sweep-e2e";

 protected:
  // One sweep of two cells through GNU parallel, shared by the tests that read it.
  static void SetUpTestSuite() {
    WorkDirectoryTest::SetUpTestSuite();
    first_ =
        cli({"sweep", kTinySweep, "--seeds", "0-1", "--root", "swept", "--jobs", "2", "--set", "evaluation.runs=2"});
  }

  static inline CliResult first_;
};

TEST_F(SweepReport, SweepRunsEveryCellThroughParallelThenSkipsThem) {
  ASSERT_EQ(first_.exit_code, 0) << first_.out << first_.err;
  EXPECT_TRUE(contains(first_.err, "2 cells")) << first_.err;
  for (const char* cell : {"swept/tiny-sweep-seed0", "swept/tiny-sweep-seed1"}) {
    EXPECT_EQ(run_json(path(cell))["status"], "complete") << cell;
  }
  EXPECT_EQ(run_json(path("swept/tiny-sweep-seed1"))["seed"], 1);
  // The override reached every train, and each run's task.toml records it.
  EXPECT_EQ(run_json(path("swept/tiny-sweep-seed1"))["config"]["eval_runs"], 2);
  EXPECT_TRUE(contains(slurp(path("swept/tiny-sweep-seed0/task.toml")), "--set evaluation.runs=2"));
  const std::vector<fs::path> records = records_of(path("swept"));
  ASSERT_EQ(records.size(), 1u);
  EXPECT_TRUE(contains(first_.err, (records[0] / "parallel.joblog").string())) << first_.err;
  const std::vector<std::string> joblog = lines_of(slurp(records[0] / "parallel.joblog"));
  ASSERT_EQ(joblog.size(), 3u) << slurp(records[0] / "parallel.joblog");  // header and one line per cell
  EXPECT_EQ(lines_of(slurp(records[0] / "commands.txt")).size(), 2u);

  const std::string before = slurp(path("swept/tiny-sweep-seed0/run.json"));
  const CliResult again = cli({"sweep", kTinySweep, "--seeds", "0,1", "--root", "swept", "--jobs", "2"});
  EXPECT_EXIT_CODE(again, 0);
  EXPECT_TRUE(contains(again.err, "2 complete (skipped), 0 to resume, 0 new")) << again.err;
  EXPECT_EQ(slurp(path("swept/tiny-sweep-seed0/run.json")), before);
}

TEST_F(SweepReport, InterruptedCellIsResumedAndAFailedCellIsListed) {
  ASSERT_EQ(first_.exit_code, 0) << first_.err;
  fs::create_directories(path("resume"));
  fs::copy(path("swept/tiny-sweep-seed0"), path("resume/tiny-sweep-seed0"));
  json run = run_json(path("resume/tiny-sweep-seed0"));
  run["status"] = "interrupted";
  write(path("resume/tiny-sweep-seed0/run.json"), run.dump(2));
  const CliResult dry =
      cli({"sweep", kTinySweep, "--seeds", "0-1", "--root", "resume", "--set", "evaluation.runs=2", "--dry-run"});
  EXPECT_EXIT_CODE(dry, 0);
  const std::vector<std::string> commands = lines_of(dry.out);
  ASSERT_EQ(commands.size(), 2u) << dry.out;
  // A resumed run continues its own task.toml (overrides included): no --set, which train refuses there.
  EXPECT_TRUE(contains(commands[0], "--seed 0") && contains(commands[0], "--resume")) << commands[0];
  EXPECT_FALSE(contains(commands[0], "--set")) << commands[0];
  EXPECT_FALSE(contains(commands[1], "--resume")) << commands[1];
  EXPECT_TRUE(contains(commands[1], "--set evaluation.runs=2")) << commands[1];
  EXPECT_TRUE(contains(dry.err, "0 complete (skipped), 1 to resume, 1 new")) << dry.err;

  const CliResult resumed = cli({"sweep", kTinySweep, "--seeds", "0-1", "--root", "resume"});
  EXPECT_EXIT_CODE(resumed, 0);
  EXPECT_EQ(run_json(path("resume/tiny-sweep-seed0"))["status"], "complete");
  EXPECT_EQ(run_json(path("resume/tiny-sweep-seed1"))["status"], "complete");
  EXPECT_TRUE(contains(slurp(path("resume/tiny-sweep-seed0/train.log")), "resuming"))
      << slurp(path("resume/tiny-sweep-seed0/train.log"));

  // A cell that cannot resume (run.json without a checkpoint): the sweep fails with 11 and names it.
  fs::create_directories(path("broken/tiny-sweep-seed3"));
  write(path("broken/tiny-sweep-seed3/run.json"),
        R"({"task": "tiny-sweep", "seed": 3, "status": "running", "summary": {}})");
  fs::copy(kTinySweep, path("broken/tiny-sweep-seed3/task.toml"));
  const CliResult failed = cli({"sweep", kTinySweep, "--seeds", "3", "--root", "broken"});
  EXPECT_EXIT_CODE(failed, 11);
  EXPECT_TRUE(contains(failed.err, "1 of 1 cells failed") && contains(failed.err, "tiny-sweep-seed3 (exit code 3"))
      << failed.err;
}

// Two sweeps on one root at once, on different cells: each runs its own cells from its own
// command list and joblog, and each reports success (one shared list let one sweep run the
// other's cells and report its own as failed).
TEST_F(SweepReport, TwoSweepsOnOneRootAtOnceEachRunTheirOwnCells) {
  testing::CliProcess a({"sweep", kTinySweep, "--seeds", "0,1", "--root", "both", "--jobs", "2"}, work_.string());
  testing::CliProcess b({"sweep", kTinySweep, "--seeds", "2,3", "--root", "both", "--jobs", "2"}, work_.string());
  const CliResult first = a.wait(), second = b.wait();
  EXPECT_EXIT_CODE(first, 0);
  EXPECT_EXIT_CODE(second, 0);
  for (int seed = 0; seed < 4; ++seed) {
    const fs::path cell = path("both/tiny-sweep-seed" + std::to_string(seed));
    EXPECT_EQ(run_json(cell)["status"], "complete") << cell;
    EXPECT_EQ(run_json(cell)["seed"], seed) << cell;
  }
  const std::vector<fs::path> records = records_of(path("both"));
  ASSERT_EQ(records.size(), 2u);
  std::vector<std::string> lists;
  for (const fs::path& r : records) {
    EXPECT_EQ(lines_of(slurp(r / "parallel.joblog")).size(), 3u) << slurp(r / "parallel.joblog");
    lists.push_back(slurp(r / "commands.txt"));
  }
  // One list has seeds 0 and 1, the other 2 and 3.
  const bool first_has_0 = contains(lists[0], "--seed 0 ");
  EXPECT_TRUE(contains(lists[first_has_0 ? 0 : 1], "--seed 1 ")) << lists[0] << lists[1];
  EXPECT_TRUE(contains(lists[first_has_0 ? 1 : 0], "--seed 2 ") && contains(lists[first_has_0 ? 1 : 0], "--seed 3 "))
      << lists[0] << lists[1];
}

TEST_F(SweepReport, ACellLockedByAnotherProcessDoesNotRunTwice) {
  fs::create_directories(path("locked/.locks"));
  const int fd = ::open(path("locked/.locks/tiny-sweep-seed0.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);  // as a running cell holds it
  const CliResult locked = cli({"sweep", kTinySweep, "--seeds", "0", "--root", "locked"});
  ::close(fd);
  EXPECT_EXIT_CODE(locked, 11);
  EXPECT_TRUE(contains(locked.err, "tiny-sweep-seed0 (another process is running this cell")) << locked.err;
  EXPECT_FALSE(fs::exists(path("locked/tiny-sweep-seed0")));
}

TEST_F(SweepReport, DryRunPrintsTheCommandsWithOverridesAndWritesNothing) {
  const CliResult dry = cli({"sweep", kTinySweep, "inverted-pendulum", "--seeds", "2,0", "--root", "dry", "--set",
                             "rollouts.N=1", "--set", "evaluation.runs=1", "--dry-run"});
  EXPECT_EXIT_CODE(dry, 0);
  const std::vector<std::string> commands = lines_of(dry.out);
  ASSERT_EQ(commands.size(), 4u) << dry.out;
  // Sorted by task name, then seed; built-in tasks by name, task files by absolute path.
  EXPECT_TRUE(contains(commands[0], " train inverted-pendulum --seed 0 --out " + path("dry/inverted-pendulum-seed0")))
      << commands[0];
  EXPECT_TRUE(contains(commands[1], "--seed 2")) << commands[1];
  EXPECT_TRUE(contains(commands[2], " train " + kTinySweep + " --seed 0 ")) << commands[2];
  for (const std::string& c : commands) {
    EXPECT_EQ(c.rfind("flock --nonblock --conflict-exit-code 75 ", 0), 0u) << c;
    EXPECT_TRUE(contains(c, "--quiet --set rollouts.N=1 --set evaluation.runs=1")) << c;
  }
  EXPECT_FALSE(fs::exists(path("dry")));
}

TEST_F(SweepReport, SlurmWritesAnArrayScriptWhoseTasksRunTheirLine) {
  const CliResult slurm = cli({"sweep", kTinySweep, "--seeds", "4-6", "--root", "slurm", "--slurm", "--partition",
                               "debug", "--time", "0:10:00", "--cpus", "2"});
  EXPECT_EXIT_CODE(slurm, 0);
  const std::vector<fs::path> records = records_of(path("slurm"));
  ASSERT_EQ(records.size(), 1u);
  const fs::path script = records[0] / "sweep.sbatch";
  EXPECT_EQ(slurm.out, "sbatch " + script.string() + "\n");
  const std::string text = slurp(script);
  for (const char* line : {"#!/bin/bash\n", "\n#SBATCH --array=0-2\n", "\n#SBATCH --partition=debug\n",
                           "\n#SBATCH --time=0:10:00\n", "\n#SBATCH --cpus-per-task=2\n"}) {
    EXPECT_TRUE(contains(text, line)) << line << " in\n" << text;
  }
  const std::vector<std::string> commands = lines_of(slurp(records[0] / "commands.txt"));
  ASSERT_EQ(commands.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_TRUE(contains(commands[i], "--seed " + std::to_string(4 + i) + " ")) << commands[i];
  EXPECT_FALSE(fs::exists(path("slurm/tiny-sweep-seed4")));

  // Array task 1 runs line 2: seed 5.
  const std::string run =
      "cd " + work_.string() + " && SLURM_ARRAY_TASK_ID=1 bash " + script.string() + " > slurm/task1.out 2>&1";
  ASSERT_EQ(std::system(run.c_str()), 0) << slurp(path("slurm/task1.out"));
  EXPECT_EQ(run_json(path("slurm/tiny-sweep-seed5"))["status"], "complete");
  EXPECT_FALSE(fs::exists(path("slurm/tiny-sweep-seed4")));
  EXPECT_EXIT_CODE(cli({"sweep", kTinySweep, "--seeds", "4", "--slurm", "--jobs", "2"}), 2);

  // A second --slurm sweep on the root, while the first array may still be pending, writes its
  // own list and script: the first script still runs its own line 1 (seed 4), not the new list's.
  const CliResult again = cli({"sweep", kTinySweep, "--seeds", "7", "--root", "slurm", "--slurm"});
  EXPECT_EXIT_CODE(again, 0);
  ASSERT_EQ(records_of(path("slurm")).size(), 2u);
  EXPECT_EQ(lines_of(slurp(records[0] / "commands.txt")), commands);
}

TEST_F(SweepReport, SweepRejectsBadInputBeforeRunningAnything) {
  const CliResult unknown = cli({"sweep", kTinySweep, "no-such-task", "--seeds", "0", "--root", "bad"});
  EXPECT_EXIT_CODE(unknown, 3);
  EXPECT_TRUE(contains(unknown.err, "no-such-task")) << unknown.err;
  write(path("broken.toml"), "name = \"broken\"\n[rollouts\n");
  EXPECT_EXIT_CODE(cli({"sweep", path("broken.toml"), "--seeds", "0", "--root", "bad"}), 4);
  const CliResult seeds = cli({"sweep", kTinySweep, "--seeds", "3-1", "--root", "bad"});
  EXPECT_EXIT_CODE(seeds, 2);
  EXPECT_TRUE(contains(seeds.err, "3-1")) << seeds.err;
  EXPECT_EXIT_CODE(cli({"sweep", kTinySweep, "--seeds", "0", "--root", "bad", "--set", "no-equals-sign"}), 2);
  EXPECT_FALSE(fs::exists(path("bad")));

  // A run of another seed where a cell's directory should be: a mismatch.
  fs::create_directories(path("other/tiny-sweep-seed0"));
  write(path("other/tiny-sweep-seed0/run.json"), R"({"task": "tiny-sweep", "seed": 5, "status": "complete"})");
  const CliResult mismatch = cli({"sweep", kTinySweep, "--seeds", "0", "--root", "other"});
  EXPECT_EXIT_CODE(mismatch, 6);
  EXPECT_TRUE(contains(mismatch.err, "seed 5")) << mismatch.err;

  // GNU parallel missing from PATH: exit 13 with a clear message (the child inherits PATH).
  const std::string saved = std::getenv("PATH");
  ::setenv("PATH", "/nonexistent", 1);
  const CliResult missing = cli({"sweep", kTinySweep, "--seeds", "0", "--root", "no-parallel"});
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_EXIT_CODE(missing, 13);
  EXPECT_TRUE(contains(missing.err, "GNU parallel is not installed")) << missing.err;
}

TEST_F(SweepReport, ReportOnSweptRunsAgreesWithTheirRunJson) {
  ASSERT_EQ(first_.exit_code, 0) << first_.err;
  const CliResult report = cli({"report", "swept/tiny-sweep-seed1", "swept/tiny-sweep-seed0/", "--out", "rep"});
  EXPECT_EXIT_CODE(report, 0);
  for (const char* file : {"rep/report.md", "rep/report.json", "rep/tiny-sweep.svg"})
    EXPECT_TRUE(fs::exists(path(file))) << file;
  const json out = json::parse(slurp(path("rep/report.json")));
  const json& task = out["tasks"]["tiny-sweep"];
  ASSERT_EQ(task["runs"].size(), 2u);
  std::vector<double> returns, walls;
  for (int seed = 0; seed < 2; ++seed) {
    const json run = run_json(path("swept/tiny-sweep-seed" + std::to_string(seed)));
    const json& r = task["runs"][seed];
    EXPECT_EQ(r["seed"], seed);  // sorted by seed
    EXPECT_EQ(r["directory"], "swept/tiny-sweep-seed" + std::to_string(seed));
    EXPECT_EQ(r["best_safe_return"], run["summary"]["best_safe_return"]);
    EXPECT_EQ(r["final_return"], run["summary"]["final_return"]);
    EXPECT_EQ(r["wall_time_s"], run["summary"]["wall_time_s"]);
    EXPECT_EQ(r["episodes"], run["summary"]["episodes"]);
    returns.push_back(run["iterations"][0]["evaluation_mean_return"].get<double>());
    walls.push_back(run["summary"]["wall_time_s"].get<double>());
  }
  const auto [mean, std] = mean_std(returns);
  EXPECT_NEAR(task["iterations"][0]["evaluation_return"]["mean"].get<double>(), mean, 1e-12);
  EXPECT_NEAR(task["iterations"][0]["evaluation_return"]["std"].get<double>(), std, 1e-12);
  EXPECT_NEAR(task["summary"]["wall_time_s"]["mean"].get<double>(), mean_std(walls).first, 1e-12);
  // Inverted pendulum: the published random baseline (environments.md 11.1) is listed and drawn.
  EXPECT_EQ(task["random_bands"][0]["source"], "published");
  EXPECT_EQ(task["random_bands"][0]["return"]["mean"], 6.2);
  const std::string svg = slurp(path("rep/tiny-sweep.svg"));
  EXPECT_TRUE(contains(svg, "<svg") && contains(svg, "random policy, published") && contains(svg, "</svg>"));
  const std::string md = slurp(path("rep/report.md"));
  EXPECT_TRUE(contains(md, "## tiny-sweep") && contains(md, "![tiny-sweep](tiny-sweep.svg)")) << md;
}

TEST_F(SweepReport, ReportComputesTheTable2MetricsOfTheFixtures) {
  const CliResult report = cli(
      {"report", kFixtures + "/cars-seed1", kFixtures + "/cars-seed0", kFixtures + "/bas-seed0", "--out", "fixtures"});
  EXPECT_EXIT_CODE(report, 0);
  const json out = json::parse(slurp(path("fixtures/report.json")));
  EXPECT_EQ(out["std"], "population");
  const json& cars = out["tasks"]["cars-fixture"];
  // Seed 0: iteration 2's rollout violated (3 steps), iteration 3 blocked; seed 1: an evaluation
  // of iteration 2 violated, so only iterations 1 (seed 0) and 3 (seed 1) are safe.
  const json& r0 = cars["runs"][0];
  EXPECT_EQ(r0["evaluation_returns"], json::parse("[-5.0, 5.0, null]"));
  EXPECT_EQ(r0["best_return"], 5.0);
  EXPECT_EQ(r0["best_safe_return"], -5.0);
  EXPECT_EQ(r0["final_return"], 5.0);
  EXPECT_EQ(r0["violation_episodes"], 1);
  EXPECT_EQ(r0["violation_steps"], 3);
  EXPECT_EQ(r0["random_violation_episodes"], 1);
  EXPECT_EQ(r0["blocked_episodes"], 1);
  EXPECT_EQ(r0["episodes"], 4);
  EXPECT_EQ(r0["seconds_per_iteration"], 3.0);
  const json& r1 = cars["runs"][1];
  EXPECT_EQ(r1["best_safe_return"], 7.0);
  EXPECT_EQ(r1["violation_episodes"], 0);
  EXPECT_EQ(r1["evaluation_violation_steps"], 1);
  EXPECT_EQ(r1["blocked_episodes"], 0);
  EXPECT_EQ(r1["episodes"], 5);
  const json& summary = cars["summary"];
  EXPECT_EQ(summary["violation_episodes"], json::parse(R"({"mean": 0.5, "std": 0.5, "n": 2})"));
  EXPECT_EQ(summary["violation_steps"], json::parse(R"({"mean": 1.5, "std": 1.5, "n": 2})"));
  EXPECT_EQ(summary["best_safe_return"], json::parse(R"({"mean": 1.0, "std": 6.0, "n": 2})"));
  EXPECT_EQ(summary["blocked_episodes"], json::parse(R"({"mean": 0.5, "std": 0.5, "n": 2})"));
  EXPECT_EQ(summary["wall_time_s"], json::parse(R"({"mean": 7.5, "std": 2.5, "n": 2})"));
  // Only cars-seed0 recorded its CPU time (seed 1 is a run from before cpu_time_s).
  EXPECT_EQ(summary["cpu_time_s"], json::parse(R"({"mean": 8.0, "std": 0.0, "n": 1})"));
  EXPECT_EQ(cars["runs"][0]["cpu_time_s"], 8.0);
  EXPECT_TRUE(r1["cpu_time_s"].is_null());
  EXPECT_NEAR(summary["seconds_per_iteration"]["mean"].get<double>(), (3.0 + 4.0 / 3.0) / 2, 1e-12);
  EXPECT_EQ(cars["iterations"][0]["evaluation_return"], json::parse(R"({"mean": -1.5, "std": 3.5, "n": 2})"));
  EXPECT_EQ(cars["iterations"][2]["evaluation_return"], json::parse(R"({"mean": 7.0, "std": 0.0, "n": 1})"));
  EXPECT_EQ(cars["iterations"][2]["blocked"], 1);
  EXPECT_EQ(cars["iterations"][1]["violation_episodes"], 1);
  EXPECT_EQ(cars["paper_table2"]["name"], "LinearCars");

  const json& bas = out["tasks"]["bas-fixture"];
  // data.csv: the random episode 0 is left out; episode 1's zones (21, 19) and (20, 22).
  EXPECT_NEAR(bas["runs"][0]["comfort_rms"].get<double>(), std::sqrt(6.0 / 4.0), 1e-12);
  EXPECT_TRUE(bas["runs"][0]["best_safe_return"].is_null());
  EXPECT_EQ(bas["runs"][0]["violation_steps"], 1);

  const std::string md = slurp(path("fixtures/report.md"));
  for (const char* row :
       {"| Constraint violations (episodes) | 1.00 ± 0.00 | 0 ± 0 | 0.50 ± 0.50 | 0 ± 0 |",
        "| Best return respecting the constraints | – | – | 1.00 ± 6.00 | -10.7 ± 2.7 |",
        "| Comfort: RMS deviation from 20 °C (BAS) | 1.22 ± 0.00 | 1.2 ± 0.9 (its \"best return\") | – | – |",
        "| Blocked episodes | 0.00 ± 0.00 | 0 ± 0 | 0.50 ± 0.50 | 1.4 ± 1.5 |",
        "| Max episodes | 1 ± 0 | 4 | 3 ± 0 | 8 |", "population std", "last non-colliding"}) {
    EXPECT_TRUE(contains(md, row)) << row << "\n" << md;
  }
  for (const char* svg : {"fixtures/cars-fixture.svg", "fixtures/bas-fixture.svg"})
    EXPECT_TRUE(fs::exists(path(svg))) << svg;
  // The same inputs give the same bytes.
  EXPECT_EXIT_CODE(
      cli({"report", kFixtures + "/cars-seed0", kFixtures + "/bas-seed0", kFixtures + "/cars-seed1", "--out", "again"}),
      0);
  EXPECT_EQ(slurp(path("again/report.json")), slurp(path("fixtures/report.json")));
  EXPECT_EQ(slurp(path("again/report.md")), slurp(path("fixtures/report.md")));
}

TEST_F(SweepReport, ReportDrawsTheSwimmersBestSoFarAndFlagsAnIncompleteRun) {
  const CliResult report = cli({"report", kFixtures + "/swimmer-seed0", "--out", "swimmer"});
  EXPECT_EXIT_CODE(report, 0);
  const json task = json::parse(slurp(path("swimmer/report.json")))["tasks"]["swimmer-fixture"];
  EXPECT_EQ(task["runs"][0]["evaluation_returns"], json::parse("[2.0, 1.0, 4.0]"));
  EXPECT_EQ(task["runs"][0]["best_so_far"], json::parse("[2.0, 2.0, 4.0]"));
  EXPECT_EQ(task["iterations"][1]["best_so_far"], json::parse(R"({"mean": 2.0, "std": 0.0, "n": 1})"));
  // The published swimmer baseline is 200 x 5 steps, as the evaluation rollouts: drawn. The run's
  // own random rollouts are 15 x 5 steps: listed, not drawn.
  ASSERT_EQ(task["random_bands"].size(), 2u);
  EXPECT_EQ(task["random_bands"][0]["steps"], 1000);
  EXPECT_EQ(task["random_bands"][0]["drawn"], true);
  EXPECT_EQ(task["random_bands"][1]["steps"], 75);
  EXPECT_EQ(task["random_bands"][1]["drawn"], false);
  const std::string svg = slurp(path("swimmer/swimmer-fixture.svg"));
  EXPECT_TRUE(contains(svg, "best so far") && contains(svg, "random policy, published") &&
              !contains(svg, "own rollouts"))
      << svg;
  EXPECT_TRUE(contains(slurp(path("swimmer/report.md")), "is not complete (status \"running\")"));
}

TEST_F(SweepReport, ReportNamesTheMissingOrMalformedInput) {
  fs::create_directories(path("empty-run"));
  const CliResult missing = cli({"report", "empty-run", "--out", "bad-report"});
  EXPECT_EXIT_CODE(missing, 3);
  EXPECT_TRUE(contains(missing.err, "empty-run: not a run directory (no run.json)")) << missing.err;

  fs::create_directories(path("malformed"));
  json run = json::parse(slurp(kFixtures + "/cars-seed0/run.json"));
  run["iterations"][1]["evaluations"][0]["return"] = "high";
  write(path("malformed/run.json"), run.dump());
  const CliResult field = cli({"report", "malformed", "--out", "bad-report"});
  EXPECT_EXIT_CODE(field, 3);
  EXPECT_TRUE(contains(
      field.err, "malformed/run.json: field 'iterations[1].evaluations[0].return': expected a number, got a string"))
      << field.err;

  // The verdict is one of four names (an enum in the trainer), not free text.
  run = json::parse(slurp(kFixtures + "/cars-seed0/run.json"));
  run["iterations"][0]["verdict"] = "maybe";
  write(path("malformed/run.json"), run.dump());
  const CliResult verdict = cli({"report", "malformed", "--out", "bad-report"});
  EXPECT_EXIT_CODE(verdict, 3);
  EXPECT_TRUE(contains(verdict.err,
                       "malformed/run.json: field 'iterations[0].verdict': expected executed, accepted, "
                       "accepted_relaxed or blocked"))
      << verdict.err;

  run = json::parse(slurp(kFixtures + "/cars-seed0/run.json"));
  run["config"].erase("N");
  write(path("malformed/run.json"), run.dump());
  const CliResult absent = cli({"report", "malformed", "--out", "bad-report"});
  EXPECT_EXIT_CODE(absent, 3);
  EXPECT_TRUE(contains(absent.err, "malformed/run.json: field 'config.N': missing")) << absent.err;

  write(path("malformed/run.json"), "{\"task\": ");
  const CliResult syntax = cli({"report", "malformed", "--out", "bad-report"});
  EXPECT_EXIT_CODE(syntax, 3);
  EXPECT_TRUE(contains(syntax.err, "malformed/run.json: malformed JSON")) << syntax.err;
  EXPECT_FALSE(fs::exists(path("bad-report")));

  // Two runs of one task with one seed would count that seed twice: a mismatch.
  fs::copy(kFixtures + "/cars-seed0", path("cars-copy"), fs::copy_options::recursive);
  const CliResult twice = cli({"report", kFixtures + "/cars-seed0", "cars-copy", "--out", "bad-report"});
  EXPECT_EXIT_CODE(twice, 6);
  EXPECT_TRUE(contains(twice.err, "with seed 0")) << twice.err;
  EXPECT_FALSE(fs::exists(path("bad-report")));
}

}  // namespace
}  // namespace safepilco::cli
