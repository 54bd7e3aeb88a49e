// End-to-end: the safepilco binary as a user runs it. Exit codes and messages are the contract
// (README.md, "Command line").
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_process.h"

namespace safepilco::cli {
namespace {

namespace fs = std::filesystem;
using testing::CliProcess;
using testing::CliResult;
using testing::run_cli;

const std::string kData = SAFEPILCO_CLI_TEST_DATA;
const std::string kTinyPendulum = kData + "/tiny-pendulum.toml";
const std::string kTinyCars = kData + "/tiny-cars.toml";
const std::string kInfeasibleBas = kData + "/infeasible-bas.toml";

using testing::contains;
using testing::slurp;
using testing::write;

std::size_t count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++n;
  return n;
}

std::string fmt_panel(int d) { return "<g class=\"panel\" id=\"x" + std::to_string(d) + "\">"; }

// The tests that only read the shared run.
class Cli : public testing::TrainedRunTest<Cli> {
 public:
  static constexpr const char* kWorkName = "cli-e2e";
};

TEST_F(Cli, EveryCommandHasHelp) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{{"--help"},
                                                                                    {"train", "--help"},
                                                                                    {"eval", "--help"},
                                                                                    {"export", "--help"},
                                                                                    {"inspect", "--help"},
                                                                                    {"tasks", "--help"},
                                                                                    {"pil", "--help"},
                                                                                    {"sweep", "--help"},
                                                                                    {"report", "--help"}}) {
    const CliResult result = cli(args);
    EXPECT_EXIT_CODE(result, 0);
    EXPECT_TRUE(contains(result.out, "Usage")) << result.out;
  }
  EXPECT_TRUE(contains(cli({"--help"}).out, "Exit codes"));
  EXPECT_EXIT_CODE(cli({}), 2);
  EXPECT_EXIT_CODE(cli({"inspect", "--no-such-flag", "x"}), 2);
  EXPECT_EXIT_CODE(cli({"frobnicate"}), 2);
}

TEST_F(Cli, TasksListsTheEightPaperTasks) {
  const CliResult result = cli({"tasks"});
  EXPECT_EXIT_CODE(result, 0);
  for (const char* name : {"mountain-car", "inverted-pendulum", "pendulum-swingup", "double-pendulum", "swimmer",
                           "safe-cars", "bas", "safe-swimmer"}) {
    EXPECT_TRUE(contains(result.out, name)) << name;
  }
  const CliResult shown = cli({"tasks", "--show", "bas"});
  EXPECT_EXIT_CODE(shown, 0);
  EXPECT_TRUE(contains(shown.out, "at_most = 20.5"));
  EXPECT_EXIT_CODE(cli({"tasks", "--show", "nope"}), 2);
}

