// The exporter, blob description, C array and host evaluation against hand-made policies (the
// end-to-end tests cover trained ones).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/blob_description.h"
#include "safepilco/cli/blob_file.h"
#include "safepilco/cli/c_array.h"
#include "safepilco/cli/evaluation.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/exporter.h"
#include "safepilco/cli/task_file.h"
#include "safepilco/learn/safety_schedule.h"

namespace safepilco::cli {
namespace {

namespace fs = std::filesystem;

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("safepilco-cli-export-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    policy_.kind = blob::PolicyKind::kLinear;
    policy_.state_dim = 4;
    policy_.action_dim = 1;
    policy_.input_mean = {0.f, 0.f, 0.f, 0.f};
    policy_.input_scale = {1.f, 1.f, 1.f, 1.f};
    policy_.amplitude = {1.f};
    // A stabilising PD law for the cart-pole: push towards the pole's lean.
    policy_.linear_weights = {0.5f, 4.0f, 0.5f, 0.8f};
    policy_.linear_bias = {0.f};
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::vector<std::uint8_t> export_with(const TaskFile& task, double risk, bool force) {
    ExportRequest request;
    request.policy = &policy_;
    request.task = &task;
    request.seed = 7;
    request.predicted_risk = risk;
    request.force = force;
    return build_blob(request);
  }

  std::string write_blob(const std::vector<std::uint8_t>& bytes) {
    const std::string path = (dir_ / "policy.blob").string();
    write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
    return path;
  }

  fs::path dir_;
  learn::ExportedPolicy policy_;
};

TEST_F(ExportTest, CertifiedBlobRoundTripsThroughTheLoader) {
  const TaskFile task = load_task("inverted-pendulum");
  const BlobFile blob = read_blob_file(write_blob(export_with(task, 0.0, false)));
  const nlohmann::json d = describe_blob(blob);
  EXPECT_EQ(d["metadata"]["task"], "inverted-pendulum");
  EXPECT_EQ(d["metadata"]["seed"], 7);
  EXPECT_TRUE(d["metadata"]["certified"].get<bool>());
  EXPECT_FALSE(d["metadata"]["export_forced"].get<bool>());
  EXPECT_EQ(d["policy"]["kind"], "linear");
  EXPECT_FLOAT_EQ(d["policy"]["weights"][0][1].get<float>(), 4.0f);
  const std::string text = format_blob_description(d);
  EXPECT_NE(text.find("certified"), std::string::npos) << text;
  EXPECT_NE(text.find("everything (no constraints)"), std::string::npos) << text;
}

TEST_F(ExportTest, RiskAboveEpsilonIsRefusedUnlessForced) {
  const TaskFile cars = load_task("safe-cars");
  try {
    export_with(cars, 0.2, false);
    FAIL();
  } catch (const CliError& error) {
    EXPECT_EQ(error.code(), ExitCode::kRiskAboveEpsilon);
    EXPECT_NE(std::string(error.what()).find("is not below the task's epsilon 0.05"), std::string::npos)
        << error.what();
  }
  // A risk exactly at epsilon: the trainer blocks it, so export refuses it too (one rule).
  EXPECT_EQ(learn::safety_check(cars.config.epsilon, 1.0, {cars.config.epsilon}).verdict, learn::SafetyVerdict::kBlock);
  EXPECT_THROW(export_with(cars, cars.config.epsilon, false), CliError);
  EXPECT_FALSE(
      describe_blob(read_blob_file(write_blob(export_with(cars, cars.config.epsilon, true))))["metadata"]["certified"]
          .get<bool>());
  const BlobFile blob = read_blob_file(write_blob(export_with(cars, 0.2, true)));
  const nlohmann::json d = describe_blob(blob);
  EXPECT_FALSE(d["metadata"]["certified"].get<bool>());
  EXPECT_TRUE(d["metadata"]["export_forced"].get<bool>());
  EXPECT_FLOAT_EQ(d["metadata"]["predicted_risk"].get<float>(), 0.2f);
  EXPECT_FLOAT_EQ(d["metadata"]["epsilon"].get<float>(), 0.05f);
  EXPECT_EQ(d["gate"]["safe_set_text"], "x[0] outside [-1, 1] or x[2] outside [-1, 1]");
  EXPECT_NE(format_blob_description(d).find("NOT certified, export forced"), std::string::npos);
}

TEST_F(ExportTest, CorruptOrTruncatedBlobIsRefusedNamingTheReason) {
  std::vector<std::uint8_t> bytes = export_with(load_task("inverted-pendulum"), 0.0, false);
  bytes[40] ^= 0x10;
  try {
    read_blob_file(write_blob(bytes));
    FAIL();
  } catch (const CliError& error) {
    EXPECT_EQ(error.code(), ExitCode::kInvalidBlob);
    EXPECT_NE(std::string(error.what()).find("crc_mismatch"), std::string::npos) << error.what();
  }
  bytes.resize(20);
  EXPECT_THROW(read_blob_file(write_blob(bytes)), CliError);
}

TEST_F(ExportTest, PolicyJsonRoundTripsExactly) {
  policy_.linear_weights[1] = 0.1f;  // not exact in decimal
  const learn::ExportedPolicy back = exported_policy_from_json(exported_policy_json(policy_), "policy.json");
  EXPECT_EQ(back.linear_weights, policy_.linear_weights);
  nlohmann::json broken = exported_policy_json(policy_);
  broken["linear_weights"].erase(0);
  try {
    exported_policy_from_json(broken, "policy.json");
    FAIL();
  } catch (const CliError& error) {
    EXPECT_NE(std::string(error.what()).find("linear_weights: expected 4 values, got 3"), std::string::npos)
        << error.what();
  }
}

TEST_F(ExportTest, CArrayHoldsTheBytes) {
  const std::vector<std::uint8_t> bytes = {0x53, 0x50, 0x43, 0x42, 0xff};
  const CArraySource files = render_c_array(bytes, "my_blob", "policy.h", "test");
  EXPECT_NE(files.header.find("extern const unsigned char my_blob[5];"), std::string::npos) << files.header;
  EXPECT_NE(files.header.find("extern const unsigned int my_blob_size;"), std::string::npos);
  EXPECT_NE(files.source.find("#include \"policy.h\""), std::string::npos);
  EXPECT_NE(files.source.find("0x53, 0x50, 0x43, 0x42, 0xff,"), std::string::npos) << files.source;
  EXPECT_NE(files.source.find("my_blob_size = 5u;"), std::string::npos);
  EXPECT_THROW(render_c_array(bytes, "9bad", "policy.h", ""), CliError);
}

TEST_F(ExportTest, HostEvaluationRunsTheGateAndRefusesOtherDimensions) {
  const TaskFile task = load_task("inverted-pendulum");
  const BlobFile blob = read_blob_file(write_blob(export_with(task, 0.0, false)));
  const auto plant = make_plant(task);
  EvalOptions options;
  options.episodes = 2;
  options.steps = 20;
  const EvalReport report = evaluate_blob(blob, task, *plant, options);
  ASSERT_EQ(report.episodes.size(), 2u);
  EXPECT_GT(report.steps, 0);
  EXPECT_EQ(report.violations, 0);
  // Deterministic: the same seed gives the same returns.
  const EvalReport again = evaluate_blob(blob, task, *make_plant(task), options);
  EXPECT_EQ(again.mean_return, report.mean_return);

  const TaskFile bas = load_task("bas");
  try {
    evaluate_blob(blob, bas, *make_plant(bas), options);
    FAIL();
  } catch (const CliError& error) {
    EXPECT_EQ(error.code(), ExitCode::kMismatch);
    EXPECT_NE(std::string(error.what()).find("state dim 4"), std::string::npos) << error.what();
  }
}

TEST(AtomicFile, ReplacesWholeFilesAndReportsUnwritablePaths) {
  const fs::path dir = fs::temp_directory_path() / ("safepilco-cli-atomic-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "f.txt").string();
  write_file_atomically(path, "first");
  write_file_atomically(path, "second");
  EXPECT_EQ(read_file_bytes(path, "file", 16), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporaries left
  // A regular file as a parent directory cannot be written, even by root.
  try {
    write_file_atomically((dir / "f.txt" / "x").string(), "x");
    FAIL();
  } catch (const CliError& error) {
    EXPECT_EQ(error.code(), ExitCode::kOutput);
  }
  EXPECT_THROW(ensure_writable_directory((dir / "f.txt" / "sub").string()), CliError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace safepilco::cli
