// The trainer's random numbers, the one generator and the one seed derivation of every module
// (environments, model fitting, controllers, the QMC risk). std::mt19937_64 is specified bit for
// bit by the standard, the std:: distributions are not, so the distributions here are our own:
// the same seed gives the same draws with every compiler and standard library.
#ifndef SAFEPILCO_ENVS_RANDOM_H_
#define SAFEPILCO_ENVS_RANDOM_H_

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <random>

#include "safepilco/envs/env.h"

namespace safepilco::envs {

// The seed of an independent stream: SplitMix64 of (seed, stream, counter). Seeds are derived,
// never taken from a running engine, so any draw can be redone alone (a resumed run draws what
// the uninterrupted run drew).
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : engine_(seed) {}
  void seed(std::uint64_t seed) {
    engine_.seed(seed);
    spare_.reset();
  }
  // Uniform on [0, 1) with 53 random bits.
  double uniform();
  // Uniform on [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Marsaglia's polar method; the second variate of each pair is kept).
  double normal();
  Eigen::VectorXd uniform_vector(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);
  Eigen::VectorXd normal_vector(Eigen::Index n);
  // A uniform draw from a bounded box (gymnasium's Box.sample()); throws on unbounded boxes.
  Eigen::VectorXd sample(const Box& box);

 private:
  std::mt19937_64 engine_;
  std::optional<double> spare_;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_RANDOM_H_