TEST_F(Cli, TrainWritesTheWholeRunDirectory) {
  for (const char* file : {"policy.blob", "policy.json", "run.json", "data.csv", "learning-curve.svg", "rollout.svg",
                           "train.log", "task.toml", "checkpoint.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(path("run")) / file)) << file;
  }
  const nlohmann::json run = nlohmann::json::parse(slurp(path("run/run.json")));
  EXPECT_EQ(run["status"], "complete");
  EXPECT_EQ(run["iterations"].size(), 4u);
  const nlohmann::json& summary = run["summary"];
  for (const char* key : {"final_return", "best_return", "best_safe_return", "violations", "blocked_episodes",
                          "episodes", "predicted_risk", "wall_time_s"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["episodes"], 2 + 4);
  // Where the time went: the iterations' parts, summed.
  for (const char* part : {"model_fit", "policy_optimisation", "rollouts", "evaluation"}) {
    EXPECT_GE(summary["seconds"][part].get<double>(), 0.0) << part;
  }
  double optimise_s = 0;
  for (const nlohmann::json& it : run["iterations"]) optimise_s += it["policy"]["seconds"].get<double>();
  EXPECT_DOUBLE_EQ(summary["seconds"]["policy_optimisation"].get<double>(), optimise_s);
  EXPECT_LE(summary["seconds"]["policy_optimisation"].get<double>(), summary["wall_time_s"].get<double>());
  // The process's CPU time, every thread: positive, and at most the wall time on every core.
  ASSERT_TRUE(summary["cpu_time_s"].is_number()) << summary.dump();
  EXPECT_GT(summary["cpu_time_s"].get<double>(), 0.0);
  EXPECT_LE(summary["cpu_time_s"].get<double>(),
            summary["wall_time_s"].get<double>() * std::max(1u, std::thread::hardware_concurrency()) + 0.1);
  EXPECT_TRUE(contains(slurp(path("run/train.log")), " s (CPU ")) << slurp(path("run/train.log"));
  EXPECT_NE(slurp(path("run/train.log")).find("policy optimisation"), std::string::npos);
  EXPECT_EQ(run["config"]["name"], "tiny-pendulum");
  EXPECT_TRUE(run["versions"].contains("safepilco"));
  EXPECT_TRUE(run["versions"].contains("vector_instruction_set"));
  EXPECT_TRUE(run["versions"].contains("dense_instruction_set"));
  const std::string csv = slurp(path("run/data.csv"));
  EXPECT_EQ(csv.rfind("episode,x0,x1,x2,x3,u0,xn0,xn1,xn2,xn3\n", 0), 0u) << csv.substr(0, 80);
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 30);
  const std::string svg = slurp(path("run/learning-curve.svg"));
  EXPECT_TRUE(contains(svg, "<svg") && contains(svg, "random policy") && contains(svg, "</svg>"));
  EXPECT_TRUE(contains(slurp(path("run/train.log")), "iteration 4/4"));
  const std::string rollout = slurp(path("run/rollout.svg"));
  EXPECT_EQ(count(rollout, "<g class=\"panel\""), 4u);  // one per state dimension
  EXPECT_EQ(count(rollout, "class=\"bound\""), 0u);     // a PILCO task without a safe set
  EXPECT_TRUE(contains(rollout, "planned against executed rollout, iteration 4")) << rollout.substr(0, 600);
}

// The planned rollout of SafeCars (raw coordinates) with the junction box's bounds on the two
// constrained dimensions only.
TEST_F(Cli, RolloutPlotShowsPredictionEpisodeAndSafeSetBounds) {
  const CliResult trained = cli({"train", kTinyCars, "--out", "cars-plot", "--quiet"});
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const nlohmann::json run = nlohmann::json::parse(slurp(path("cars-plot/run.json")));
  ASSERT_NE(run["iterations"].back()["verdict"], "blocked") << "seed 0 executes its last policy";
  const std::string svg = slurp(path("cars-plot/rollout.svg"));
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_TRUE(contains(svg, "</svg>\n"));
  EXPECT_EQ(count(svg, "<g class=\"panel\""), 4u);
  EXPECT_EQ(count(svg, "</g>"), 4u);
  EXPECT_EQ(count(svg, "class=\"bound\""), 4u);  // outside [-1, 1] on x0 and on x2
  auto panel = [&](int d) {
    const std::size_t start = svg.find(fmt_panel(d));
    return start == std::string::npos ? std::string() : svg.substr(start, svg.find("</g>", start) - start);
  };
  EXPECT_EQ(count(panel(0), "class=\"bound\""), 2u);
  EXPECT_EQ(count(panel(1), "class=\"bound\""), 0u);
  EXPECT_EQ(count(panel(2), "class=\"bound\""), 2u);
  EXPECT_TRUE(contains(panel(2), "x2 outside [-1, 1]"));
  // Band, mean and episode: one path each per panel, 11 episode states (10 decisions).
  EXPECT_EQ(count(panel(3), "<path"), 3u);
  EXPECT_EQ(count(panel(3), "<circle"), 11u);
  for (const char* legend : {"predicted mean ± 2 std", "executed episode", "bound of a safe-set literal"})
    EXPECT_TRUE(contains(svg, legend)) << legend;
}

TEST_F(Cli, SameSeedSameBlob) {
  const CliResult again = cli({"train", kTinyPendulum, "--seed", "1", "--out", "run-again", "--quiet"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(slurp(path("run/policy.blob")), slurp(path("run-again/policy.blob")));
  EXPECT_EQ(slurp(path("run/data.csv")), slurp(path("run-again/data.csv")));
}

TEST_F(Cli, ExportInspectEval) {
  const CliResult exported = cli({"export", "run", "--out", "exported.blob", "--c-array"});
  EXPECT_EXIT_CODE(exported, 0);
  EXPECT_TRUE(contains(exported.out, "certified"));
  EXPECT_EQ(slurp(path("exported.blob")), slurp(path("run/policy.blob")));
  EXPECT_TRUE(contains(slurp(path("exported.h")), "extern const unsigned char safepilco_blob["));
  EXPECT_TRUE(contains(slurp(path("exported.c")), "#include \"exported.h\""));

  const CliResult inspected = cli({"inspect", "run/policy.blob"});
  EXPECT_EXIT_CODE(inspected, 0);
  EXPECT_TRUE(contains(inspected.out, "valid SafePILCO policy blob"));
  EXPECT_TRUE(contains(inspected.out, "rbf, state dim 4, action dim 1, 4 basis functions"));
  EXPECT_TRUE(contains(inspected.out, "certified"));
  const CliResult as_json = cli({"inspect", "--json", "run/policy.blob"});
  EXPECT_EXIT_CODE(as_json, 0);
  const nlohmann::json d = nlohmann::json::parse(as_json.out);
  EXPECT_EQ(d["metadata"]["task"], "tiny-pendulum");
  EXPECT_EQ(d["metadata"]["seed"], 1);
  EXPECT_EQ(d["policy"]["centres"].size(), 4u);

  const CliResult evaluated = cli({"eval", "run/policy.blob", "--task", kTinyPendulum, "--episodes", "3", "--json"});
  EXPECT_EXIT_CODE(evaluated, 0);
  const nlohmann::json report = nlohmann::json::parse(evaluated.out);
  EXPECT_EQ(report["episodes"].size(), 3u);
  EXPECT_GT(report["steps"].get<int>(), 0);
  const CliResult text = cli({"eval", "run/policy.blob", "--task", kTinyPendulum});
  EXPECT_EXIT_CODE(text, 0);
  EXPECT_TRUE(contains(text.out, "gate interventions"));
}

// --gate-model-points: a v2 blob with the predictive gate's model, its error against the full GP
// on stdout and in <stem>.gate-model.json, the model section in inspect; a bad M is a usage error.
TEST_F(Cli, ExportWithAGateModel) {
  const CliResult exported = cli({"export", "run", "--out", "gated.blob", "--gate-model-points", "8"});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_TRUE(contains(exported.out, "gate model: 8 inducing points")) << exported.out;
  EXPECT_TRUE(contains(exported.out, "x0: mean RMS error")) << exported.out;
  const nlohmann::json report = nlohmann::json::parse(slurp(path("gated.gate-model.json")));
  EXPECT_EQ(report["points"], 8);
  ASSERT_EQ(report["mean_rmse"].size(), 4u);  // tiny-pendulum (cart-pole): D = 4
  for (std::size_t a = 0; a < 4; ++a) {
    EXPECT_GE(report["mean_rmse"][a].get<double>(), 0.0);
    EXPECT_LE(report["mean_rmse"][a].get<double>(), report["mean_max_error"][a].get<double>());
  }
  const CliResult inspected = cli({"inspect", "gated.blob"});
  EXPECT_EXIT_CODE(inspected, 0);
  EXPECT_TRUE(contains(inspected.out, "format 2.1")) << inspected.out;
  EXPECT_TRUE(contains(inspected.out, "sparse GP, 8 inducing points, 5 inputs [x, u], 4 outputs")) << inspected.out;
  const nlohmann::json d = nlohmann::json::parse(cli({"inspect", "--json", "gated.blob"}).out);
  EXPECT_EQ(d["gate"]["model"]["inducing_points"], 8);
  // Without the option the blob stays v1.0, byte for byte the training run's.
  EXPECT_EQ(cli({"export", "run", "--out", "plain.blob"}).exit_code, 0);
  EXPECT_EQ(slurp(path("plain.blob")), slurp(path("run/policy.blob")));
  for (const char* zero : {"0", "00"}) {  // the number decides, not its spelling
    EXPECT_EQ(cli({"export", "run", "--out", "zero.blob", "--gate-model-points", zero}).exit_code, 0) << zero;
    EXPECT_EQ(slurp(path("zero.blob")), slurp(path("run/policy.blob"))) << zero;
  }
  const CliResult too_many = cli({"export", "run", "--out", "x.blob", "--gate-model-points", "100000"});
  EXPECT_EXIT_CODE(too_many, 2);
  EXPECT_TRUE(contains(too_many.err, "SAFEPILCO_MAX_GATE_POINTS")) << too_many.err;
  for (const char* bad : {"-3", "abc", "8x"}) {
    const CliResult refused = cli({"export", "run", "--out", "x.blob", "--gate-model-points", bad});
    EXPECT_EXIT_CODE(refused, 2);
    EXPECT_TRUE(contains(refused.err, "--gate-model-points")) << refused.err;
  }
  EXPECT_FALSE(fs::exists(path("x.blob")));
  // Without a value: as many points as the runtime holds, or the run's transitions if fewer.
  const CliResult automatic = cli({"export", "run", "--out", "auto.blob", "--gate-model-points"});
  ASSERT_EQ(automatic.exit_code, 0) << automatic.err;
  const nlohmann::json auto_report = nlohmann::json::parse(slurp(path("auto.gate-model.json")));
  EXPECT_EQ(auto_report["points"].get<int>(),
            std::min(SAFEPILCO_CLI_GATE_CAPACITY, auto_report["data_points"].get<int>()));
  const CliResult evaluated = cli({"eval", "gated.blob", "--task", kTinyPendulum, "--episodes", "2"});
  EXPECT_EXIT_CODE(evaluated, 0);
  // eval --gate predictive: every policy step is judged (no constraint: risk 0, no fallback).
  const CliResult predictive =
      cli({"eval", "gated.blob", "--task", kTinyPendulum, "--episodes", "2", "--gate", "predictive", "--json"});
  ASSERT_EQ(predictive.exit_code, 0) << predictive.err;
  const nlohmann::json r = nlohmann::json::parse(predictive.out);
  EXPECT_EQ(r["gate"], "predictive");
  EXPECT_EQ(r["predictive_checks"].get<int>(), r["steps"].get<int>());
  EXPECT_EQ(r["predicted_unsafe"], 0);
  const CliResult text = cli({"eval", "gated.blob", "--task", kTinyPendulum, "--gate", "predictive-shrink"});
  EXPECT_EXIT_CODE(text, 0);
  EXPECT_TRUE(contains(text.out, "predictive gate (shrink):")) << text.out;
  // A v1 blob has no model for the predictive gate; a bad fallback action is a usage error.
  const CliResult no_model = cli({"eval", "plain.blob", "--task", kTinyPendulum, "--gate", "predictive"});
  EXPECT_EXIT_CODE(no_model, 2);
  EXPECT_TRUE(contains(no_model.err, "--gate-model-points")) << no_model.err;
  EXPECT_EXIT_CODE(cli({"eval", "plain.blob", "--task", kTinyPendulum, "--fallback-action", "1,2"}), 2);
}

TEST_F(Cli, ExportRefusesARiskAboveEpsilonUnlessForced) {
  fs::copy(path("run"), path("risky"), fs::copy_options::recursive);
  nlohmann::json policy = nlohmann::json::parse(slurp(path("risky/policy.json")));
  policy["predicted_risk"] = 0.5;
  write(path("risky/policy.json"), policy.dump());
  fs::remove(path("risky/policy.blob"));
  const CliResult refused = cli({"export", "risky"});
  EXPECT_EXIT_CODE(refused, 8);
  EXPECT_TRUE(contains(refused.err, "predicted risk 0.5 is not below the task's epsilon 0.05")) << refused.err;
  EXPECT_FALSE(fs::exists(path("risky/policy.blob")));
  EXPECT_EXIT_CODE(cli({"export", "risky", "--force"}), 0);
  const CliResult inspected = cli({"inspect", "risky/policy.blob"});
  EXPECT_TRUE(contains(inspected.out, "NOT certified, export forced")) << inspected.out;
}

TEST_F(Cli, SafePilcoRunIsCertifiedOnlyWithinEpsilon) {
  const CliResult trained = cli({"train", kTinyCars, "--out", "cars", "--quiet"});
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  const nlohmann::json run = nlohmann::json::parse(slurp(path("cars/run.json")));
  const double risk = run["summary"]["predicted_risk"].get<double>();
  EXPECT_EQ(fs::exists(path("cars/policy.blob")), risk <= 0.05) << "risk " << risk;
  EXPECT_EXIT_CODE(cli({"export", "cars", "--out", "cars.blob"}), risk <= 0.05 ? 0 : 8);
  EXPECT_EXIT_CODE(cli({"export", "cars", "--out", "cars-forced.blob", "--force"}), 0);
  const nlohmann::json d = nlohmann::json::parse(cli({"inspect", "--json", "cars-forced.blob"}).out);
  EXPECT_EQ(d["gate"]["safe_set_text"], "x[0] outside [-1, 1] or x[2] outside [-1, 1]");
  EXPECT_NEAR(d["metadata"]["predicted_risk"].get<double>(), risk, 1e-6);
}

TEST_F(Cli, BadTaskFilesNameTheKeyAndLine) {
  const CliResult missing = cli({"train", "/nonexistent/task.toml", "--out", "x"});
  EXPECT_EXIT_CODE(missing, 3);
  EXPECT_TRUE(contains(missing.err, "/nonexistent/task.toml")) << missing.err;
  EXPECT_EXIT_CODE(cli({"train", "no-such-task"}), 3);

  const std::string good = slurp(kTinyPendulum);
  struct Case {
    std::string from, to, message;
  };
  for (const Case& c : std::vector<Case>{
           {"J = 2", "J = = 2", "bad.toml:12: malformed TOML"},
           {"J = 2", "J = 2\nhorizn = 4", "bad.toml:13: rollouts.horizn: unknown key"},
           {"J = 2", "J = \"two\"", "bad.toml:12: rollouts.J: expected an integer, got a string"},
           {"N = 4", "N = -1", "bad.toml:13: rollouts.N: value -1 out of range [1, 10000]"},
           {"weights = 1.0", "weights = [1, 1]", "reward.weights: expected 4 numbers, got 2"},
           {"id = \"inverted-pendulum\"", "id = \"bas\"", "'bas' has D=7, U=1 but the task file declares state_dim=4"},
           {"id = \"inverted-pendulum\"", "id = \"no-such-env\"", "env: "},
       }) {
    std::string text = good;
    text.replace(text.find(c.from), c.from.size(), c.to);
    write(path("bad.toml"), text);
    const CliResult result = cli({"train", "bad.toml", "--out", "bad-run"});
    EXPECT_EXIT_CODE(result, 4);
    EXPECT_TRUE(contains(result.err, c.message)) << "expected '" << c.message << "' in:\n" << result.err;
    EXPECT_FALSE(fs::exists(path("bad-run/policy.blob")));
  }
}

// The task states its initial distribution: checked before anything runs or is written.
TEST_F(Cli, InfeasibleInitialStateStopsBeforeAnyRollout) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"train", kInfeasibleBas, "--out", "infeasible"},
        std::vector<std::string>{"train", kInfeasibleBas, "--from-log", "run/data.csv", "--out", "infeasible"}}) {
    const CliResult result = cli(args);
    EXPECT_EXIT_CODE(result, 4);
    for (const std::string& part :
         {kInfeasibleBas + ": infeasible task: initial_state alone carries a total risk of 0.1318",
          std::string(">= safety.epsilon 0.05"), std::string("every episode would be blocked"),
          std::string("most likely to fail: safety.clause[0] literal {dim = 1, at_most = 20.5}, probability 0.1318"),
          std::string("give the reset's real spread as initial_state.covariance")})
      EXPECT_TRUE(contains(result.err, part)) << "expected '" << part << "' in:\n" << result.err;
    EXPECT_FALSE(fs::exists(path("infeasible")));
  }
}

