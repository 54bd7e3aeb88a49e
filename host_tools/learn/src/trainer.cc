#include "safepilco/learn/trainer.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "episodes.h"
#include "model_fit.h"
#include "offline_training.h"
#include "safepilco/envs/random.h"
#include "safepilco/learn/initial_risk.h"
#include "safepilco/learn/objective.h"
#include "safepilco/learn/safety_schedule.h"
#include "safepilco/learn/policy_start.h"
#include "safepilco/optimiser/minimise.h"

namespace safepilco::learn {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Independent random streams (envs::derive_seed's `stream`).
enum Stream : std::uint64_t {
  kEnvReset = 1,
  kRandomActions = 2,
  kControllerInit = 3,
  kPolicyRestart = 4,
  kModelFit = 5,
};

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw std::invalid_argument("task: " + field + " " + what);
}

bool symmetric_psd(const Eigen::MatrixXd& S) {
  if (!S.allFinite() || !S.isApprox(S.transpose(), 1e-9)) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  return eig.info() == Eigen::Success && eig.eigenvalues().minCoeff() >= -1e-12 * std::max(1.0, S.norm());
}

int or_default(int value, int fallback) { return value > 0 ? value : fallback; }

// Policy runs optimised at the same time: one per thread when the runs fill the threads evenly,
// so that each evaluation runs whole on one thread: none of the pair loop's hand-offs and serial
// parts, which cost most at small n (the swimmer's first iteration, n = 150, gained 1.5x from a
// second thread, its last, n = 360, 1.8x); the run that lasts longer gets the other's thread once
// that one is done. Otherwise one after the other, each evaluation using every thread. The result
// is the same either way (optimiser::minimise).
int concurrent_policy_runs(int runs) {
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  return threads > 1 && runs % threads == 0 ? threads : 1;
#else
  (void)runs;
  return 1;
#endif
}

bool uses_normalised_weights(const RewardSpec& reward) {
  return reward.weights_normalised || std::any_of(reward.parts.begin(), reward.parts.end(),
                                                  [](const RewardSpec& p) { return uses_normalised_weights(p); });
}

// The transitions of one episode, the first `keep` of them (0 = all), appended under `episode`.
void append(envs::TransitionDataset& data, std::int64_t episode, const detail::EpisodeTransitions& t, int keep) {
  const Eigen::Index n = keep > 0 ? std::min<Eigen::Index>(keep, t.x.rows()) : t.x.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    data.add(episode, t.x.row(i).transpose(), t.u.row(i).transpose(), t.x_next.row(i).transpose());
}

// Mean and std of every state the random rollouts visited (std 0 counts as 1).
void normalisation_from(const std::vector<detail::EpisodeTransitions>& episodes, Eigen::VectorXd& mean,
                        Eigen::VectorXd& std) {
  Eigen::Index rows = 0, D = episodes.front().x.cols();
  for (const auto& e : episodes) rows += e.x.rows() + (e.x.rows() > 0 ? 1 : 0);
  Eigen::MatrixXd all(rows, D);
  Eigen::Index r = 0;
  for (const auto& e : episodes) {
    if (e.x.rows() == 0) continue;
    all.middleRows(r, e.x.rows()) = e.x;
    r += e.x.rows();
    all.row(r++) = e.x_next.row(e.x_next.rows() - 1);
  }
  mean = all.colwise().mean();
  std = ((all.rowwise() - mean.transpose()).array().square().colwise().sum() / std::max<Eigen::Index>(rows - 1, 1))
            .sqrt();
  for (Eigen::Index d = 0; d < D; ++d)
    if (!(std(d) > 1e-12)) std(d) = 1.0;
}

}  // namespace

const char* to_string(Phase phase) {
  switch (phase) {
    case Phase::kRandomRollouts: return "random rollouts";
    case Phase::kModelFit: return "model fit";
    case Phase::kPolicyOptimisation: return "policy optimisation";
    case Phase::kSafetyCheck: return "safety check";
    case Phase::kRollout: return "rollout";
    case Phase::kEvaluation: return "evaluation";
    case Phase::kDone: return "done";
  }
  return "unknown";
}

