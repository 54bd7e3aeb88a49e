// `safepilco pil`'s verdict: the device run (the PIL firmware on the emulated board, as an
// EvalReport) against the host evaluation of the same blob, episode by episode and step by step.
// They agree when every episode has the same length, returns within the float32 tolerance, and
// the same gate interventions: the same count and the same steps where the safety gate ran the
// fallback or bounded the policy's action. One exception: where the predictive gate's verdict
// on the policy's action differs and both sides' risks lie within kPilRiskTolerance of epsilon,
// float32 rounding tipped a decision at the threshold; the closed loops diverge from there, so
// that episode is compared up to that step only (and reported as such).
#ifndef SAFEPILCO_CLI_PIL_COMPARISON_H_
#define SAFEPILCO_CLI_PIL_COMPARISON_H_

#include <string>
#include <vector>

#include "safepilco/cli/evaluation.h"

namespace safepilco::cli {

// Host and device both run the policy and gate in float32, but with different libm (sin, exp)
// and FMA contraction, so actions differ by a few ulp; the plant integrates those differences.
inline constexpr double kPilReturnTolerance = 1e-3;  // relative to max(1, |host return|)
inline constexpr double kPilActionTolerance = 1e-4;  // relative to max(1, |host action|)
// The predicted risk's float32 error on either side (sums over the inducing points, exp, erf)
// is far below this; a verdict that differs further from epsilon is a real difference.
inline constexpr double kPilRiskTolerance = 1e-4;  // absolute

struct PilEpisodeComparison {
  bool returns_agree = true;
  bool lengths_agree = true;
  bool interventions_agree = true;             // same count, and the gate intervened at the same steps
  int first_action_difference = -1;            // first step whose action differs beyond the tolerance
  double action_difference = 0.0;              // |host - device| there
  int first_intervention_difference = -1;      // first step where one gate intervened and the other not
  bool device_intervened_there = false;        // at that step: the device's gate (else the host's)
  int first_difference = -1;                   // the earliest step where they differ (action, intervention, length)
  int tipped_step = -1;                        // a predictive-gate decision at the threshold went differently here
  float host_risk = 0.0f, device_risk = 0.0f;  // the risks there
  // Up to a tipped step the return cannot be compared, so every action must agree there.
  bool actions_agree = true;
  bool agree() const { return returns_agree && lengths_agree && interventions_agree && actions_agree; }
};

struct PilComparison {
  std::vector<PilEpisodeComparison> episodes;  // one per episode both ran
  bool episode_counts_agree = true;
  bool agree() const;
  // For exit 10: the first disagreeing episode, what differs and its first differing step,
  // e.g. "episode 0: gate interventions differ (host 0, device 4), first at step 5, where the
  // device's gate intervened and the host's did not". Empty when they agree.
  std::string disagreement(const EvalReport& host, const EvalReport& device) const;
};

// epsilon: the blob's risk threshold, which the predictive gate compares with.
PilComparison compare_device_with_host(const EvalReport& host, const EvalReport& device, double epsilon);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_PIL_COMPARISON_H_
