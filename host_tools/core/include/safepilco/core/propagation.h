// One-step moment-matching propagation x_t ~ N(m, s) -> x_{t+1}, MATLAB propagate.m (HEAD
// a0b48b7 semantics, reference-vectors.md 4.8) and its reverse pass (propagated.m's role):
//   1. augment the state with [sin, cos] of the angles angi (gTrig, amplitude 1);
//   2. control u = policy(aug[poli]);
//   3. Delta = GP(aug[dyni], u) (gp0, full predictive covariance);
//   4. x_next[difi] = x[difi] + Delta[difi], x_next[other] = Delta[other].
// With angi empty and poli = dyni = difi = all, this is the reference's PILCO.propagate.
// PredictionNoise::kWithNoise adds the GP's noise variance sigma_n^2 to each output's variance
// (x_{t+1} = f + eps): the distribution of the plant's next state rather than of the latent
// mean dynamics, so a risk computed from it covers the process noise the model has measured.
#ifndef SAFEPILCO_CORE_PROPAGATION_H_
#define SAFEPILCO_CORE_PROPAGATION_H_

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "safepilco/core/policy_block.h"
#include "safepilco/core/gp_posterior.h"
#include "safepilco/core/moment_matching.h"

namespace safepilco::core {

// 0-based index sets into the state (difi) or the augmented state [x; trig] (poli, dyni).
struct PlantStructure {
  std::vector<Eigen::Index> angi;
  std::vector<Eigen::Index> poli;
  std::vector<Eigen::Index> dyni;
  std::vector<Eigen::Index> difi;

  // No angles, policy and GP see the whole state, every dimension is a delta.
  static PlantStructure all_delta(Eigen::Index state_dim);
};

// What one forward step leaves for its reverse pass (and for inspection): joint_M/joint_S are
// the moments of [x; trig; u; Delta] (MATLAB propagate's M, S; its first D0 + 2|angi| + U
// entries are MATLAB's aug), gp the GP output Delta.
struct StepTape {
  Eigen::VectorXd m;  // input state
  Eigen::MatrixXd s;
  Eigen::VectorXd joint_M;
  Eigen::MatrixXd joint_S;
  Eigen::MatrixXd trig_C;  // gTrig C (D0 x 2|angi|)
  ControlMoments control;  // policy output at aug[poli]
  std::unique_ptr<PolicyTape> policy_tape;
  GpMoments gp;  // Delta
  GpMomentTape gp_tape;
};

// kLatent is PILCO's propagation (the GP's latent predictive, no noise term).
enum class PredictionNoise { kLatent, kWithNoise };

class Propagator {
 public:
  // Keeps references: dynamics and controller must outlive the propagator. The controller's
  // parameters may change between forward passes. Throws std::invalid_argument on inconsistent
  // dimensions or indices.
  Propagator(const GpPosterior& dynamics, const PolicyBlock& controller, PlantStructure plant,
             PredictionNoise noise = PredictionNoise::kLatent);

  Eigen::Index state_dim() const { return state_dim_; }
  const PlantStructure& plant() const { return plant_; }
  const PolicyBlock& controller() const { return *controller_; }
  std::unique_ptr<StepTape> make_tape() const;

  // tape may be null when no reverse pass follows.
  void forward(const Eigen::VectorXd& m, const Eigen::MatrixXd& s, StepTape* tape, Eigen::VectorXd* m_next,
               Eigen::MatrixXd* s_next) const;

  // Adds the contribution of (dm_next, ds_next) to dm, ds (symmetric part) and dparams. The
  // noise term is a constant, so the reverse pass is the same for both PredictionNoise kinds.
  void backward(const StepTape& tape, const Eigen::VectorXd& dm_next, const Eigen::MatrixXd& ds_next,
                Eigen::Ref<Eigen::VectorXd> dm, Eigen::Ref<Eigen::MatrixXd> ds,
                Eigen::Ref<Eigen::VectorXd> dparams) const;

 private:
  GpMomentMatcher dynamics_;
  const PolicyBlock* controller_;
  PlantStructure plant_;
  Eigen::Index state_dim_;
  std::vector<Eigen::Index> gp_input_index_;  // into [x; trig; u]
  Eigen::VectorXd noise_variance_;            // added to diag(s_next); zeros for kLatent
};

}  // namespace safepilco::core

#endif  // SAFEPILCO_CORE_PROPAGATION_H_