void validate_task(const TaskConfig& task, Eigen::Index D, Eigen::Index U) {
  require(task.J >= 1, "J", "must be at least 1 (the model needs data)");
  require(task.N >= 0, "N", "must not be negative");
  require(task.subs >= 1, "subs", "must be at least 1");
  require(task.horizon >= 1, "horizon", "must be at least 1");
  require(task.rollout_length >= 0 && task.random_rollout_length >= 0 && task.eval_length >= 0 &&
              task.data_kept_per_rollout >= 0,
          "rollout lengths", "must not be negative");
  require(task.max_action.size() == U, "max_action", "needs " + std::to_string(U) + " entries (the action dimension)");
  require(task.max_action.allFinite() && (task.max_action.array() > 0.0).all(), "max_action", "must be positive");
  if (task.controller == ControllerKind::kRbf)
    require(task.basis_functions >= 1 && task.basis_functions <= static_cast<int>(kMaxBasis), "basis_functions",
            "must be in [1, " + std::to_string(kMaxBasis) + "]");
  require(D <= static_cast<Eigen::Index>(kMaxStateDim), "env", "state dimension exceeds the device capacity");
  require(task.m_init.size() == 0 || (task.m_init.size() == D && task.m_init.allFinite()), "m_init",
          "must be empty or have " + std::to_string(D) + " finite entries");
  require(
      task.S_init.size() == 0 || (task.S_init.rows() == D && task.S_init.cols() == D && symmetric_psd(task.S_init)),
      "S_init",
      "must be empty or a symmetric positive semi-definite " + std::to_string(D) + "x" + std::to_string(D) + " matrix");
  for (const InitialState& s : task.extra_initial_states)
    require(s.mean.size() == D && s.mean.allFinite() && s.cov.rows() == D && s.cov.cols() == D && symmetric_psd(s.cov),
            "extra_initial_states", "need a finite mean and a symmetric PSD covariance of the state dimension");
  if (task.mode == Mode::kSafePilco) {
    require(task.constraints.count > 0, "constraints", "are required in safe-pilco mode");
    require(task.epsilon > 0.0 && task.epsilon < 1.0, "epsilon", "must lie in (0, 1)");
    require(task.xi0 > 0.0 && std::isfinite(task.xi0), "xi0", "must be positive");
    // The safety check certifies the planned horizon only; steps after it would run on the plant
    // with no certificate.
    require(or_default(task.rollout_length, task.horizon) <= task.horizon, "rollout length",
            "must not exceed the horizon in safe-pilco mode (the safety check certifies only the " +
                std::to_string(task.horizon) + " planned steps)");
  }
  require(task.policy_maxiter >= 1, "policy_maxiter", "must be at least 1");
  require(task.policy_restarts >= 1, "policy_restarts", "must be at least 1 (total runs)");
  require(!task.policy_time_budget_s || *task.policy_time_budget_s > 0.0, "policy_time_budget_s", "must be positive");
  require(task.model_maxiter >= 1, "model_maxiter", "must be at least 1");
  require(task.model_restarts >= 0, "model_restarts", "must not be negative");
  require(!task.fixed_noise || (*task.fixed_noise >= 0.0 && std::isfinite(*task.fixed_noise)), "fixed_noise",
          "must be a non-negative variance");
  require(task.inducing_points >= 0, "inducing_points", "must not be negative");
  require(task.eval_runs >= 0, "eval_runs", "must not be negative");
  make_planning_reward(task.reward, D);  // throws naming the reward field
  require(!task.initial_cov_normalised || task.normalise_states, "initial_state.scales",
          "\"normalised\" needs normalise_states (without it the planning units are the raw ones)");
  require(!uses_normalised_weights(task.reward) || task.normalise_states, "reward.scales",
          "\"normalised\" needs normalise_states (without it the planning units are the raw ones)");
  make_safe_region(task.constraints, static_cast<int>(D));  // throws naming the clause
}

namespace {

// The raw transitions of a dataset grouped by episode (in file order), with the episode ids.
std::vector<detail::EpisodeTransitions> split_episodes(const envs::TransitionDataset& data,
                                                       std::vector<std::int64_t>& ids) {
  std::vector<detail::EpisodeTransitions> episodes;
  Eigen::Index first = 0;
  while (first < data.size()) {
    Eigen::Index end = first;
    while (end < data.size() && data[end].episode == data[first].episode) ++end;
    detail::EpisodeTransitions e;
    e.x.resize(end - first, data.state_dim());
    e.u.resize(end - first, data.action_dim());
    e.x_next.resize(end - first, data.state_dim());
    for (Eigen::Index i = first; i < end; ++i) {
      e.x.row(i - first) = data[i].x.transpose();
      e.u.row(i - first) = data[i].u.transpose();
      e.x_next.row(i - first) = data[i].x_next.transpose();
    }
    ids.push_back(data[first].episode);
    episodes.push_back(std::move(e));
    first = end;
  }
  return episodes;
}

class Trainer {
 public:
  Trainer(const TaskConfig& task, envs::Env& env, const RunOptions& options)
      : task_(task), env_(&env), options_(options) {
    D_ = env.observation_space().dim();
    U_ = env.action_space().dim();
    validate_task(task, D_, U_);
    const envs::Box actions = env.action_space();
    exploration_ = actions.bounded() ? actions : envs::Box{-task.max_action, task.max_action};
  }

