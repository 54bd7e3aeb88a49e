#include "safepilco/learn/controllers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "safepilco/blob_encoder.h"
#include "safepilco/blob_loader.h"

namespace safepilco::learn {
namespace {

// Encodes the exported policy into a real blob, loads it with the device loader and compares the
// runtime's float32 evaluation with the trainer's double-precision action on raw states.
void expect_runtime_matches(const TrainableController& controller, const Eigen::VectorXd& mean,
                            const Eigen::VectorXd& scale, envs::Rng& rng) {
  const ExportedPolicy exported = controller.export_policy(mean, scale);
  BlobContents contents;
  contents.policy = exported.description();
  contents.metadata.task_name = "learn-test";
  contents.metadata.trainer_version = "test";
  std::vector<std::uint8_t> blob(encoded_blob_size(contents));
  ASSERT_GT(blob.size(), 0u);
  const EncodeResult encoded = encode_blob(contents, blob.data(), blob.size());
  ASSERT_TRUE(encoded.ok()) << to_string(encoded.error);
  LoadedBlob loaded;
  ASSERT_TRUE(load_blob(blob.data(), blob.size(), &loaded).ok());
  const Eigen::Index D = controller.state_dim(), U = controller.action_dim();
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd x_planning = 1.5 * rng.normal_vector(D);
    const Eigen::VectorXd raw = mean.size() ? Eigen::VectorXd(mean + scale.cwiseProduct(x_planning)) : x_planning;
    const Eigen::VectorXd expected = controller.action(x_planning);
    std::vector<float> state(static_cast<std::size_t>(D)), action(static_cast<std::size_t>(U));
    for (Eigen::Index d = 0; d < D; ++d) state[static_cast<std::size_t>(d)] = static_cast<float>(raw(d));
    loaded.policy.evaluate(state.data(), action.data());
    for (Eigen::Index a = 0; a < U; ++a)
      EXPECT_NEAR(action[static_cast<std::size_t>(a)], expected(a), 2e-5 * (1.0 + controller.max_action()(a)))
          << "trial " << trial << " output " << a;
  }
}

TEST(Controllers, RbfExportEvaluatesLikeTheTrainerOnTheRuntime) {
  envs::Rng rng(1);
  RbfController c = RbfController::reference_init(4, 40, Eigen::VectorXd::Constant(1, 0.2), rng);
  c.randomise(rng);
  Eigen::VectorXd mean(4), scale(4);
  mean << -3.0, 1.0, -2.5, 1.0;
  scale << 4.2, 0.4, 3.6, 0.03;
  expect_runtime_matches(c, mean, scale, rng);
  RbfController two = RbfController::reference_init(3, 7, Eigen::Vector2d(1.0, 2.5), rng);
  two.randomise(rng);
  expect_runtime_matches(two, {}, {}, rng);
}

// The optimiser switches inputs off with unbounded lengthscales (a SafeCars run reached 2.8e16
// and 2.5e14, which the blob refuses above 1e9): the export saturates them at the blob's bound
// and the runtime still computes the trainer's action.
TEST(Controllers, HugeLengthscalesExportAtTheBlobBoundAndEvaluateTheSame) {
  envs::Rng rng(3);
  RbfController c = RbfController::reference_init(4, 40, Eigen::VectorXd::Constant(1, 0.2), rng);
  c.randomise(rng);
  Eigen::VectorXd p = c.params();
  p(0) = std::log(2.8e16);  // hyp(0, 0): log lengthscale of input 0
  p(3) = std::log(2.5e14);
  c.set_params(p);
  const ExportedPolicy exported = c.export_policy({}, {});
  EXPECT_EQ(exported.rbf_lengthscales[0], blob::kMaxPolicyMagnitude);
  EXPECT_EQ(exported.rbf_lengthscales[3], blob::kMaxPolicyMagnitude);
  expect_runtime_matches(c, {}, {}, rng);
}

TEST(Controllers, LinearExportEvaluatesLikeTheTrainerOnTheRuntime) {
  envs::Rng rng(2);
  LinearController c = LinearController::reference_init(7, Eigen::VectorXd::Constant(1, 1.0), rng);
  c.randomise(rng);
  expect_runtime_matches(c, Eigen::VectorXd::Constant(7, 18.0), Eigen::VectorXd::Constant(7, 2.0), rng);
}

TEST(Controllers, ReferenceInitialisation) {
  envs::Rng rng(3);
  const LinearController lin = LinearController::reference_init(3, Eigen::Vector2d(1.0, 1.0), rng);
  EXPECT_TRUE((lin.W().array() >= 0.0).all() && (lin.W().array() < 1.0).all());
  EXPECT_TRUE((lin.b().array() >= 0.0).all() && (lin.b().array() < 1.0).all());
  const RbfController rbf = RbfController::reference_init(2, 500, Eigen::VectorXd::Constant(1, 2.0), rng);
  EXPECT_TRUE(rbf.lengthscales().isApproxToConstant(1.0));
  EXPECT_NEAR(rbf.centres().mean(), 0.0, 0.1);
  EXPECT_NEAR(std::sqrt(rbf.centres().array().square().mean()), 1.0, 0.1);
  EXPECT_NEAR(std::sqrt(rbf.pseudo_targets().array().square().mean()), 0.1, 0.02);
}

TEST(Controllers, MatlabStyleCentresComeFromTheInitialDistribution) {
  envs::Rng rng(4);
  CentreDistribution dist{Eigen::Vector2d(5.0, -3.0), Eigen::Vector2d(0.04, 0.01).asDiagonal()};
  RbfController rbf = RbfController::reference_init(2, 2000, Eigen::VectorXd::Constant(1, 1.0), rng, dist);
  const Eigen::MatrixXd c = rbf.centres();
  EXPECT_NEAR(c.col(0).mean(), 5.0, 0.02);
  EXPECT_NEAR(c.col(1).mean(), -3.0, 0.01);
  EXPECT_NEAR(std::sqrt((c.col(0).array() - 5.0).square().mean()), 0.2, 0.02);
  rbf.randomise(rng);  // restarts keep drawing from it
  EXPECT_NEAR(rbf.centres().col(0).mean(), 5.0, 0.02);
}

TEST(Controllers, RandomiseFollowsTheReference) {
  envs::Rng rng(5);
  RbfController rbf = RbfController::reference_init(3, 1000, Eigen::Vector2d(1.0, 4.0), rng);
  rbf.randomise(rng);
  EXPECT_NEAR(std::sqrt(rbf.pseudo_targets().col(1).array().square().mean()), 0.4, 0.05);  // e / 10
  EXPECT_NEAR(rbf.lengthscales().mean(), 1.0, 0.1);
  const Eigen::VectorXd before = rbf.params();
  rbf.set_params(before);
  EXPECT_EQ(rbf.params(), before);
  Eigen::VectorXd bad = before;
  bad(0) = std::nan("");
  EXPECT_THROW(rbf.set_params(bad), std::invalid_argument);
  EXPECT_THROW(RbfController::reference_init(2, 3, Eigen::VectorXd::Constant(1, -1.0), rng), std::invalid_argument);
}

}  // namespace
}  // namespace safepilco::learn