// Default m_init (the first data state) and S_init: known only after the random rollouts, so
// the trainer checks there, before the first model fit, and run.json records why it stopped.
TEST_F(Cli, InfeasibleDerivedInitialStateStopsAfterTheRandomRollouts) {
  std::string text = slurp(kTinyCars);
  const std::string literals = "literals = [{ dim = 0, outside = [-1.0, 1.0] }, { dim = 2, outside = [-1.0, 1.0] }]";
  ASSERT_NE(text.find(literals), std::string::npos);
  text.replace(text.find(literals), literals.size(), "literals = [{ dim = 2, at_least = 100.0 }]");
  write(path("far.toml"), text);
  const CliResult result = cli({"train", "far.toml", "--out", "far", "--quiet"});
  EXPECT_EXIT_CODE(result, 4);
  const std::string message =
      "far.toml: infeasible task: initial_state (mean: the first state of the random rollouts, or of the log; "
      "covariance: the default "
      "0.1 I in normalised coordinates) alone carries a total risk of 1";
  EXPECT_TRUE(contains(result.err, message)) << result.err;
  EXPECT_TRUE(contains(result.err, "safety.clause[0] literal {dim = 2, at_least = 100}, probability 1")) << result.err;
  const nlohmann::json run = nlohmann::json::parse(slurp(path("far/run.json")));
  EXPECT_EQ(run["status"], "infeasible");
  EXPECT_TRUE(contains(run["stop_reason"].get<std::string>(), message)) << run["stop_reason"];
  EXPECT_TRUE(run["iterations"].empty());
  EXPECT_EQ(run["summary"]["episodes"], 2);  // the random rollouts only
  EXPECT_TRUE(contains(slurp(path("far/train.log")), message));
  EXPECT_FALSE(fs::exists(path("far/policy.blob")));
  EXPECT_FALSE(fs::exists(path("far/rollout.svg")));  // no policy ran

  // From logged data the default m_init is the first logged state: checked before the model fit.
  const CliResult offline = cli({"train", "far.toml", "--from-log", "run/data.csv", "--out", "far-offline", "--quiet"});
  EXPECT_EXIT_CODE(offline, 4);
  EXPECT_TRUE(
      contains(offline.err, "far.toml: infeasible task: initial_state (mean: the first state of the random rollouts"))
      << offline.err;
  EXPECT_TRUE(contains(slurp(path("far-offline/train.log")), "safety.clause[0] literal {dim = 2, at_least = 100}"));
  EXPECT_FALSE(fs::exists(path("far-offline/policy.json")));
}

