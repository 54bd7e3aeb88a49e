#include "safepilco/learn/policy_start.h"

#include <cmath>

namespace safepilco::learn {

int best_start(double last, const std::vector<double>& executed) {
  int start = -1;
  double best = last;
  for (std::size_t k = 0; k < executed.size(); ++k) {
    const double v = executed[k];  // a number also beats a NaN `last`
    if (!std::isnan(v) && (std::isnan(best) || v > best)) {
      best = v;
      start = static_cast<int>(k);
    }
  }
  return start;
}

}  // namespace safepilco::learn
