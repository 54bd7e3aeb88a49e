// The SafePILCO safety check and the adaptation of the safety weight xi (paper §3; reference
// scripts for cars and BAS): a policy whose predicted risk 1 - Q over the horizon is below the
// threshold epsilon may run on the system; otherwise the episode is blocked, xi grows and the
// policy is re-optimised. A risk far below the threshold relaxes xi again.
#ifndef SAFEPILCO_LEARN_SAFETY_SCHEDULE_H_
#define SAFEPILCO_LEARN_SAFETY_SCHEDULE_H_

#include <optional>
#include <string_view>

namespace safepilco::learn {

struct SafetySchedule {
  double epsilon = 0.05;         // maximum tolerable risk (the scripts' "th")
  double increase = 1.5;         // xi <- increase * xi on a blocked episode
  double decrease = 0.75;        // xi <- decrease * xi when the risk is below relax_fraction * epsilon
  double relax_fraction = 0.25;  // cars and BAS: epsilon / 4
};

enum class SafetyVerdict {
  kBlock,           // risk >= epsilon (or not a number): do not touch the system
  kAccept,          // risk < epsilon
  kAcceptAndRelax,  // risk < relax_fraction * epsilon
};

struct SafetyDecision {
  SafetyVerdict verdict = SafetyVerdict::kBlock;
  double next_xi = 0.0;
  bool allows_interaction() const { return verdict != SafetyVerdict::kBlock; }
};

// The certification rule: a policy may touch the system only when its predicted risk is below
// epsilon. An unknown (NaN) risk is not certified. The device compares the float32 values of the
// blob instead, refusing only a risk above the threshold (the loader, the predictive gate): a
// certified risk just below epsilon may round to it in float32.
inline bool certified(double predicted_risk, double epsilon) { return predicted_risk < epsilon; }

// Throws std::invalid_argument for a schedule outside its domain (epsilon not in (0, 1],
// increase <= 1, decrease not in (0, 1], relax_fraction not in [0, 1]) or xi <= 0.
SafetyDecision safety_check(double predicted_risk, double xi, const SafetySchedule& schedule);

const char* to_string(SafetyVerdict verdict);

// What became of an iteration's policy, as run.json records it by name: run without a check
// (PILCO: "executed"), or the safety check's verdict ("accepted", "accepted_relaxed", "blocked").
enum class IterationVerdict {
  kExecuted,
  kAccepted,
  kAcceptedRelaxed,
  kBlocked,
};

IterationVerdict iteration_verdict(SafetyVerdict verdict);
const char* to_string(IterationVerdict verdict);
// The verdict of a name to_string gives; none for any other text.
std::optional<IterationVerdict> parse_iteration_verdict(std::string_view name);

}  // namespace safepilco::learn

#endif  // SAFEPILCO_LEARN_SAFETY_SCHEDULE_H_