  // Without a system: only run_offline() is available.
  Trainer(const TaskConfig& task, Eigen::Index state_dim, Eigen::Index action_dim, const RunOptions& options)
      : task_(task), env_(nullptr), options_(options), D_(state_dim), U_(action_dim) {
    validate_task(task, D_, U_);
  }

  // One learning iteration on logged raw data instead of the random rollouts: nothing runs on a
  // system, so a blocked policy is re-optimised (xi <- schedule's increase) up to `max_attempts`
  // times; every attempt is one entry of the log.
  RunResult run_offline(const envs::TransitionDataset& raw, int max_attempts) {
    state_ = TrainingState{};
    state_.task_name = task_.name;
    state_.seed = options_.seed;
    state_.xi = task_.xi0;
    std::vector<std::int64_t> ids;
    std::vector<detail::EpisodeTransitions> episodes = split_episodes(raw, ids);
    state_.episodes_started = static_cast<std::int64_t>(episodes.size());
    start_from(episodes, ids);
    check_initial_risk();
    for (int attempt = 1; attempt <= max_attempts; ++attempt) {
      const auto start = Clock::now();
      IterationLog& log = plan_and_check(attempt, max_attempts);
      log.seconds = seconds_since(start);
      state_.iterations_done = attempt;
      if (log.verdict == IterationVerdict::kBlocked)
        ++state_.blocked_episodes;
      else
        break;  // certified for the system, though it has not run there (accepted_params stays empty)
    }
    progress({Phase::kDone, state_.iterations_done, max_attempts, 0, 0, 0.0, 0});
    return result();
  }

  RunResult run() {
    if (options_.resume) {
      state_ = *options_.resume;
      check_resume_state();
      prepare_planning();
      envs::Rng rng(seed(kControllerInit, 0));
      controller_ = make_controller(task_, D_, rng, centre_distribution());
      controller_->set_params(state_.policy_params);
    } else {
      random_rollouts();
    }
    check_initial_risk();
    for (int it = state_.iterations_done + 1; it <= task_.N; ++it) iteration(it);
    progress({Phase::kDone, task_.N, task_.N, 0, 0, 0.0, 0});
    return result();
  }

 private:
  void progress(const Progress& p) const {
    if (options_.hooks.on_progress) options_.hooks.on_progress(p);
  }
  void checkpoint() const {
    if (options_.hooks.on_checkpoint) options_.hooks.on_checkpoint(state_);
  }
  std::uint64_t seed(Stream stream, std::uint64_t counter) const {
    return envs::derive_seed(options_.seed, stream, counter);
  }

  void check_resume_state() const {
    if (state_.task_name != task_.name)
      throw std::invalid_argument("resume: the checkpoint is for task '" + state_.task_name + "'");
    if (state_.seed != options_.seed) throw std::invalid_argument("resume: the checkpoint was made with another seed");
    if (state_.data.state_dim() != D_ || state_.data.action_dim() != U_ || state_.data.empty())
      throw std::invalid_argument("resume: the checkpoint's data does not match the environment");
    if (state_.iterations_done > task_.N) throw std::invalid_argument("resume: the checkpoint is past the task's N");
  }

  std::int64_t next_episode() { return state_.episodes_started++; }

