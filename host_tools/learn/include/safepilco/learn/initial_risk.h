// The risk the initial state distribution alone carries: 1 - q(x_0) for x_0 ~ N(m_init, S_init).
// x_0 is the first factor of the horizon product Q = prod_{t=0}^{H} q(x_t) (objective.h), and no
// policy can change it, so a task whose initial risk is at least epsilon can only ever block.
// With it come the marginal failure probabilities of every clause and literal, so that a message
// can name what makes the task infeasible.
#ifndef SAFEPILCO_LEARN_INITIAL_RISK_H_
#define SAFEPILCO_LEARN_INITIAL_RISK_H_

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "safepilco/learn/safe_probability.h"
#include "safepilco/learn/task.h"

namespace safepilco::learn {

struct InitialRisk {
  double risk = 0.0;  // 1 - P(x_0 in the safe set); NaN when the distribution is not finite
  // P(clause c fails) = P(every literal of c fails), and P(literal l of clause c fails); both
  // empty when the risk is NaN. Indices are those of the SafeSet the region was made from.
  std::vector<double> clause_failure;
  std::vector<std::vector<double>> literal_failure;
  // The clause most likely to fail and, within it, its literal most likely to fail (-1: none,
  // the set is empty or the risk is NaN).
  int worst_clause = -1;
  int worst_literal = -1;

  // The trainer's check: a NaN (unknown) risk is as bad as one at epsilon (safety_schedule.h).
  bool feasible(double epsilon) const { return risk < epsilon; }
};

// `region` and `x0` in the same coordinates (raw, or the trainer's planning coordinates: the
// probabilities are the same). Exact for one or two dimensions per clause (safe_probability.h).
InitialRisk initial_risk(const SafeRegion& region, const InitialState& x0);

// Thrown by the trainer (SafePILCO mode) when an initial distribution's risk is not below
// epsilon: right after the random rollouts (or the logged data), before the first model fit. It
// is where a distribution that depends on the data (the first data state as m_init, the default
// S_init in planning coordinates) is first known.
class InfeasibleInitialState : public std::runtime_error {
 public:
  // distribution: 0 for m_init/S_init, i for extra_initial_states[i - 1].
  InfeasibleInitialState(std::size_t distribution, InitialRisk risk, double epsilon);
  std::size_t distribution() const { return distribution_; }
  const InitialRisk& risk() const { return risk_; }
  double epsilon() const { return epsilon_; }

 private:
  std::size_t distribution_;
  InitialRisk risk_;
  double epsilon_;
};

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_INITIAL_RISK_H_