TEST_F(Cli, TasksCheckPrintsTheInitialRisk) {
  const CliResult infeasible = cli({"tasks", "--check", kInfeasibleBas});
  EXPECT_EXIT_CODE(infeasible, 4);
  EXPECT_TRUE(contains(infeasible.out, "initial_state: initial risk 0.1318: INFEASIBLE")) << infeasible.out;
  EXPECT_TRUE(contains(infeasible.out,
                       "  safety.clause[0] fails with probability 0.1318\n"
                       "    literal {dim = 1, at_most = 20.5} fails with probability 0.1318"))
      << infeasible.out;
  EXPECT_TRUE(contains(infeasible.err, "infeasible task: initial_state alone")) << infeasible.err;

  // The reset's real spread passes; an extra distribution with the old spread still blocks.
  std::string text = slurp(kInfeasibleBas);
  text.replace(text.find("covariance = 0.2"), 16,
               "covariance = 0.0001\n[[initial_state.extra]]\nmean = [15.0, 20.0, 18.0, 18.0, 18.0, 18.0, 18.0]\n"
               "covariance = 0.2");
  write(path("extra.toml"), text);
  const CliResult extra = cli({"tasks", "--check", "extra.toml"});
  EXPECT_EXIT_CODE(extra, 4);
  EXPECT_TRUE(contains(extra.out, "initial_state: initial risk 0: feasible")) << extra.out;
  EXPECT_TRUE(contains(extra.out, "initial_state.extra[0]: initial risk 0.1318: INFEASIBLE")) << extra.out;
  EXPECT_TRUE(contains(extra.err, "infeasible task: initial_state.extra[0] alone carries a total risk of 0.1318"))
      << extra.err;
  EXPECT_TRUE(contains(extra.err, "initial_state.extra[0].covariance")) << extra.err;
  const CliResult trained = cli({"train", "extra.toml", "--out", "extra-run"});
  EXPECT_EXIT_CODE(trained, 4);
  EXPECT_TRUE(contains(trained.err, "initial_state.extra[0] alone")) << trained.err;

  text.replace(text.find("covariance = 0.2"), 16, "covariance = 0.0001");
  write(path("feasible.toml"), text);
  const CliResult feasible = cli({"tasks", "--check", "feasible.toml"});
  EXPECT_EXIT_CODE(feasible, 0);
  EXPECT_TRUE(contains(feasible.out, "initial_state.extra[0]: initial risk 0: feasible")) << feasible.out;

  const CliResult derived = cli({"tasks", "--check", kTinyCars});
  EXPECT_EXIT_CODE(derived, 0);
  EXPECT_TRUE(
      contains(derived.out, "initial_state: needs the random rollouts (the task gives no mean and no covariance)"))
      << derived.out;
  const CliResult pilco = cli({"tasks", "--check", kTinyPendulum});
  EXPECT_EXIT_CODE(pilco, 0);
  EXPECT_TRUE(contains(pilco.out, "no safe set: nothing to check")) << pilco.out;
  EXPECT_EXIT_CODE(cli({"tasks", "--check", "no-such.toml"}), 3);
}