  void random_rollouts() {
    state_ = TrainingState{};
    state_.task_name = task_.name;
    state_.seed = options_.seed;
    state_.xi = task_.xi0;
    const int length = or_default(task_.random_rollout_length, or_default(task_.rollout_length, task_.horizon));
    std::vector<detail::EpisodeTransitions> episodes(static_cast<std::size_t>(task_.J));
    std::vector<std::int64_t> ids;
    const detail::Coordinates raw;
    for (int j = 0; j < task_.J; ++j) {
      progress({Phase::kRandomRollouts, 0, task_.N, 0, 0, 0.0, j + 1});
      const std::int64_t id = next_episode();
      ids.push_back(id);
      envs::Rng rng(seed(kRandomActions, static_cast<std::uint64_t>(id)));
      const detail::EpisodeSpec spec{length, task_.subs, seed(kEnvReset, static_cast<std::uint64_t>(id)),
                                     &task_.constraints};
      const EpisodeLog log = detail::run_episode(
          *env_, raw, spec, [&](const Eigen::VectorXd&) { return rng.sample(exploration_); },
          &episodes[static_cast<std::size_t>(j)]);
      state_.random_rollouts.push_back(log);
    }
    start_from(episodes, ids);
    checkpoint();
  }

  // The first data (raw coordinates): fixes the normalisation, stores the data in planning
  // coordinates and creates the initial controller.
  void start_from(std::vector<detail::EpisodeTransitions>& episodes, const std::vector<std::int64_t>& ids) {
    if (task_.normalise_states) normalisation_from(episodes, state_.norm_mean, state_.norm_std);
    coordinates_ = {state_.norm_mean, state_.norm_std};
    state_.data = envs::TransitionDataset(D_, U_);
    for (std::size_t j = 0; j < episodes.size(); ++j) {
      detail::EpisodeTransitions& e = episodes[j];
      for (Eigen::Index i = 0; i < e.x.rows(); ++i) {
        e.x.row(i) = coordinates_.to_planning(e.x.row(i).transpose()).transpose();
        e.x_next.row(i) = coordinates_.to_planning(e.x_next.row(i).transpose()).transpose();
      }
      append(state_.data, ids[j], e, 0);
    }
    require(!state_.data.empty(), "J", "random rollouts produced no transitions");
    prepare_planning();
    envs::Rng rng(seed(kControllerInit, 0));
    controller_ = make_controller(task_, D_, rng, centre_distribution());
    state_.policy_params = controller_->params();
    state_.new_data = true;
  }

  CentreDistribution centre_distribution() const {
    if (!task_.rbf_centres_from_initial_state) return {};
    return {initial_states_.front().mean, initial_states_.front().cov};
  }

  // Planning coordinates of everything the task states in raw coordinates.
  void prepare_planning() {
    coordinates_ = {state_.norm_mean, state_.norm_std};
    const Eigen::VectorXd& mean = state_.norm_mean;
    const Eigen::VectorXd inv =
        mean.size() ? Eigen::VectorXd(state_.norm_std.cwiseInverse()) : Eigen::VectorXd::Ones(D_);
    auto planning_cov = [&](const Eigen::MatrixXd& S) {
      return task_.initial_cov_normalised ? S : Eigen::MatrixXd(inv.asDiagonal() * S * inv.asDiagonal());
    };
    initial_states_.clear();
    InitialState first;
    first.mean = task_.m_init.size() ? coordinates_.to_planning(task_.m_init) : state_.data[0].x;
    first.cov =
        task_.S_init.size() ? planning_cov(task_.S_init) : Eigen::MatrixXd(0.1 * Eigen::MatrixXd::Identity(D_, D_));
    initial_states_.push_back(first);
    for (const InitialState& s : task_.extra_initial_states)
      initial_states_.push_back({coordinates_.to_planning(s.mean), planning_cov(s.cov)});
    reward_ = make_planning_reward(task_.reward, D_, state_.norm_mean, state_.norm_std);
    reward_offset_ = reward_offset(task_.reward, state_.norm_mean, state_.norm_std);
    planning_region_ = make_safe_region(task_.constraints, static_cast<int>(D_), state_.norm_mean, state_.norm_std);
    if (state_.model_hyp.size() > 0 && !model_)
      model_ = std::make_unique<core::GpPosterior>(
          detail::rebuild_dynamics(state_.data, state_.model_hyp, state_.model_inducing));
  }

  // No policy changes the first factor q(x_0) of Q: an initial distribution whose risk alone
  // reaches epsilon would block every episode. Planning coordinates, as the objective sees x_0.
  void check_initial_risk() const {
    if (task_.mode != Mode::kSafePilco) return;
    for (std::size_t i = 0; i < initial_states_.size(); ++i) {
      InitialRisk r = initial_risk(planning_region_, initial_states_[i]);
      if (!r.feasible(task_.epsilon)) throw InfeasibleInitialState(i, std::move(r), task_.epsilon);
    }
  }

