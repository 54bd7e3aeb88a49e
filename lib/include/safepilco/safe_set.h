// The constraint language shared by the device-side safety gate, the blob and the trainer's
// risk computation: the safe set is a conjunction of clauses, each clause a disjunction of
// per-dimension interval literals. Examples from the paper:
//   |x1| > a OR |x3| > a            -> one clause {Outside(1,-a,a), Outside(3,-a,a)}
//   |th1| < tmax AND |th2| < tmax   -> two clauses {Inside(th1,..)}, {Inside(th2,..)}
//   T_z2 <= 20.5                    -> one clause {AtMost(1, 20.5)}
// Bounds are in the raw (un-normalised) state coordinates the plant reports.
#ifndef SAFEPILCO_SAFE_SET_H_
#define SAFEPILCO_SAFE_SET_H_

#include <cstdint>

#include "safepilco/config.h"

namespace safepilco {

enum class Relation : std::uint8_t {
  kInside = 1,   // lo <= x <= hi
  kOutside = 2,  // x < lo or x > hi
  kAtMost = 3,   // x <= hi (lo unused, must be 0 in a blob)
  kAtLeast = 4,  // x >= lo (hi unused, must be 0 in a blob)
};

struct Literal {
  std::uint8_t dim = 0;
  Relation relation = Relation::kInside;
  float lo = 0.0f;
  float hi = 0.0f;
};

// Disjunction: satisfied when any literal holds.
struct Clause {
  std::uint8_t count = 0;
  Literal literals[kMaxLiteralsPerClause] = {};
};

// Conjunction: the state is safe when every clause holds. An empty set (count 0) is everything.
struct SafeSet {
  std::uint8_t count = 0;
  Clause clauses[kMaxClauses] = {};
};

// NaN compares false with every bound, so a NaN coordinate satisfies no literal.
constexpr bool literal_holds(const Literal& literal, float x) {
  switch (literal.relation) {
    case Relation::kInside: return literal.lo <= x && x <= literal.hi;
    case Relation::kOutside: return x < literal.lo || x > literal.hi;
    case Relation::kAtMost: return x <= literal.hi;
    case Relation::kAtLeast: return x >= literal.lo;
  }
  return false;
}

}  // namespace safepilco

#endif  // SAFEPILCO_SAFE_SET_H_
