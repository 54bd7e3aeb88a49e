#include "safepilco/cli/task_file.h"

#include <cmath>
#include <fmt/format.h>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/builtin_tasks.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/blob_layout.h"
#include "safepilco/config.h"
#include "safepilco/learn/trainer.h"
#include "toml_reader.h"

namespace safepilco::cli {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr long long kMaxCount = 1000000;

void check_symmetric_psd(const TomlReader& reader, const std::string& key, const Eigen::MatrixXd& m) {
  if (!m.isApprox(m.transpose(), 1e-12)) reader.fail(key, "matrix is not symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(m, Eigen::EigenvaluesOnly);
  if (solver.eigenvalues().minCoeff() < -1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff())) {
    reader.fail(key, "matrix is not positive semi-definite");
  }
}

learn::RewardKind reward_kind(const TomlReader& reader) {
  const std::string kind = reader.string("kind");
  if (kind == "exponential") return learn::RewardKind::kExponential;
  if (kind == "linear") return learn::RewardKind::kLinear;
  if (kind == "combined") return learn::RewardKind::kCombined;
  reader.fail("kind", "unknown reward kind '" + kind + "' (exponential, linear or combined)");
}

// `scales = "raw"` (default) or `"normalised"`: the units of covariances and weights (task.h).
bool normalised_scales(const TomlReader& reader) {
  const std::string scales = reader.optional_string("scales").value_or("raw");
  if (scales == "raw") return false;
  if (scales == "normalised") return true;
  reader.fail("scales", "unknown scales '" + scales + "' (raw or normalised)");
}

learn::RewardSpec parse_reward(const TomlReader& reader, int state_dim, bool allow_combined) {
  learn::RewardSpec reward;
  reward.kind = reward_kind(reader);
  if (reward.kind != learn::RewardKind::kCombined) reward.weights_normalised = normalised_scales(reader);
  switch (reward.kind) {
    case learn::RewardKind::kExponential:
      reward.target = reader.vector("target", state_dim);
      reward.weights = reader.square_matrix("weights", state_dim);
      check_symmetric_psd(reader, "weights", reward.weights);
      break;
    case learn::RewardKind::kLinear: reward.weights = reader.vector("weights", state_dim); break;
    case learn::RewardKind::kCombined: {
      if (!allow_combined) reader.fail("kind", "a combined reward cannot be nested in another");
      const std::size_t parts = reader.array_size("parts");
      if (parts == 0) reader.fail("kind", "a combined reward needs at least one [[reward.parts]] entry");
      for (std::size_t i = 0; i < parts; ++i) {
        const TomlReader part = reader.array_table("parts", i);
        reward.coefficients.push_back(part.number("coefficient", -kInf, kInf));
        reward.parts.push_back(parse_reward(part, state_dim, false));
        part.finish();
      }
      break;
    }
  }
  reader.finish();
  return reward;
}

Literal parse_literal(const TomlReader& reader, int state_dim) {
  Literal literal;
  literal.dim = static_cast<std::uint8_t>(reader.integer("dim", 0, state_dim - 1));
  int relations = 0;
  if (reader.has("inside") || reader.has("outside")) {
    const bool inside = reader.has("inside");
    const std::string key = inside ? "inside" : "outside";
    const Eigen::VectorXd bounds = reader.vector(key, 2);
    if (!(bounds(0) <= bounds(1))) reader.fail(key, "expected [lo, hi] with lo <= hi");
    literal.relation = inside ? Relation::kInside : Relation::kOutside;
    literal.lo = static_cast<float>(bounds(0));
    literal.hi = static_cast<float>(bounds(1));
    relations += static_cast<int>(reader.has("inside")) + static_cast<int>(reader.has("outside"));
  }
  if (reader.has("at_most")) {
    literal.relation = Relation::kAtMost;
    literal.hi = static_cast<float>(reader.number("at_most", -kInf, kInf));
    ++relations;
  }
  if (reader.has("at_least")) {
    literal.relation = Relation::kAtLeast;
    literal.lo = static_cast<float>(reader.number("at_least", -kInf, kInf));
    ++relations;
  }
  if (relations != 1) {
    reader.fail("dim", "a literal needs exactly one of inside, outside, at_most, at_least");
  }
  reader.finish();
  return literal;
}

SafeSet parse_safe_set(const TomlReader& safety, int state_dim) {
  SafeSet set;
  const std::size_t clauses = safety.array_size("clause");
  if (clauses > kMaxClauses) {
    safety.fail("clause",
                std::to_string(clauses) + " clauses, the runtime holds at most " + std::to_string(kMaxClauses));
  }
  for (std::size_t c = 0; c < clauses; ++c) {
    const TomlReader clause = safety.array_table("clause", c);
    const std::size_t literals = clause.array_size("literals");
    if (literals == 0 || literals > kMaxLiteralsPerClause) {
      clause.fail("literals", "a clause holds 1 to " + std::to_string(kMaxLiteralsPerClause) + " literals, got " +
                                  std::to_string(literals));
    }
    for (std::size_t l = 0; l < literals; ++l) {
      set.clauses[c].literals[l] = parse_literal(clause.array_table("literals", l), state_dim);
    }
    set.clauses[c].count = static_cast<std::uint8_t>(literals);
    clause.finish();
  }
  set.count = static_cast<std::uint8_t>(clauses);
  return set;
}

void parse_safety(const TomlReader& root, int state_dim, learn::TaskConfig& task) {
  const std::optional<TomlReader> safety = root.optional_table("safety");
  if (!safety) {
    if (task.mode == learn::Mode::kSafePilco) root.fail("mode", "mode \"safe-pilco\" needs a [safety] table");
    return;
  }
  task.epsilon = safety->number("epsilon", 0.0, 1.0);
  if (!(task.epsilon > 0.0 && task.epsilon < 1.0)) safety->fail("epsilon", "must lie strictly between 0 and 1");
  task.xi0 = safety->number("xi0", 0.0, kInf);
  if (!(task.xi0 > 0.0)) safety->fail("xi0", "must be > 0");
  task.xi_increase = safety->optional_number("xi_increase", 1.0, kInf).value_or(task.xi_increase);
  task.xi_decrease = safety->optional_number("xi_decrease", 0.0, 1.0).value_or(task.xi_decrease);
  task.xi_relax_fraction = safety->optional_number("xi_relax_fraction", 0.0, 1.0).value_or(task.xi_relax_fraction);
  task.constraints = parse_safe_set(*safety, state_dim);
  if (task.constraints.count == 0) safety->fail("epsilon", "[safety] needs at least one [[safety.clause]]");
  safety->finish();
}

void parse_rollouts(const TomlReader& r, learn::TaskConfig& task) {
  task.J = static_cast<int>(r.integer("J", 1, 10000));
  task.N = static_cast<int>(r.integer("N", 1, 10000));
  task.subs = static_cast<int>(r.integer_or("subs", 1, 1, 10000));
  task.horizon = static_cast<int>(r.integer("horizon", 1, 100000));
  task.rollout_length = static_cast<int>(r.integer_or("length", 0, 0, kMaxCount));
  task.random_rollout_length = static_cast<int>(r.integer_or("random_length", 0, 0, kMaxCount));
  task.data_kept_per_rollout = static_cast<int>(r.integer_or("data_kept", 0, 0, kMaxCount));
  r.finish();
}

void parse_controller(const TomlReader& r, int action_dim, learn::TaskConfig& task) {
  const std::string type = r.string("type");
  if (type == "rbf") {
    task.controller = learn::ControllerKind::kRbf;
    task.basis_functions = static_cast<int>(r.integer("basis_functions", 1, static_cast<long long>(kMaxBasis)));
  } else if (type == "linear") {
    task.controller = learn::ControllerKind::kLinear;
    task.basis_functions = 0;
  } else {
    r.fail("type", "unknown controller type '" + type + "' (rbf or linear)");
  }
  task.rbf_centres_from_initial_state = r.boolean_or("centres_from_initial_state", false);
  task.max_action = r.vector("max_action", action_dim);
  if (!(task.max_action.array() > 0.0).all()) r.fail("max_action", "every bound must be > 0");
  r.finish();
}

learn::InitialState parse_distribution(const TomlReader& r, int state_dim) {
  learn::InitialState state;
  state.mean = r.vector("mean", state_dim);
  state.cov = r.square_matrix("covariance", state_dim);
  check_symmetric_psd(r, "covariance", state.cov);
  r.finish();
  return state;
}

void parse_initial_state(const TomlReader& r, int state_dim, learn::TaskConfig& task) {
  // Without a mean planning starts from the first state of the random data; without a
  // covariance from 0.1 I in the planning coordinates (the reference's defaults).
  task.initial_cov_normalised = normalised_scales(r);
  if (task.initial_cov_normalised && !r.has("covariance") && r.array_size("extra") == 0) {
    r.fail("scales", "\"normalised\" applies to covariance, which is not given");
  }
  if (r.has("mean")) task.m_init = r.vector("mean", state_dim);
  if (r.has("covariance")) {
    task.S_init = r.square_matrix("covariance", state_dim);
    check_symmetric_psd(r, "covariance", task.S_init);
  }
  for (std::size_t i = 0; i < r.array_size("extra"); ++i) {
    task.extra_initial_states.push_back(parse_distribution(r.array_table("extra", i), state_dim));
  }
  r.finish();
}

void parse_model(const std::optional<TomlReader>& r, learn::TaskConfig& task) {
  if (!r) return;
  task.fixed_noise = r->optional_number("fixed_noise", 1e-12, kInf);
  task.inducing_points = static_cast<int>(r->integer_or("inducing_points", 0, 0, kMaxCount));
  task.normalise_states = r->boolean_or("normalise_states", false);
  task.predict_with_noise = r->boolean_or("predict_with_noise", false);
  task.model_maxiter = static_cast<int>(r->integer_or("maxiter", task.model_maxiter, 1, kMaxCount));
  task.model_restarts = static_cast<int>(r->integer_or("restarts", task.model_restarts, 0, 1000));
  r->finish();
}

void parse_policy_optimiser(const TomlReader& r, learn::TaskConfig& task) {
  task.policy_maxiter = static_cast<int>(r.integer("maxiter", 1, kMaxCount));
  task.policy_restarts = static_cast<int>(r.integer_or("restarts", 1, 1, 1000));
  task.policy_time_budget_s = r.optional_number("time_budget_s", 1e-3, kInf);
  const std::string start = r.optional_string("start").value_or("last");
  if (start == "last") {
    task.policy_start = learn::PolicyStart::kLast;
  } else if (start == "best") {
    task.policy_start = learn::PolicyStart::kBestExecuted;
  } else {
    r.fail("start", "unknown start '" + start + "' (last or best)");
  }
  r.finish();
}

void parse_evaluation(const std::optional<TomlReader>& r, learn::TaskConfig& task) {
  if (!r) return;
  task.eval_runs = static_cast<int>(r->integer_or("runs", task.eval_runs, 0, 100000));
  task.eval_length = static_cast<int>(r->integer_or("length", 0, 0, kMaxCount));
  r->finish();
}

learn::Mode parse_mode(const TomlReader& root) {
  const std::string mode = root.optional_string("mode").value_or("pilco");
  if (mode == "pilco") return learn::Mode::kPilco;
  if (mode == "safe-pilco") return learn::Mode::kSafePilco;
  root.fail("mode", "unknown mode '" + mode + "' (pilco or safe-pilco)");
}

// `text` for a message: control and non-ASCII bytes as \xNN, at most 40 characters shown.
std::string printable(const std::string& text) {
  std::string shown;
  for (const char c : text.substr(0, 40)) {
    const auto byte = static_cast<unsigned char>(c);
    shown += byte >= 0x20 && byte < 0x7f ? std::string(1, c) : fmt::format("\\x{:02x}", byte);
  }
  return text.size() > 40 ? shown + "..." : shown;
}

// A task name becomes a file name (runs/<name>-seed<S>) and the blob's task field.
void check_task_name(const TomlReader& root, const std::string& name) {
  constexpr std::size_t kMaxLength = blob::metadata::kTaskNameSize - 1;
  const bool charset =
      name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") == std::string::npos;
  if (name.empty() || name.size() > kMaxLength || name[0] == '.' || !charset) {
    root.fail("name", "'" + printable(name) + "' is not a task name: 1 to " + std::to_string(kMaxLength) +
                          " characters from A-Z a-z 0-9 . _ -, not starting with '.'");
  }
}

// [env] command and timeout_s: the child process of id = "external" (docs/external-env-protocol.md).
void parse_external_env(const TomlReader& env, const std::string& id, envs::EnvOptions& options) {
  if (id != "external") {
    for (const char* key : {"command", "timeout_s"}) {
      if (env.has(key)) env.fail(key, "only for id = \"external\"");
    }
    return;
  }
  const toml::array& command = env.array("command");
  if (command.empty()) env.fail("command", "expected the child's command line, e.g. [\"python3\", \"my_env.py\"]");
  for (const toml::node& word : command) {
    const toml::value<std::string>* text = word.as_string();
    if (text == nullptr) env.fail_at(word, "command", "expected an array of strings");
    options.command.push_back(text->get());
  }
  options.timeout_s = env.optional_number("timeout_s", 1e-3, 86400.0).value_or(options.timeout_s);
}

toml::table parse_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& error) {
    std::ostringstream out;
    out << source << ":" << error.source().begin.line << ": malformed TOML: " << error.description();
    throw CliError(ExitCode::kInvalidTask, out.str());
  }
}

}  // namespace

