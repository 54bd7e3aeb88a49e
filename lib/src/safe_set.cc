#include "safepilco/safety_gate.h"

namespace safepilco {

bool clauses_hold(const Clause* clauses, std::size_t count, const float* state, std::size_t state_dim) {
  for (std::size_t c = 0; c < count; ++c) {
    const Clause& clause = clauses[c];
    bool holds = false;
    for (std::size_t l = 0; l < clause.count && !holds; ++l) {
      const Literal& literal = clause.literals[l];
      holds = literal.dim < state_dim && literal_holds(literal, state[literal.dim]);
    }
    if (!holds) return false;
  }
  return true;
}

}  // namespace safepilco