  void fit_model(IterationLog& log) {
    if (!state_.new_data && model_) return;
    progress({Phase::kModelFit, log.iteration, task_.N, 0, 0, 0.0, 0});
    detail::FittedModel fitted = detail::fit_dynamics(state_.data, task_, state_.model_hyp,
                                                      seed(kModelFit, static_cast<std::uint64_t>(log.iteration)));
    model_ = std::make_unique<core::GpPosterior>(std::move(fitted.posterior));
    state_.model_hyp = model_->hyp;
    state_.model_inducing = fitted.inducing;
    state_.new_data = false;
    log.model = std::move(fitted.log);
  }

  // policy_start kBestExecuted: J (no gradient, one cheap evaluation each) of the last policy
  // and of every policy that ran, under the current model; the search starts from the best.
  void choose_start(PlanningObjective& objective, PolicyOptimisationLog& pl) {
    const auto value = [&](const Eigen::VectorXd& theta) {
      try {
        return objective.evaluate(theta, false).objective;
      } catch (const std::exception&) {
        return std::nan("");  // the model cannot predict this policy
      }
    };
    const double last = value(state_.policy_params);
    std::vector<double> executed;
    for (const Eigen::VectorXd& theta : state_.executed_params) executed.push_back(value(theta));
    pl.start = best_start(last, executed);
    pl.start_objective = pl.start < 0 ? last : executed[static_cast<std::size_t>(pl.start)];
    if (pl.start >= 0) state_.policy_params = state_.executed_params[static_cast<std::size_t>(pl.start)];
  }

  core::PredictionNoise planning_noise() const {
    return task_.predict_with_noise ? core::PredictionNoise::kWithNoise : core::PredictionNoise::kLatent;
  }

  // The best policy (by J) among those a run evaluated that the model certifies.
  struct CertifiedPolicy {
    Eigen::VectorXd params;
    double objective = -HUGE_VAL;
  };

  Prediction optimise_policy(IterationLog& log, PlanningObjective& objective) {
    const auto start = Clock::now();
    const int it = log.iteration;
    const bool safe = task_.mode == Mode::kSafePilco;
    const int runs = task_.policy_restarts;
    optimiser::Options options;
    options.max_iterations = task_.policy_maxiter;
    options.runs = runs;
    options.concurrent_runs = concurrent_policy_runs(runs);
    options.time_budget_s = task_.policy_time_budget_s;
    // Runs at the same time each evaluate their own objective on their own copy of the controller
    // (run 0 the given one); one after the other they share it.
    std::vector<std::unique_ptr<TrainableController>> run_controllers;
    std::vector<std::unique_ptr<PlanningObjective>> run_objectives;
    // When the optimum trades safety for return (a relaxed xi), the best certified policy runs
    // instead of blocking the episode; kept per run and merged in run order, so the choice does
    // not depend on which runs ran at the same time.
    std::vector<CertifiedPolicy> certified_by_run(static_cast<std::size_t>(runs));
    const optimiser::LossFactory make_loss = [&](int run) -> optimiser::LossFunction {
      PlanningObjective* own = &objective;
      if (options.concurrent_runs > 1 && run > 0) {
        run_controllers.push_back(controller_->clone());
        run_objectives.push_back(std::make_unique<PlanningObjective>(*model_, *run_controllers.back(), *reward_,
                                                                     planning_region_, initial_states_, task_.horizon,
                                                                     safe, planning_noise()));
        run_objectives.back()->set_xi(objective.xi());
        own = run_objectives.back().get();
      }
      CertifiedPolicy* best_certified = &certified_by_run[static_cast<std::size_t>(run)];
      return [this, own, best_certified, safe](const Eigen::VectorXd& theta, Eigen::VectorXd& grad) {
        const Prediction p = own->evaluate(theta, true);
        if (safe && certified(p.risk, task_.epsilon) && p.objective > best_certified->objective) {
          best_certified->params = theta;
          best_certified->objective = p.objective;
        }
        grad = -p.gradient;
        return -p.objective;
      };
    };
    const optimiser::RestartFunction restart = [&](int run) {
      envs::Rng rng(seed(kPolicyRestart, static_cast<std::uint64_t>(it) * 1024u + static_cast<std::uint64_t>(run)));
      controller_->set_params(state_.policy_params);
      controller_->randomise(rng);
      return controller_->params();
    };
    PolicyOptimisationLog& pl = log.policy;
    if (task_.policy_start == PolicyStart::kBestExecuted) choose_start(objective, pl);
    const optimiser::Result r =
        optimiser::minimise(make_loss, state_.policy_params, restart, options, [&](const optimiser::Progress& p) {
          progress({Phase::kPolicyOptimisation, it, task_.N, p.run, p.evaluation, -p.best_loss, 0});
        });
    CertifiedPolicy best_certified;
    for (const CertifiedPolicy& c : certified_by_run) {
      if (c.objective > best_certified.objective) best_certified = c;  // strict: the earliest run on ties
    }
    const Eigen::VectorXd& certified_params = best_certified.params;
    state_.policy_params = r.x;
    pl.runs = static_cast<int>(r.runs.size());
    pl.evaluations = r.evaluations;
    for (const optimiser::RunReport& run : r.runs) pl.failed_evaluations += run.failed_evaluations;
    pl.best_run = r.best_run;
    pl.budget_exhausted = r.budget_exhausted;
    pl.best_objective = -r.loss;
    pl.failures = r.failures;
    Prediction p;
    try {
      p = objective.evaluate(r.x, false);
    } catch (const std::exception& e) {
      // The model cannot predict this policy: its risk is unknown, which the check treats as too high.
      pl.failures.push_back(std::string("final prediction: ") + e.what());
      p.predicted_return = p.risk = std::nan("");
    }
    if (safe && !certified(p.risk, task_.epsilon) && certified_params.size() > 0) {
      state_.policy_params = certified_params;
      p = objective.evaluate(certified_params, false);
      pl.certified_fallback = true;
    }
    pl.seconds = seconds_since(start);
    return p;
  }

