// The policy sizes of issue 2's benchmark table, with a safe set of the task's shape (the
// constraint forms of the paper; the bounds are wide so that the benchmark state is safe and
// the policy, not the fallback, runs: the common path of a control step).
#ifndef SAFEPILCO_PORTS_BENCH_SIZES_H_
#define SAFEPILCO_PORTS_BENCH_SIZES_H_

#include <cstdint>

#include "safepilco/blob_layout.h"
#include "safepilco/safe_set.h"
#include "synthetic_blob.h"

namespace safepilco::bench {

// A benchmark size: a synthetic policy of the task's dimensions and safe set.
using BenchSize = SyntheticPolicy;

constexpr Literal inside(std::uint8_t dim, float lo, float hi) { return Literal{dim, Relation::kInside, lo, hi}; }
constexpr Literal outside(std::uint8_t dim, float lo, float hi) { return Literal{dim, Relation::kOutside, lo, hi}; }
constexpr Literal at_most(std::uint8_t dim, float hi) { return Literal{dim, Relation::kAtMost, 0.0f, hi}; }

constexpr SafeSet no_constraints() { return SafeSet{}; }
// SafeCars: |x1| > a OR |x3| > a (one clause of two literals); state x1 and x3 far apart.
constexpr SafeSet cars_distance() {
  SafeSet set;
  set.count = 1;
  set.clauses[0].count = 2;
  set.clauses[0].literals[0] = outside(0, -0.01f, 0.01f);
  set.clauses[0].literals[1] = outside(2, -0.01f, 0.01f);
  return set;
}
// DoublePendulum / SafeSwimmer: |angle_i| < max for two angles (two clauses of one literal).
constexpr SafeSet two_angles(std::uint8_t first, std::uint8_t second) {
  SafeSet set;
  set.count = 2;
  set.clauses[0].count = 1;
  set.clauses[0].literals[0] = inside(first, -10.0f, 10.0f);
  set.clauses[1].count = 1;
  set.clauses[1].literals[0] = inside(second, -10.0f, 10.0f);
  return set;
}
// BAS: T_z2 <= 20.5 (one clause, one literal).
constexpr SafeSet temperature_limit() {
  SafeSet set;
  set.count = 1;
  set.clauses[0].count = 1;
  set.clauses[0].literals[0] = at_most(1, 20.5f);
  return set;
}

inline const BenchSize kBenchSizes[] = {
    {"MountainCar", 2, 1, 25, no_constraints()}, {"InvertedPendulum", 4, 1, 5, no_constraints()},
    {"Pendulum", 3, 1, 30, no_constraints()},    {"DoublePendulum", 6, 1, 40, two_angles(1, 2)},
    {"Swimmer", 8, 2, 40, no_constraints()},     {"SafeCars", 4, 1, 40, cars_distance()},
    {"BAS", 7, 1, 0, temperature_limit()},       {"SafeSwimmer", 9, 2, 30, two_angles(2, 3)},
};

}  // namespace safepilco::bench

#endif  // SAFEPILCO_PORTS_BENCH_SIZES_H_