TEST_F(Cli, BadBlobsAndMismatchedTasks) {
  EXPECT_EXIT_CODE(cli({"inspect", "missing.blob"}), 3);
  EXPECT_EXIT_CODE(cli({"inspect", "run"}), 3);  // a directory
  std::string bytes = slurp(path("run/policy.blob"));
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  write(path("corrupt.blob"), bytes);
  const CliResult corrupt = cli({"inspect", "corrupt.blob"});
  EXPECT_EXIT_CODE(corrupt, 5);
  EXPECT_TRUE(contains(corrupt.err, "corrupt.blob: not a valid policy blob: crc_mismatch")) << corrupt.err;
  EXPECT_EXIT_CODE(cli({"eval", "corrupt.blob", "--task", kTinyPendulum}), 5);
  write(path("empty.blob"), "");
  EXPECT_EXIT_CODE(cli({"inspect", "empty.blob"}), 5);
  write(path("truncated.blob"), slurp(path("run/policy.blob")).substr(0, 60));
  EXPECT_EXIT_CODE(cli({"inspect", "truncated.blob"}), 5);

  const CliResult mismatch = cli({"eval", "run/policy.blob", "--task", "bas"});
  EXPECT_EXIT_CODE(mismatch, 6);
  EXPECT_TRUE(contains(mismatch.err, "blob has state dim 4 and action dim 1, but task 'bas' has 7 and 1"))
      << mismatch.err;
  EXPECT_EXIT_CODE(cli({"export", "no-such-run"}), 3);
}