TaskFile parse_task_file(std::string_view text, const std::string& source) {
  const toml::table table = parse_toml(text, source);
  const TomlReader root(table, source);
  TaskFile file;
  file.source = source;
  file.text = std::string(text);
  learn::TaskConfig& task = file.config;

  task.name = root.string("name");
  check_task_name(root, task.name);
  file.description = root.optional_string("description").value_or("");
  const TomlReader env = root.table("env");
  task.env = env.string("id");
  file.state_dim = static_cast<int>(env.integer("state_dim", 1, static_cast<long long>(kMaxStateDim)));
  file.action_dim = static_cast<int>(env.integer("action_dim", 1, static_cast<long long>(kMaxActionDim)));
  if (const std::optional<TomlReader> params = env.optional_table("params")) {
    file.env_options.params = params->string_map();
  }
  parse_external_env(env, task.env, file.env_options);
  env.finish();
  task.mode = parse_mode(root);

  parse_rollouts(root.table("rollouts"), task);
  parse_controller(root.table("controller"), file.action_dim, task);
  parse_initial_state(root.table("initial_state"), file.state_dim, task);
  task.reward = parse_reward(root.table("reward"), file.state_dim, true);
  parse_safety(root, file.state_dim, task);
  parse_model(root.optional_table("model"), task);
  parse_policy_optimiser(root.table("policy_optimiser"), task);
  parse_evaluation(root.optional_table("evaluation"), task);
  root.finish();
  // The rules that relate several tables live with the trainer; apply them here too, so that
  // `tasks --check` and every loader refuse what `train` would.
  try {
    learn::validate_task(task, file.state_dim, file.action_dim);
  } catch (const std::invalid_argument& error) {
    throw CliError(ExitCode::kInvalidTask, source + ": " + error.what());
  }
  return file;
}

TaskFile load_task(const std::string& name_or_path) {
  if (const std::optional<std::string_view> builtin = builtin_task(name_or_path)) {
    return parse_task_file(*builtin, "built-in:" + name_or_path);
  }
  if (name_or_path.find('/') == std::string::npos && name_or_path.find(".toml") == std::string::npos) {
    if (!std::filesystem::exists(name_or_path)) {
      throw CliError(ExitCode::kInputFile,
                     "'" + name_or_path + "' is neither a built-in task (see `safepilco tasks`) nor a task file");
    }
  }
  return parse_task_file(read_file_bytes(name_or_path, "task file", input_limit::kTaskFile), name_or_path);
}

}  // namespace safepilco::cli
