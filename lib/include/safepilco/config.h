// Compile-time capacity of the device runtime. A firmware sets these (CMake cache variables of
// the same name, applied as PUBLIC definitions so that every translation unit agrees); any blob
// whose dimensions fit loads without recompiling, a larger one is refused with DimsTooLarge.
#ifndef SAFEPILCO_CONFIG_H_
#define SAFEPILCO_CONFIG_H_

#include <cstddef>

#ifndef SAFEPILCO_MAX_STATE_DIM
#define SAFEPILCO_MAX_STATE_DIM 10
#endif
#ifndef SAFEPILCO_MAX_ACTION_DIM
#define SAFEPILCO_MAX_ACTION_DIM 2
#endif
#ifndef SAFEPILCO_MAX_BASIS
#define SAFEPILCO_MAX_BASIS 40
#endif
#ifndef SAFEPILCO_MAX_CLAUSES
#define SAFEPILCO_MAX_CLAUSES 8
#endif
#ifndef SAFEPILCO_MAX_LITERALS_PER_CLAUSE
#define SAFEPILCO_MAX_LITERALS_PER_CLAUSE 4
#endif
// Inducing inputs of the predictive gate's dynamics model (blob v2). The model's storage
// (gate_model.h) is the firmware's, not the Controller's: this only bounds what a blob may carry.
#ifndef SAFEPILCO_MAX_GATE_POINTS
#define SAFEPILCO_MAX_GATE_POINTS 40
#endif

namespace safepilco {

inline constexpr std::size_t kMaxStateDim = SAFEPILCO_MAX_STATE_DIM;
inline constexpr std::size_t kMaxActionDim = SAFEPILCO_MAX_ACTION_DIM;
inline constexpr std::size_t kMaxBasis = SAFEPILCO_MAX_BASIS;
inline constexpr std::size_t kMaxClauses = SAFEPILCO_MAX_CLAUSES;
inline constexpr std::size_t kMaxLiteralsPerClause = SAFEPILCO_MAX_LITERALS_PER_CLAUSE;
inline constexpr std::size_t kMaxGatePoints = SAFEPILCO_MAX_GATE_POINTS;
inline constexpr std::size_t kMaxGateInputs = kMaxStateDim + kMaxActionDim;  // F = D + U

static_assert(kMaxStateDim >= 1 && kMaxStateDim <= 255, "state dim capacity out of range");
static_assert(kMaxActionDim >= 1 && kMaxActionDim <= 255, "action dim capacity out of range");
static_assert(kMaxBasis >= 1 && kMaxBasis <= 65535, "basis capacity out of range");
static_assert(kMaxGatePoints >= 1 && kMaxGatePoints <= 255, "gate model points capacity out of range");

}  // namespace safepilco

#endif  // SAFEPILCO_CONFIG_H_