// The suite's simulated run's data.csv is a plant log: train on it offline, export, inspect.
TEST_F(Cli, TrainFromLoggedData) {
  const CliResult trained = cli({"train", kTinyPendulum, "--from-log", "run/data.csv", "--out", "offline"});
  ASSERT_EQ(trained.exit_code, 0) << trained.out << trained.err;
  // Progress and the log speak of attempts on the data, not of iterations with rollouts.
  EXPECT_TRUE(contains(trained.err, "attempt 1/")) << trained.err;
  EXPECT_FALSE(contains(trained.err, "iteration")) << trained.err;
  EXPECT_TRUE(contains(slurp(path("offline/train.log")), " on logged data,")) << slurp(path("offline/train.log"));
  const nlohmann::json run = nlohmann::json::parse(slurp(path("offline/run.json")));
  const nlohmann::json simulated = nlohmann::json::parse(slurp(path("run/run.json")));
  EXPECT_EQ(run.at("data_source").at("from_log"), "run/data.csv");
  EXPECT_EQ(run.at("summary").at("episodes"), simulated.at("summary").at("episodes"));
  EXPECT_TRUE(run.at("summary").at("final_return").is_null());  // nothing ran on a system
  ASSERT_FALSE(run.at("iterations").empty());
  EXPECT_TRUE(run.at("summary").at("predicted_risk").is_number());
  EXPECT_EQ(slurp(path("offline/data.csv")).substr(0, 200), slurp(path("run/data.csv")).substr(0, 200));
  EXPECT_EXIT_CODE(cli({"export", "offline", "--out", "offline.blob"}), 0);
  EXPECT_EXIT_CODE(cli({"inspect", "offline.blob"}), 0);
}