  EpisodeLog run_policy_episode(int length, std::int64_t id, detail::EpisodeTransitions* transitions) {
    const detail::EpisodeSpec spec{length, task_.subs, seed(kEnvReset, static_cast<std::uint64_t>(id)),
                                   &task_.constraints};
    return detail::run_episode(
        *env_, coordinates_, spec, [&](const Eigen::VectorXd& x) { return controller_->action(x); }, transitions);
  }

  // The marginals of a prediction in raw coordinates (mean and variance per dimension).
  PlannedRollout planned(const core::Rollout& rollout) const {
    const Eigen::VectorXd scale = coordinates_.std.size() ? coordinates_.std : Eigen::VectorXd::Ones(D_);
    PlannedRollout out;
    out.mean.resize(rollout.steps() + 1, D_);
    out.variance.resize(rollout.steps() + 1, D_);
    for (int t = 0; t <= rollout.steps(); ++t) {
      out.mean.row(t) = coordinates_.to_raw(rollout.mean(t)).transpose();
      out.variance.row(t) = (rollout.covariance(t).diagonal().array() * scale.array().square()).matrix().transpose();
    }
    return out;
  }

  // Model fit (when there is new data), policy optimisation and the safety check of iteration
  // `it` of `iterations`; appends its log entry, with the verdict, and adapts xi.
  IterationLog& plan_and_check(int it, int iterations) {
    IterationLog log;
    log.iteration = it;
    log.xi = state_.xi;
    fit_model(log);
    log.model.data_points = static_cast<int>(state_.data.size());
    const bool safe = task_.mode == Mode::kSafePilco;
    PlanningObjective objective(*model_, *controller_, *reward_, planning_region_, initial_states_, task_.horizon, safe,
                                planning_noise());
    objective.set_xi(state_.xi);
    const Prediction p = optimise_policy(log, objective);
    prediction_.reset();
    if (std::isfinite(p.predicted_return)) prediction_ = planned(objective.rollout(0));
    controller_->set_params(state_.policy_params);
    log.predicted_return = p.predicted_return + task_.horizon * reward_offset_;
    log.predicted_risk = p.risk;
    log.predicted_risk_error = p.risk_error;

    progress({Phase::kSafetyCheck, it, iterations, 0, 0, p.objective, 0});
    if (safe) {
      const SafetyDecision d = safety_check(
          p.risk, state_.xi, {task_.epsilon, task_.xi_increase, task_.xi_decrease, task_.xi_relax_fraction});
      log.verdict = iteration_verdict(d.verdict);
      state_.xi = d.next_xi;
    } else {
      log.verdict = IterationVerdict::kExecuted;
    }
    log.next_xi = state_.xi;
    state_.log.push_back(std::move(log));
    return state_.log.back();
  }

