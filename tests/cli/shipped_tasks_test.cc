// Every built-in task learns from its SHIPPED task file, trained the way a user trains it: the
// safepilco binary, `safepilco train <task>`, read back from run.json. Only the overrides listed
// in kTasks shorten a run (fewer iterations where the full run is a sweep job, not a CI job);
// every other value is the shipped one. The full-length runs and their results over ten seeds
// are docs/RESULTS.md (the sweep), not CI.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <unistd.h>
#include <vector>

#include "cli_process.h"

namespace safepilco::cli {
namespace {

namespace fs = std::filesystem;

struct ShippedTask {
  const char* name;
  unsigned seed;
  std::vector<std::string> overrides;  // why: in the comment of the kTasks entry
  // Learning: the evaluation mean return of the last iteration must reach this, a margin well
  // above the random-policy band (environments.md section 11.1, quoted per entry).
  double min_final_return;
  bool safe;  // SafePILCO: no violating step in training or evaluation, and not all blocked
};

// What the test log shows for a parameter (instead of its bytes).
void PrintTo(const ShippedTask& task, std::ostream* os) { *os << task.name << " seed " << task.seed; }

// Each entry's comment gives the random band it must clear and what the measured run of exactly
// this configuration reached (docs/RESULTS.md has the full-length runs over ten seeds).
const std::vector<ShippedTask> kTasks = {
    // Random policy -4.3 +- 0.8 over 25 x 5 steps; reaching the goal pays +100 (measured: 95.3,
    // 95.3, 95.5, 95.6; seeds 9 and 11 fall back to about -7 at the last iteration, RESULTS.md).
    {"mountain-car", 0, {}, 50.0, false},
    // Random 6.2 +- 3.4 over 40 steps; evaluation runs 100 steps, 100 balances throughout
    // (measured: 95.0, 100, 100).
    {"inverted-pendulum", 1, {}, 90.0, false},
    // Random -992 +- 60; the whole shipped run, N = 8, 36 s of one core (measured: -886, -755,
    // -770, -750, -746, -633, -508, -495). Its first four iterations alone, which this entry ran
    // until 2026-12-18, end within a few points of the bar whenever the numerics move in their
    // last bits (-633, -857, -750.5 on three trainers).
    {"pendulum-swingup", 11, {}, -750.0, false},
    // Random 54.7 +- 17.4 over 130 steps; the full run has N = 10 (measured: 182, 260, 938).
    {"double-pendulum", 11, {"rollouts.N=3"}, 300.0, false},
    // Random 3.1 +- 11.8 over 200 x 5 steps, so 15 is above the band; the full run has N = 15
    // (measured: 21.6 at iteration 1). One iteration is about 100 s of one core.
    {"swimmer", 11, {"rollouts.N=1"}, 15.0, false},
    // Car 1 crosses first: +1 per step past the junction, -1 before (25 steps); braking forever
    // scores -25, the paper's best safe return is -10.7 +- 2.7 (measured: -1.0 at iteration 8,
    // none blocked).
    {"safe-cars", 2, {}, -10.0, true},
    // Random -18 to -39 (this env's -((T_z1 - 20)^2 + (T_z2 - 20)^2) / 10 over 48 steps)
    // (measured: -3.84, -3.84, -3.81, none blocked).
    {"bas", 0, {}, -15.0, true},
    // Random 0.2 +- 3.3 over 25 x 2 steps; the full run has N = 12 and its later iterations are
    // several minutes each, so CI checks the first (measured: accepted at risk 0.0481 < 0.2, 2.13;
    // 42 s of CPU).
    {"safe-swimmer", 11, {"rollouts.N=1"}, 1.0, true},
};

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

fs::path work_directory(const ShippedTask& task) {
  return fs::temp_directory_path() / ("safepilco-shipped-" + std::string(task.name) + "-seed" +
                                      std::to_string(task.seed) + "-" + std::to_string(::getpid()));
}

class ShippedTaskLearns : public ::testing::TestWithParam<ShippedTask> {};

TEST_P(ShippedTaskLearns, FromItsShippedTaskFile) {
  const ShippedTask& task = GetParam();
  const fs::path work = work_directory(task);
  fs::remove_all(work);
  fs::create_directories(work);
  std::vector<std::string> args = {"train", task.name, "--seed", std::to_string(task.seed), "--out", "run", "--quiet"};
  for (const std::string& o : task.overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  const testing::CliResult trained = testing::run_cli(args, work.string());
  ASSERT_EQ(trained.exit_code, 0) << trained.out << trained.err;

  const nlohmann::json run = read_json(work / "run" / "run.json");
  const nlohmann::json& summary = run.at("summary");
  std::string curve;
  for (const nlohmann::json& it : run.at("iterations")) {
    curve += " " + it.at("verdict").get<std::string>() + ":" + std::to_string(it.value("evaluation_mean_return", 0.0));
  }
  SCOPED_TRACE("iterations:" + curve);
  const nlohmann::json& last = run.at("iterations").back();
  const std::string verdict = last.at("verdict");
  if (task.safe) {
    EXPECT_EQ(summary.at("violation_steps").get<int>(), 0);
    int evaluation_violations = 0;
    for (const nlohmann::json& it : run.at("iterations"))
      for (const nlohmann::json& e : it.at("evaluations")) evaluation_violations += e.at("violation_steps").get<int>();
    EXPECT_EQ(evaluation_violations, 0);
    EXPECT_LT(summary.at("blocked_episodes").get<int>(), summary.at("iterations").get<int>())
        << "safe only by never acting";
    // A blocked last iteration runs nothing: the policy on the system is the last accepted one.
    ASSERT_TRUE(summary.at("final_return").is_number());
    EXPECT_GE(summary.at("final_return").get<double>(), task.min_final_return);
  } else {
    ASSERT_EQ(verdict, "executed");
    EXPECT_GE(last.at("evaluation_mean_return").get<double>(), task.min_final_return);
  }
  fs::remove_all(work);
}

std::string name_of(const ::testing::TestParamInfo<ShippedTask>& info) {
  std::string name = std::string(info.param.name) + "_seed" + std::to_string(info.param.seed);
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Tasks, ShippedTaskLearns, ::testing::ValuesIn(kTasks), name_of);

}  // namespace
}  // namespace safepilco::cli