TEST_F(Cli, TrainFromLogRejectsBadData) {
  const CliResult missing = cli({"train", kTinyPendulum, "--from-log", "no-such.csv", "--out", "bad1", "--quiet"});
  EXPECT_EXIT_CODE(missing, 3);
  EXPECT_TRUE(contains(missing.err, "no-such.csv")) << missing.err;

  write(path("two-states.csv"), "episode,x0,x1,u0,xn0,xn1\n0,1,2,3,4,5\n0,4,5,1,2,3\n");
  const CliResult mismatch = cli({"train", kTinyPendulum, "--from-log", "two-states.csv", "--out", "bad2", "--quiet"});
  EXPECT_EXIT_CODE(mismatch, 6);
  EXPECT_TRUE(contains(mismatch.err, "two-states.csv: 2 state and 1 action columns, the task's plant has 4 and 1"))
      << mismatch.err;

  write(path("nan.csv"), "episode,x0,x1,x2,x3,u0,xn0,xn1,xn2,xn3\n0,0,0,0,0,1,0,0,0,0\n0,0,0,nan,0,1,0,0,0,0\n");
  const CliResult nan = cli({"train", kTinyPendulum, "--from-log", "nan.csv", "--out", "bad3", "--quiet"});
  EXPECT_EXIT_CODE(nan, 3);
  EXPECT_TRUE(contains(nan.err, "nan.csv:3: column 'x2'")) << nan.err;
  for (const char* dir : {"bad1", "bad2", "bad3"}) EXPECT_FALSE(fs::exists(path(dir))) << dir;
}