  void iteration(int it) {
    const auto start = Clock::now();
    IterationLog& log = plan_and_check(it, task_.N);
    const bool execute = log.verdict != IterationVerdict::kBlocked;
    if (!execute) {
      ++state_.blocked_episodes;
    } else {
      const auto rollout_start = Clock::now();
      progress({Phase::kRollout, it, task_.N, 0, 0, log.policy.best_objective, 1});
      const int length = or_default(task_.rollout_length, task_.horizon);
      const std::int64_t id = next_episode();
      detail::EpisodeTransitions t;
      const EpisodeLog episode = run_policy_episode(length, id, &t);
      log.rollout = episode;
      const double risk = log.predicted_risk;
      if (prediction_ && t.x.rows() > 0) {
        PlannedRollout& planned = state_.planned_rollout.emplace(*prediction_);
        planned.iteration = it;
        planned.executed.resize(t.x.rows() + 1, D_);
        for (Eigen::Index i = 0; i < t.x.rows(); ++i)
          planned.executed.row(i) = coordinates_.to_raw(t.x.row(i).transpose()).transpose();
        planned.executed.row(t.x.rows()) = coordinates_.to_raw(t.x_next.row(t.x.rows() - 1).transpose()).transpose();
      }
      log.model.new_data_rmse = detail::prediction_rmse(*model_, t.x, t.u, t.x_next);
      append(state_.data, id, t, task_.data_kept_per_rollout);
      state_.new_data = true;
      state_.violation_steps += episode.violation_steps;
      state_.violation_episodes += episode.violation_steps > 0;
      state_.accepted_params = state_.policy_params;
      state_.executed_params.push_back(state_.policy_params);
      state_.accepted_risk = risk;
      log.rollout_seconds = seconds_since(rollout_start);

      const auto eval_start = Clock::now();
      const int eval_length = or_default(task_.eval_length, length);
      double sum = 0.0;
      for (int e = 0; e < task_.eval_runs; ++e) {
        progress({Phase::kEvaluation, it, task_.N, 0, 0, log.policy.best_objective, e + 1});
        const EpisodeLog ev = run_policy_episode(eval_length, next_episode(), nullptr);
        state_.evaluation_violation_steps += ev.violation_steps;
        sum += ev.return_full;
        log.evaluations.push_back(ev);
      }
      log.evaluation_mean_return = task_.eval_runs > 0 ? sum / task_.eval_runs : 0.0;
      log.evaluation_seconds = seconds_since(eval_start);
    }
    log.seconds = seconds_since(start);
    state_.iterations_done = it;
    checkpoint();
  }

  RunResult result() {
    RunResult out;
    out.policy = controller_->clone();
    if (state_.accepted_params.size() > 0) {
      out.policy->set_params(state_.accepted_params);
      out.policy_was_executed = true;
      out.predicted_risk = state_.accepted_risk;
    } else {
      out.policy->set_params(state_.policy_params);
      out.predicted_risk = state_.log.empty() ? 1.0 : state_.log.back().predicted_risk;
    }
    out.norm_mean = state_.norm_mean;
    out.norm_std = state_.norm_std;
    if (model_) out.model = *model_;
    out.state = state_;
    return out;
  }

  const TaskConfig& task_;
  envs::Env* env_;
  const RunOptions& options_;
  Eigen::Index D_ = 0, U_ = 0;
  envs::Box exploration_;
  SafeRegion planning_region_;
  TrainingState state_;
  detail::Coordinates coordinates_;
  std::vector<InitialState> initial_states_;
  std::unique_ptr<core::StateCost> reward_;
  double reward_offset_ = 0.0;
  std::unique_ptr<TrainableController> controller_;
  std::unique_ptr<core::GpPosterior> model_;
  std::optional<PlannedRollout> prediction_;  // of the policy plan_and_check() last optimised
};

}  // namespace

RunResult train(const TaskConfig& task, envs::Env& env, const RunOptions& options) {
  return Trainer(task, env, options).run();
}

namespace detail {
RunResult train_offline(const TaskConfig& task, const envs::TransitionDataset& raw, const RunOptions& options,
                        int max_attempts) {
  return Trainer(task, raw.state_dim(), raw.action_dim(), options).run_offline(raw, max_attempts);
}
}  // namespace detail

}  // namespace safepilco::learn
