// Task files: every built-in parses with the paper's values; every kind of bad input gets an
// error that names the source, the line and the key.
#include <gtest/gtest.h>

#include <string>

#include "safepilco/cli/builtin_tasks.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/cli/task_overrides.h"

namespace safepilco::cli {
namespace {

const char* const kMinimal = R"(name = "t"
[env]
id = "inverted-pendulum"
state_dim = 4
action_dim = 1
[rollouts]
J = 2
N = 3
horizon = 10
[controller]
type = "rbf"
basis_functions = 5
max_action = [1.0]
[initial_state]
covariance = 0.1
[reward]
kind = "exponential"
target = [0, 0, 0, 0]
weights = 1.0
[policy_optimiser]
maxiter = 10
)";

// Parses `text`, expecting CliError(kInvalidTask); returns the message.
std::string parse_error(const std::string& text) {
  try {
    parse_task_file(text, "t.toml");
  } catch (const CliError& error) {
    EXPECT_EQ(error.code(), ExitCode::kInvalidTask);
    return error.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(TaskFile, MinimalFileParses) {
  const TaskFile file = parse_task_file(kMinimal, "t.toml");
  EXPECT_EQ(file.config.name, "t");
  EXPECT_EQ(file.config.J, 2);
  EXPECT_EQ(file.config.N, 3);
  EXPECT_EQ(file.config.horizon, 10);
  EXPECT_EQ(file.config.subs, 1);
  EXPECT_EQ(file.config.basis_functions, 5);
  EXPECT_TRUE(file.config.S_init.isApprox(0.1 * Eigen::MatrixXd::Identity(4, 4)));
  EXPECT_EQ(file.config.m_init.size(), 0);  // first data state
  EXPECT_EQ(file.config.mode, learn::Mode::kPilco);
  EXPECT_EQ(file.config.constraints.count, 0);
}

TEST(TaskFile, PolicySearchStart) {
  EXPECT_EQ(parse_task_file(kMinimal, "t.toml").config.policy_start, learn::PolicyStart::kLast);
  const std::string best = replace(kMinimal, "maxiter = 10", "maxiter = 10\nstart = \"best\"");
  EXPECT_EQ(parse_task_file(best, "t.toml").config.policy_start, learn::PolicyStart::kBestExecuted);
  const std::string last = replace(kMinimal, "maxiter = 10", "maxiter = 10\nstart = \"last\"");
  EXPECT_EQ(parse_task_file(last, "t.toml").config.policy_start, learn::PolicyStart::kLast);
  const std::string message = parse_error(replace(kMinimal, "maxiter = 10", "maxiter = 10\nstart = \"first\""));
  EXPECT_NE(message.find("start"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown start 'first' (last or best)"), std::string::npos) << message;
  // As an override, the way a sweep passes it to every cell.
  EXPECT_EQ(override_task(parse_task_file(kMinimal, "t.toml"), {"policy_optimiser.start=best"}).config.policy_start,
            learn::PolicyStart::kBestExecuted);
}

TEST(TaskFile, EveryBuiltinParsesWithTheScriptValues) {
  ASSERT_EQ(builtin_tasks().size(), 8u);
  for (const BuiltinTask& task : builtin_tasks()) {
    const TaskFile file = parse_task_file(task.toml, std::string(task.name));
    EXPECT_EQ(file.config.name, task.name);
    EXPECT_EQ(file.config.env, task.name);
  }
  const TaskFile cars = load_task("safe-cars");
  EXPECT_EQ(cars.config.mode, learn::Mode::kSafePilco);
  EXPECT_EQ(cars.config.J, 5);
  EXPECT_EQ(cars.config.N, 8);
  EXPECT_EQ(cars.config.horizon, 25);
  EXPECT_EQ(cars.config.basis_functions, 40);
  EXPECT_DOUBLE_EQ(cars.config.epsilon, 0.05);
  EXPECT_DOUBLE_EQ(cars.config.xi0, 300.0);
  EXPECT_EQ(cars.config.policy_maxiter, 20);
  EXPECT_EQ(cars.config.policy_restarts, 5);
  ASSERT_EQ(cars.config.constraints.count, 1);
  EXPECT_EQ(cars.config.constraints.clauses[0].count, 2);
  EXPECT_EQ(cars.config.constraints.clauses[0].literals[1].dim, 2);
  EXPECT_EQ(cars.config.constraints.clauses[0].literals[1].relation, Relation::kOutside);

  const TaskFile bas = load_task("bas");
  EXPECT_EQ(bas.config.controller, learn::ControllerKind::kLinear);
  EXPECT_EQ(bas.config.horizon, 48);
  EXPECT_EQ(bas.config.constraints.clauses[0].literals[0].relation, Relation::kAtMost);
  EXPECT_FLOAT_EQ(bas.config.constraints.clauses[0].literals[0].hi, 20.5f);
  // Stated differences from the script (bas.toml): the noise trained, not fixed at 0.2, and
  // carried by the prediction.
  EXPECT_FALSE(bas.config.fixed_noise.has_value());
  EXPECT_TRUE(bas.config.predict_with_noise);
  EXPECT_FALSE(load_task("safe-cars").config.predict_with_noise);  // PILCO's propagation by default

  // §10.3: where Table 3 and the scripts disagree, the scripts' values.
  const TaskFile swimmer = load_task("swimmer");
  EXPECT_EQ(swimmer.config.J, 10);
  EXPECT_EQ(swimmer.config.N, 15);
  EXPECT_EQ(swimmer.config.policy_maxiter, 120);
  EXPECT_EQ(swimmer.config.reward.kind, learn::RewardKind::kCombined);
  EXPECT_EQ(swimmer.config.reward.parts.size(), 5u);
  EXPECT_EQ(load_task("double-pendulum").config.policy_maxiter, 100);
  EXPECT_TRUE(load_task("double-pendulum").config.S_init.isApprox(0.005 * Eigen::MatrixXd::Identity(6, 6)));
  EXPECT_EQ(load_task("mountain-car").config.policy_maxiter, 50);
  const TaskFile swingup = load_task("pendulum-swingup");
  EXPECT_TRUE(swingup.config.S_init.diagonal().isApprox(Eigen::Vector3d(0.01, 0.05, 0.01)));

  // The script's normalised S_init and W carry over unchanged (scales = "normalised").
  const TaskFile car = load_task("mountain-car");
  EXPECT_TRUE(car.config.initial_cov_normalised);
  EXPECT_TRUE(car.config.S_init.isApprox(0.5 * Eigen::MatrixXd::Identity(2, 2)));
  EXPECT_TRUE(car.config.reward.weights_normalised);
  EXPECT_TRUE(car.config.reward.weights.diagonal().isApprox(Eigen::Vector2d(0.5, 0.1)));
  EXPECT_TRUE(car.config.reward.target.isApprox(Eigen::Vector2d(0.5, 0.0)));
  // The safe tasks plan from their plant's reset distribution (docs/environments-notes.md).
  EXPECT_TRUE(cars.config.m_init.isApprox(Eigen::Vector4d(-6.0, 1.0, -5.0, 1.0)));
  EXPECT_TRUE(cars.config.S_init.isApprox(0.0009 * Eigen::MatrixXd::Identity(4, 4)));
  EXPECT_TRUE(bas.config.S_init.isApprox(0.0001 * Eigen::MatrixXd::Identity(7, 7)));
  const TaskFile safe_swimmer = load_task("safe-swimmer");
  EXPECT_EQ(safe_swimmer.config.random_rollout_length, 25);
  EXPECT_DOUBLE_EQ(safe_swimmer.config.xi_relax_fraction, 0.1);
}

TEST(TaskFile, ScalesMustBeRawOrNormalised) {
  const std::string message = parse_error(replace(kMinimal, "covariance = 0.1", "scales = \"std\"\ncovariance = 0.1"));
  EXPECT_NE(message.find("initial_state.scales: unknown scales 'std'"), std::string::npos) << message;
  const std::string uncovered = parse_error(replace(kMinimal, "covariance = 0.1", "scales = \"normalised\""));
  EXPECT_NE(uncovered.find("covariance, which is not given"), std::string::npos) << uncovered;
}

TEST(TaskOverrides, SetChangesValuesAndTheTaskIsValidatedAgain) {
  const TaskFile base = parse_task_file(kMinimal, "t.toml");
  const TaskFile changed =
      override_task(base, {"rollouts.N=1", "rollouts.random_length=4", "initial_state.covariance=[0.1, 0.2, 0.3, 0.4]",
                           "controller.basis_functions=7", "evaluation.runs=2"});
  EXPECT_EQ(changed.config.N, 1);
  EXPECT_EQ(changed.config.random_rollout_length, 4);
  EXPECT_TRUE(changed.config.S_init.diagonal().isApprox(Eigen::Vector4d(0.1, 0.2, 0.3, 0.4)));
  EXPECT_EQ(changed.config.basis_functions, 7);
  EXPECT_EQ(changed.config.eval_runs, 2);
  EXPECT_EQ(changed.source,
            "t.toml with --set rollouts.N=1 --set rollouts.random_length=4 --set "
            "initial_state.covariance=[0.1, 0.2, 0.3, 0.4] --set controller.basis_functions=7 --set evaluation.runs=2");
  // The text a run directory keeps parses to the same task, and names what was overridden.
  EXPECT_EQ(changed.text.rfind("# t.toml with --set rollouts.N=1", 0), 0u) << changed.text;
  EXPECT_EQ(parse_task_file(changed.text, "task.toml").config.N, 1);
  // No overrides: the task itself, text included.
  EXPECT_EQ(override_task(base, {}).text, base.text);
}

TEST(TaskOverrides, BadOverridesAreUsageErrorsAndBadValuesTaskErrors) {
  const TaskFile base = parse_task_file(kMinimal, "t.toml");
  auto code_and_message = [&](const std::string& set) -> std::pair<ExitCode, std::string> {
    try {
      override_task(base, {set});
    } catch (const CliError& error) {
      return {error.code(), error.what()};
    }
    ADD_FAILURE() << "no error for --set " << set;
    return {ExitCode::kOk, ""};
  };
  for (const char* set :
       {"rollouts.N", "=2", "rollouts..N=2", "rollouts.=2", "rollouts.N=[1,", "name.x=1", "rollouts=3"}) {
    const auto [code, message] = code_and_message(set);
    EXPECT_EQ(code, ExitCode::kUsage) << set;
    EXPECT_NE(message.find(std::string("--set ") + set), std::string::npos) << message;
  }
  // A well-formed override with a wrong value fails like the same value written in the file.
  const auto [code, message] = code_and_message("rollouts.N=\"three\"");
  EXPECT_EQ(code, ExitCode::kInvalidTask);
  EXPECT_NE(message.find("rollouts.N: expected an integer"), std::string::npos) << message;
  const auto [typo_code, typo] = code_and_message("rollouts.NN=3");
  EXPECT_EQ(typo_code, ExitCode::kInvalidTask);
  EXPECT_NE(typo.find("rollouts.NN: unknown key"), std::string::npos) << typo;
}

TEST(TaskFile, MalformedTomlNamesTheLine) {
  const std::string message = parse_error(replace(kMinimal, "J = 2", "J = = 2"));
  EXPECT_NE(message.find("t.toml:7:"), std::string::npos) << message;
  EXPECT_NE(message.find("malformed TOML"), std::string::npos) << message;
}

TEST(TaskFile, UnknownKeyNamesKeyAndLine) {
  const std::string message = parse_error(replace(kMinimal, "N = 3", "N = 3\nhorizn = 4"));
  EXPECT_NE(message.find("t.toml:9: rollouts.horizn: unknown key"), std::string::npos) << message;
  EXPECT_NE(parse_error(std::string(kMinimal) + "colour = \"red\"\n").find("colour: unknown key"), std::string::npos);
}

TEST(TaskFile, WrongTypeNamesKeyAndLine) {
  const std::string message = parse_error(replace(kMinimal, "J = 2", "J = \"two\""));
  EXPECT_NE(message.find("t.toml:7: rollouts.J: expected an integer, got a string"), std::string::npos) << message;
  const std::string vector_message = parse_error(replace(kMinimal, "max_action = [1.0]", "max_action = [true]"));
  EXPECT_NE(vector_message.find("controller.max_action: element 0"), std::string::npos) << vector_message;
}

TEST(TaskFile, OutOfRangeNamesKeyAndLine) {
  const std::string message = parse_error(replace(kMinimal, "N = 3", "N = 0"));
  EXPECT_NE(message.find("t.toml:8: rollouts.N: value 0 out of range"), std::string::npos) << message;
  EXPECT_NE(
      parse_error(replace(kMinimal, "basis_functions = 5", "basis_functions = 41")).find("controller.basis_functions"),
      std::string::npos);
  EXPECT_NE(parse_error(replace(kMinimal, "max_action = [1.0]", "max_action = [-1.0]")).find("controller.max_action"),
            std::string::npos);
  EXPECT_NE(parse_error(replace(kMinimal, "state_dim = 4", "state_dim = 400")).find("env.state_dim"),
            std::string::npos);
}

TEST(TaskFile, MissingKeyAndWrongSizes) {
  EXPECT_NE(parse_error(replace(kMinimal, "horizon = 10\n", "")).find("rollouts.horizon: missing required key"),
            std::string::npos);
  EXPECT_NE(parse_error(replace(kMinimal, "target = [0, 0, 0, 0]", "target = [0, 0]"))
                .find("reward.target: expected 4 numbers"),
            std::string::npos);
  EXPECT_NE(parse_error(replace(kMinimal, "covariance = 0.1",
                                "covariance = [[1, 2, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"))
                .find("not symmetric"),
            std::string::npos);
  EXPECT_NE(
      parse_error(replace(kMinimal, "covariance = 0.1", "covariance = [1, -1, 1, 1]")).find("positive semi-definite"),
      std::string::npos);
}

TEST(TaskFile, SafetyClauses) {
  const std::string safe = replace(kMinimal, "name = \"t\"", "name = \"t\"\nmode = \"safe-pilco\"") +
                           "[safety]\nepsilon = 0.1\nxi0 = 5\n[[safety.clause]]\n"
                           "literals = [{ dim = 1, inside = [-0.2, 0.2] }, { dim = 0, at_least = 0.5 }]\n";
  const TaskFile file = parse_task_file(safe, "t.toml");
  ASSERT_EQ(file.config.constraints.count, 1);
  EXPECT_EQ(file.config.constraints.clauses[0].literals[0].relation, Relation::kInside);
  EXPECT_FLOAT_EQ(file.config.constraints.clauses[0].literals[0].lo, -0.2f);
  EXPECT_EQ(file.config.constraints.clauses[0].literals[1].relation, Relation::kAtLeast);
  EXPECT_FLOAT_EQ(file.config.constraints.clauses[0].literals[1].lo, 0.5f);
  EXPECT_NE(
      parse_error(replace(safe, "dim = 1,", "dim = 4,")).find("safety.clause[0].literals[0].dim: value 4 out of range"),
      std::string::npos);
  EXPECT_NE(parse_error(replace(safe, "inside = [-0.2, 0.2]", "inside = [0.2, -0.2]")).find("lo <= hi"),
            std::string::npos);
  EXPECT_NE(parse_error(replace(safe, "inside = [-0.2, 0.2]", "inside = [-0.2, 0.2], at_most = 1")).find("exactly one"),
            std::string::npos);
  EXPECT_NE(parse_error(replace(safe, "epsilon = 0.1", "epsilon = 1.5")).find("safety.epsilon"), std::string::npos);
  EXPECT_NE(parse_error(replace(kMinimal, "name = \"t\"", "name = \"t\"\nmode = \"safe-pilco\""))
                .find("needs a [safety] table"),
            std::string::npos);
  // A safe rollout stops at the horizon: the safety check certifies nothing after it.
  const std::string longer = parse_error(replace(safe, "horizon = 10", "horizon = 10\nlength = 11"));
  EXPECT_NE(longer.find("t.toml: task: rollout length must not exceed the horizon in safe-pilco mode"),
            std::string::npos)
      << longer;
  EXPECT_EQ(
      parse_task_file(replace(kMinimal, "horizon = 10", "horizon = 10\nlength = 11"), "t.toml").config.rollout_length,
      11);  // plain PILCO certifies nothing
}

TEST(TaskFile, MissingFileIsAnInputError) {
  try {
    load_task("/nonexistent/task.toml");
    FAIL();
  } catch (const CliError& error) {
    EXPECT_EQ(error.code(), ExitCode::kInputFile);
    EXPECT_NE(std::string(error.what()).find("/nonexistent/task.toml"), std::string::npos);
  }
  try {
    load_task("no-such-task");
    FAIL();
  } catch (const CliError& error) {
    EXPECT_EQ(error.code(), ExitCode::kInputFile);
    EXPECT_NE(std::string(error.what()).find("neither a built-in task"), std::string::npos);
  }
}

}  // namespace
}  // namespace safepilco::cli