TEST_F(Cli, UnwritableOutputDirectory) {
  write(path("a-file"), "not a directory");
  const CliResult result = cli({"train", kTinyPendulum, "--out", "a-file/run"});
  EXPECT_EXIT_CODE(result, 7);
  EXPECT_TRUE(contains(result.err, "a-file/run")) << result.err;
  const CliResult existing = cli({"train", kTinyPendulum, "--out", "run"});
  EXPECT_EXIT_CODE(existing, 7);
  EXPECT_TRUE(contains(existing.err, "already holds a run")) << existing.err;
  EXPECT_EXIT_CODE(cli({"export", "run", "--out", "a-file/x.blob"}), 7);
}

// Needs the Cortex-M4F PIL firmware, which the cortex-m4f preset builds (.ci/test builds it
// before host-asan, .ci/demo before its PIL step); skipped in a host-only build tree (fails in CI).
TEST_F(Cli, PilAgreesWithTheHostEvaluation) {
  if (!fs::exists(SAFEPILCO_CLI_PIL_FIRMWARE)) SKIP_UNLESS_CI() << "no PIL firmware at " << SAFEPILCO_CLI_PIL_FIRMWARE;
  const CliResult result = cli({"pil", "--task", kTinyPendulum, "--blob", "run/policy.blob", "--board", "mps2-an386"});
  EXPECT_EXIT_CODE(result, 0);
  EXPECT_TRUE(contains(result.out, "device and host agree")) << result.out;
  EXPECT_TRUE(contains(result.out, "instructions per control step")) << result.out;
  EXPECT_EXIT_CODE(cli({"pil", "--task", "bas", "--blob", "run/policy.blob"}), 6);
  EXPECT_EXIT_CODE(cli({"pil", "--blob", "run/policy.blob", "--board", "no-such-board"}), 2);
  // The predictive gate on the device, against the host's (every step judged, same verdicts);
  // the netduinoplus2 image has no room for it.
  ASSERT_EQ(cli({"export", "run", "--out", "pil-gated.blob", "--gate-model-points", "8"}).exit_code, 0);
  const CliResult gated = cli({"pil", "--task", kTinyPendulum, "--blob", "pil-gated.blob", "--episodes", "2", "--gate",
                               "predictive-shrink", "--fallback-action", "0.5"});
  EXPECT_EXIT_CODE(gated, 0);
  EXPECT_TRUE(contains(gated.out, "device and host agree")) << gated.out;
  EXPECT_TRUE(contains(gated.out, "predictive gate: host 0 fallbacks and 0 shrunk actions, device 0 and 0"))
      << gated.out;
  const CliResult no_room = cli({"pil", "--task", kTinyPendulum, "--blob", "pil-gated.blob", "--episodes", "1",
                                 "--gate", "predictive", "--board", "netduinoplus2"});
  EXPECT_EXIT_CODE(no_room, 9);
  EXPECT_TRUE(contains(no_room.err, "has no predictive gate")) << no_room.err;
  EXPECT_EXIT_CODE(cli({"pil", "--task", kTinyPendulum, "--blob", "run/policy.blob", "--gate", "predictive"}), 2);
}

TEST_F(Cli, InterruptedRunLeavesNoBlobAndResumesToTheSameResult) {
  if (!stop_and_resume("interrupted", SIGINT, "resumable with --resume"))
    SKIP_UNLESS_CI() << "the run finished before the signal arrived";
  EXPECT_EXIT_CODE(cli({"train", "--resume", "--out", "interrupted"}), 0);  // already complete
}

}  // namespace
}  // namespace safepilco::cli
