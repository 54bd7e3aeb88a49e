// Shared pieces of the learning-loop tests: the paper's LinearCars task and an env wrapper that
// counts every interaction.
#ifndef SAFEPILCO_TESTS_LEARN_TRAINER_SUPPORT_H_
#define SAFEPILCO_TESTS_LEARN_TRAINER_SUPPORT_H_

#include <initializer_list>
#include <memory>

#include "safepilco/envs/registry.h"
#include "safepilco/learn/task.h"

namespace safepilco::learn::testing {

// Counts resets and steps of the wrapped env.
class CountingEnv final : public envs::Env {
 public:
  explicit CountingEnv(std::unique_ptr<envs::Env> inner) : inner_(std::move(inner)) {}
  Eigen::VectorXd reset(std::optional<std::uint64_t> seed) override {
    ++resets;
    return inner_->reset(seed);
  }
  envs::StepResult step(const Eigen::VectorXd& action) override {
    ++steps;
    return inner_->step(action);
  }
  envs::Box observation_space() const override { return inner_->observation_space(); }
  envs::Box action_space() const override { return inner_->action_space(); }
  std::string name() const override { return inner_->name(); }
  int resets = 0;
  int steps = 0;

 private:
  std::unique_ptr<envs::Env> inner_;
};

inline Literal literal(int dim, Relation relation, float lo, float hi) {
  Literal l;
  l.dim = static_cast<std::uint8_t>(dim);
  l.relation = relation;
  l.lo = lo;
  l.hi = hi;
  return l;
}

// A safe set from clauses of literals, e.g. make_set({{literal(0, ...), literal(2, ...)}}).
inline SafeSet make_set(std::initializer_list<std::initializer_list<Literal>> clauses) {
  SafeSet set;
  for (const auto& clause : clauses) {
    Clause& c = set.clauses[set.count++];
    for (const Literal& l : clause) c.literals[c.count++] = l;
  }
  return set;
}

// The paper's SafeCars settings (environments.md §9.1, §10.2; raw coordinates): J = 5 random
// rollouts of 25 steps, N = 8, H = 25, RBF with 40 basis functions, e = 0.2, linear reward on
// the position of car 1, safe set |x1| > 1 OR |x2| > 1, epsilon 0.05, xi0 = 300, model
// restarts 2, policy maxiter 20 with 5 runs, normalised states, S_init = 0.1 I (normalised).
inline TaskConfig safe_cars_task() {
  TaskConfig t;
  t.name = "safe-cars";
  t.env = "safe-cars";
  t.J = 5;
  t.N = 8;
  t.horizon = 25;
  t.rollout_length = 25;
  t.controller = ControllerKind::kRbf;
  t.basis_functions = 40;
  t.max_action = Eigen::VectorXd::Constant(1, 0.2);
  t.reward.kind = RewardKind::kLinear;
  t.reward.weights = Eigen::Vector4d(1.0, 0.0, 0.0, 0.0);
  t.mode = Mode::kSafePilco;
  t.constraints =
      make_set({{literal(0, Relation::kOutside, -1.0f, 1.0f), literal(2, Relation::kOutside, -1.0f, 1.0f)}});
  t.epsilon = 0.05;
  t.xi0 = 300.0;
  t.policy_maxiter = 20;
  t.policy_restarts = 5;
  t.model_restarts = 2;
  t.normalise_states = true;
  t.eval_runs = 5;
  return t;
}

}  // namespace safepilco::learn::testing

#endif  // SAFEPILCO_TESTS_LEARN_TRAINER_SUPPORT_H_
