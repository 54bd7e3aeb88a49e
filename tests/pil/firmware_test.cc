// The PIL path end to end on one emulated board (the board and firmware are the command-line
// arguments): boot, closed-loop control of a plant with the device's actions checked against the
// host's evaluation of the same blob, corrupt and truncated frames, blob updates over the link
// (good, corrupt, truncated, mismatched), and QEMU failures (death, stall) without stray
// processes. Exits with 77 (CTest SKIP_RETURN_CODE) when the firmware has not been built, with 1
// when the environment variable CI is set.
#include <dirent.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "safepilco/blob_error.h"
#include "safepilco/policy_store.h"
#include "safepilco/envs/registry.h"
#include "safepilco/pil/pil.h"
#include "safepilco/pil/session.h"
#include "safepilco/pil_plant_config.h"
#include "safepilco/predictive_gate.h"
#include "blob_fixtures.h"

namespace pil = safepilco::pil;

namespace {

std::string g_board;
std::filesystem::path g_firmware;
std::filesystem::path g_demo_firmware;  // the same application with a built-in blob

pil::SessionOptions session_options() {
  pil::SessionOptions options;
  options.board = g_board;
  options.firmware = g_firmware;
  return options;
}

std::uint8_t type_of(pil::MessageType type) { return static_cast<std::uint8_t>(type); }

// Child processes of this test process (a stray QEMU would be one).
int child_processes() {
  int children = 0;
  const std::string self = std::to_string(::getpid());
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    std::ifstream stat(entry.path() / "stat");
    std::string pid, name, state, ppid;
    if (stat >> pid >> name >> state >> ppid && ppid == self) ++children;
  }
  return children;
}

bool near(float device, float host) { return std::fabs(device - host) <= 1e-5f * std::fmax(1.0f, std::fabs(host)); }

// Mountain car: 2 states, 1 action in [-1, 1]; the policy normalises its inputs to unit range.
constexpr float kMountainCarMean[] = {-0.3f, 0.0f};
constexpr float kMountainCarScale[] = {0.9f, 0.07f};
safepilco::SyntheticPolicy mountain_car_policy(std::uint32_t seed) {
  safepilco::SyntheticPolicy spec{"pil-test", 2, 1, 25};
  spec.seed = seed;
  spec.amplitude = 1.0f;
  spec.input_mean = kMountainCarMean;
  spec.input_scale = kMountainCarScale;
  return spec;
}

std::vector<float> step_actions(pil::PilSession& session, const std::vector<std::vector<float>>& states) {
  std::vector<float> actions;
  for (const auto& state : states) actions.push_back(session.step(state).action[0]);
  return actions;
}

// A kBlobChunk payload: u32 offset, then blob[offset, offset + size).
std::vector<std::uint8_t> chunk_payload(const std::vector<std::uint8_t>& blob, std::size_t offset, std::size_t size) {
  std::vector<std::uint8_t> payload(4 + size);
  pil::put_u32(payload.data(), static_cast<std::uint32_t>(offset));
  std::copy_n(blob.begin() + static_cast<std::ptrdiff_t>(offset), size, payload.begin() + 4);
  return payload;
}

const std::vector<std::vector<float>> kProbeStates = {{-0.5f, 0.0f}, {0.1f, 0.03f}, {-1.0f, -0.05f}};

}  // namespace

TEST(PilFirmware, BootsAndIntroducesItself) {
  pil::PilSession session(session_options());
  const pil::HelloReply& hello = session.boot_hello();
  EXPECT_STREQ(hello.board, g_board.c_str());
  EXPECT_EQ(hello.protocol_version, pil::kProtocolVersion);
  EXPECT_FALSE(hello.configured);
  EXPECT_EQ(hello.policy_source, pil::PolicySource::kFallback);
  EXPECT_EQ(hello.max_state_dim, safepilco::kMaxStateDim);
  EXPECT_GT(hello.max_blob_size, 1000u);
  EXPECT_EQ(session.shutdown(), 0);
}

TEST(PilFirmware, ClosedLoopMatchesTheHostEvaluationOfTheSameBlob) {
  const std::vector<std::uint8_t> blob = pil_test::make_blob(mountain_car_policy(3));
  auto plant = safepilco::envs::make_env("mountain-car");
  pil::PilOptions options;
  options.board = g_board;
  options.firmware = g_firmware;
  options.episodes = 2;
  options.steps_per_episode = 60;
  options.seed = 11;
  const int children_before = child_processes();
  const pil::PilReport report = pil::run_pil(*plant, blob, options);
  EXPECT_EQ(child_processes(), children_before);

  ASSERT_EQ(report.episodes.size(), 2u);
  EXPECT_NE(report.content_id, 0u);
  EXPECT_GT(report.instructions.min, 0u);
  EXPECT_LE(report.instructions.min, report.instructions.median);
  EXPECT_LE(report.instructions.median, report.instructions.max);

  // The host runs the same Controller on the same states: the device's actions agree to float32
  // precision, step by step (gate state included, so states go in in the same order).
  pil::PlantConfig plant_config = pil_test::plant_config(2, 1, 1.0f);
  for (const pil::EpisodeReport& episode : report.episodes) {
    ASSERT_GT(episode.steps, 0);
    safepilco::Controller host(pil::controller_config(plant_config));
    ASSERT_TRUE(host.load(blob.data(), blob.size()).ok());
    for (const pil::StepRecord& step : episode.trace) {
      float action = 0.0f;
      const safepilco::StepStatus status = host.step(step.state.data(), &action);
      ASSERT_EQ(step.action.size(), 1u);
      EXPECT_TRUE(near(step.action[0], action)) << "device " << step.action[0] << " host " << action;
      EXPECT_EQ(step.fallback_reason, static_cast<std::uint8_t>(status.fallback));
      EXPECT_EQ(step.adjustments, status.adjustments);
    }
  }

  // Closed loop on the host: same plant, same seeds; returns agree to float32 tolerance.
  for (std::size_t e = 0; e < report.episodes.size(); ++e) {
    safepilco::Controller host(pil::controller_config(plant_config));
    ASSERT_TRUE(host.load(blob.data(), blob.size()).ok());
    Eigen::VectorXd x = plant->reset(options.seed + e);
    double host_return = 0.0;
    for (int t = 0; t < report.episodes[e].steps; ++t) {
      const float state[2] = {static_cast<float>(x[0]), static_cast<float>(x[1])};
      float action = 0.0f;
      host.step(state, &action);
      const safepilco::envs::StepResult result = plant->step(Eigen::VectorXd::Constant(1, action));
      host_return += result.reward;
      x = result.observation;
    }
    EXPECT_NEAR(report.episodes[e].episode_return, host_return, 1e-4 * std::fmax(1.0, std::fabs(host_return)));
  }
}

TEST(PilFirmware, CorruptFramesGetErrorRepliesAndTheLoopContinues) {
  pil::PilSession session(session_options());
  session.configure(pil_test::plant_config(2, 1, 1.0f));
  ASSERT_EQ(session.upload(pil_test::make_blob(mountain_car_policy(5))).blob_error, 0);
  const std::vector<float> before = step_actions(session, kProbeStates);

  std::vector<std::uint8_t> payload(8);
  pil::put_f32(payload.data(), 0.1f);
  pil::put_f32(payload.data() + 4, 0.0f);
  std::vector<std::uint8_t> good(pil::kMaxFrameSize);
  good.resize(pil::encode_frame(type_of(pil::MessageType::kStep), 200, payload.data(), payload.size(), good.data(),
                                good.size()));

  SCOPED_TRACE("bad crc");
  std::vector<std::uint8_t> bad_crc = good;
  bad_crc[8] ^= 0x10;
  pil::Reply reply = session.send_raw(bad_crc);
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kBadCrc);
  EXPECT_EQ(reply.error().request_type, type_of(pil::MessageType::kStep));

  SCOPED_TRACE("bad length");
  std::vector<std::uint8_t> bad_length = good;
  pil::put_u16(bad_length.data() + 4, 0xffff);
  reply = session.send_raw(std::vector<std::uint8_t>(bad_length.begin(), bad_length.begin() + 6));
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kBadLength);

  SCOPED_TRACE("truncated");
  // Truncated: the firmware's inter-byte timeout drops it and says so.
  reply = session.send_raw(std::vector<std::uint8_t>(good.begin(), good.begin() + 9));
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kFrameTimeout);

  reply = session.request(static_cast<pil::MessageType>(0x42));
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kUnknownType);

  reply = session.request(pil::MessageType::kStep, std::vector<std::uint8_t>(12));  // 3 states, plant has 2
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kBadPayloadSize);

  reply = session.request(pil::MessageType::kBlobCommit);  // no upload in progress
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kNoUpload);

  session.write_raw(std::vector<std::uint8_t>(40, 0xAA));  // line noise: skipped, no reply

  // Nothing of this touched the controller: the same states give the same actions.
  EXPECT_EQ(step_actions(session, kProbeStates), before);
  EXPECT_EQ(session.shutdown(), 0);
}

TEST(PilFirmware, StepBeforeConfigureIsRefused) {
  pil::PilSession session(session_options());
  const pil::Reply reply = session.request(pil::MessageType::kStep, std::vector<std::uint8_t>(8));
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kNotConfigured);
  pil::PlantConfig bad = pil_test::plant_config(2, 1, 1.0f);
  bad.action_lo[0] = 2.0f;  // lo > hi
  std::vector<std::uint8_t> payload(pil::kMaxPayload);
  payload.resize(pil::encode_plant_config(bad, payload.data()));
  const pil::Reply refused = session.request(pil::MessageType::kConfigure, payload);
  ASSERT_TRUE(refused.is_error());
  EXPECT_EQ(refused.error().error, pil::LinkError::kBadConfig);
  EXPECT_EQ(session.shutdown(), 0);
}

TEST(PilFirmware, BlobUpdatesSwapOnlyValidatedBlobs) {
  pil::PilSession session(session_options());
  session.configure(pil_test::plant_config(2, 1, 1.0f));
  const std::vector<std::uint8_t> first = pil_test::make_blob(mountain_car_policy(7));
  const pil::CommitReply installed = session.upload(first);
  ASSERT_EQ(installed.blob_error, 0);
  EXPECT_EQ(installed.policy_source, pil::PolicySource::kUploaded);
  const std::vector<float> running = step_actions(session, kProbeStates);

  // Corrupt upload: one flipped bit. The loader refuses it; the running policy stays.
  std::vector<std::uint8_t> corrupt = pil_test::make_blob(mountain_car_policy(8));
  corrupt[corrupt.size() / 2] ^= 0x04;
  const pil::CommitReply refused = session.upload(corrupt);
  EXPECT_EQ(refused.blob_error, static_cast<std::uint8_t>(safepilco::BlobError::kCrcMismatch));
  EXPECT_EQ(refused.content_id, installed.content_id);
  EXPECT_EQ(step_actions(session, kProbeStates), running);

  // Truncated upload: announced size, fewer bytes, commit. Refused before the loader runs.
  const std::vector<std::uint8_t> second = pil_test::make_blob(mountain_car_policy(9));
  std::vector<std::uint8_t> begin(4);
  pil::put_u32(begin.data(), static_cast<std::uint32_t>(second.size()));
  ASSERT_FALSE(session.request(pil::MessageType::kBlobBegin, begin).is_error());
  ASSERT_FALSE(session.request(pil::MessageType::kBlobChunk, chunk_payload(second, 0, 100)).is_error());
  pil::Reply reply = session.request(pil::MessageType::kBlobCommit);
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kUploadIncomplete);
  EXPECT_EQ(step_actions(session, kProbeStates), running);

  // A blob truncated by the host (a complete upload of too few bytes) reaches the loader.
  const pil::CommitReply short_blob = session.upload(std::vector<std::uint8_t>(second.begin(), second.end() - 10));
  EXPECT_EQ(short_blob.blob_error, static_cast<std::uint8_t>(safepilco::BlobError::kTruncated));
  EXPECT_EQ(step_actions(session, kProbeStates), running);

  // Out-of-order chunk.
  ASSERT_FALSE(session.request(pil::MessageType::kBlobBegin, begin).is_error());
  reply = session.request(pil::MessageType::kBlobChunk, chunk_payload(second, 50, 10));
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kChunkOutOfOrder);

  // Oversized announcement.
  pil::put_u32(begin.data(), session.boot_hello().max_blob_size + 1);
  reply = session.request(pil::MessageType::kBlobBegin, begin);
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kBlobTooLarge);

  // Valid blob for another plant (3 states): refused by the controller.
  safepilco::SyntheticPolicy other = mountain_car_policy(10);
  other.state_dim = 3;
  other.input_mean = nullptr;
  other.input_scale = nullptr;
  EXPECT_EQ(session.upload(pil_test::make_blob(other)).blob_error,
            static_cast<std::uint8_t>(safepilco::BlobError::kDimsMismatch));
  EXPECT_EQ(step_actions(session, kProbeStates), running);

  // A good second blob swaps in.
  const pil::CommitReply swapped = session.upload(second);
  ASSERT_EQ(swapped.blob_error, 0);
  EXPECT_NE(swapped.content_id, installed.content_id);
  EXPECT_NE(step_actions(session, kProbeStates), running);
  EXPECT_EQ(session.shutdown(), 0);
}

// The update service's requests (safepilco upload drives them through a serial port: tests/cli
// upload_test.cc): blob-store needs no configuration, writes the policy store and runs the blob
// as boot would; blob-commit still needs a configuration.
TEST(PilFirmware, BlobStoreWritesTheStoreAndRunsTheBlob) {
  pil::PilSession session(session_options());
  ASSERT_FALSE(session.boot_hello().configured);
  const std::vector<std::uint8_t> blob = pil_test::make_blob(mountain_car_policy(21));
  const auto send = [&](const std::vector<std::uint8_t>& bytes) {
    ASSERT_FALSE(session.request(pil::MessageType::kBlobBegin, pil::blob_begin_payload(bytes)).is_error());
    for (std::size_t offset = 0; offset < bytes.size(); offset += pil::kMaxChunkData) {
      ASSERT_FALSE(session.request(pil::MessageType::kBlobChunk, pil::blob_chunk_payload(bytes, offset)).is_error());
    }
  };
  pil::Reply reply = session.request(pil::MessageType::kBlobStore);
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kNoUpload);
  send(blob);
  reply = session.request(pil::MessageType::kBlobCommit);  // RAM-only commit: needs a plant
  ASSERT_TRUE(reply.is_error());
  EXPECT_EQ(reply.error().error, pil::LinkError::kNotConfigured);

  send(blob);
  reply = session.request(pil::MessageType::kBlobStore);
  pil::StoreReply stored;
  ASSERT_FALSE(reply.is_error());
  ASSERT_TRUE(pil::decode_store_reply(reply.payload.data(), reply.payload.size(), stored));
  EXPECT_EQ(stored.store_error, 0);
  EXPECT_EQ(stored.slot, static_cast<std::uint8_t>(safepilco::StoreSource::kSlotA));
  EXPECT_EQ(stored.sequence, 1u);
  EXPECT_GT(stored.instructions, 0u);
  EXPECT_EQ(stored.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(stored.state_dim, 2);
  EXPECT_EQ(stored.action_dim, 1);
  const pil::HelloReply hello = session.hello();
  EXPECT_TRUE(hello.configured);
  EXPECT_EQ(hello.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(hello.content_id, stored.content_id);
  EXPECT_EQ(session.step({0.0f, 0.0f}).fallback_reason, 0);

  // A corrupt blob: the loader's verdict, flash and the running policy untouched.
  std::vector<std::uint8_t> corrupt = pil_test::make_blob(mountain_car_policy(22));
  corrupt[corrupt.size() / 2] ^= 0x04;
  send(corrupt);
  reply = session.request(pil::MessageType::kBlobStore);
  pil::StoreReply refused;
  ASSERT_TRUE(pil::decode_store_reply(reply.payload.data(), reply.payload.size(), refused));
  EXPECT_EQ(refused.store_error, static_cast<std::uint8_t>(safepilco::StoreError::kBlobRefused));
  EXPECT_EQ(refused.blob_error, static_cast<std::uint8_t>(safepilco::BlobError::kCrcMismatch));
  EXPECT_EQ(refused.content_id, stored.content_id);

  // A configuration re-installs the stored blob where it fits the plant, and not where not.
  EXPECT_EQ(session.configure(pil_test::plant_config(2, 1, 1.0f)).policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(session.configure(pil_test::plant_config(3, 1, 1.0f)).policy_source, pil::PolicySource::kFallback);
  EXPECT_EQ(session.shutdown(), 0);
}

TEST(PilFirmware, GateInterventionsAreReported) {
  pil::PilSession session(session_options());
  session.configure(pil_test::plant_config(2, 1, 1.0f));
  safepilco::SyntheticPolicy spec = mountain_car_policy(12);
  safepilco::SafeSet& safe = spec.safe_set;  // position inside [-1, 0.5]
  safe.count = 1;
  safe.clauses[0].count = 1;
  safe.clauses[0].literals[0] = safepilco::Literal{0, safepilco::Relation::kInside, -1.0f, 0.5f};
  ASSERT_EQ(session.upload(pil_test::make_blob(spec)).blob_error, 0);
  session.reset_gate();
  EXPECT_EQ(session.step({0.0f, 0.0f}).fallback_reason, 0);
  const pil::StepReply outside = session.step({0.55f, 0.0f});
  EXPECT_EQ(outside.fallback_reason, static_cast<std::uint8_t>(safepilco::FallbackReason::kOutsideSafeSet));
  EXPECT_TRUE(outside.latched);
  EXPECT_EQ(outside.action[0], 0.0f);  // the constant fallback
  const pil::StepReply nan = session.step({std::nanf(""), 0.0f});
  EXPECT_EQ(nan.fallback_reason, static_cast<std::uint8_t>(safepilco::FallbackReason::kNonFiniteState));
  EXPECT_EQ(nan.interventions, 2u);
  session.reset_gate();
  const pil::StepReply again = session.step({0.0f, 0.0f});
  EXPECT_EQ(again.fallback_reason, 0);
  EXPECT_EQ(again.interventions, 0u);
  EXPECT_EQ(session.shutdown(), 0);
}

// The predictive gate on the blob's dynamics model: the MPS2 images judge, fall back and shrink
// as the host's Controller with the same configuration does, step by step; the netduinoplus2
// image has no room for the models and refuses to be configured for it.
TEST(PilFirmware, PredictiveGateRunsAsTheHostControllerRunsIt) {
  safepilco::SyntheticPolicy spec = mountain_car_policy(14);
  spec.model_points = 10;
  safepilco::SafeSet& safe = spec.safe_set;  // position at most 0.3
  safe.count = 1;
  safe.clauses[0].count = 1;
  safe.clauses[0].literals[0] = safepilco::Literal{0, safepilco::Relation::kAtMost, 0.0f, 0.3f};
  const std::vector<std::uint8_t> blob = pil_test::make_blob(spec);
  for (const safepilco::PredictiveGate mode :
       {safepilco::PredictiveGate::kFallback, safepilco::PredictiveGate::kShrink}) {
    SCOPED_TRACE(static_cast<int>(mode));
    pil::PlantConfig config = pil_test::plant_config(2, 1, 1.0f);
    config.predictive = static_cast<std::uint8_t>(mode);
    pil::PilSession session(session_options());
    if (g_board.rfind("mps2-", 0) != 0) {
      try {
        session.configure(config);
        ADD_FAILURE() << g_board << " accepted the predictive gate";
      } catch (const pil::PilError& error) {
        EXPECT_NE(std::string(error.what()).find("has no predictive gate"), std::string::npos) << error.what();
      }
      return;  // the session ended QEMU with its error
    }
    session.configure(config);
    ASSERT_EQ(session.upload(blob).blob_error, 0);
    session.reset_gate();

    safepilco::ControllerConfig host_config = pil::controller_config(config);
    const auto models = std::make_unique<safepilco::GateModel[]>(2);
    host_config.gate_models = models.get();
    host_config.predictive_step = safepilco::predictive_gate_step;
    ASSERT_EQ(safepilco::validate(host_config), safepilco::ConfigError::kOk);
    const auto host = std::make_unique<safepilco::Controller>(host_config);
    ASSERT_TRUE(host->load(blob.data(), blob.size()).ok());
    int judged_unsafe = 0, passed = 0;
    for (int i = 0; i < 80; ++i) {  // positions -0.5 .. 0.29, all inside the safe set
      const std::vector<float> state = {-0.5f + 0.01f * static_cast<float>(i), 0.02f};
      const pil::StepReply device = session.step(state);
      float action = 0.0f;
      const safepilco::StepStatus status = host->step(state.data(), &action);
      EXPECT_TRUE(near(device.action[0], action))
          << "step " << i << ": device " << device.action[0] << " host " << action;
      EXPECT_EQ(device.fallback_reason, static_cast<std::uint8_t>(status.fallback)) << "step " << i;
      EXPECT_EQ(device.adjustments, status.adjustments) << "step " << i;
      const bool unsafe = status.fallback == safepilco::FallbackReason::kPredictedUnsafe ||
                          (status.adjustments & safepilco::kAdjustShrunk) != 0;
      judged_unsafe += unsafe ? 1 : 0;
      passed += unsafe ? 0 : 1;
    }
    EXPECT_GT(judged_unsafe, 0) << "the probe never reaches the gate";
    EXPECT_GT(passed, 0);
    EXPECT_EQ(host->counters().predicted_unsafe + host->counters().shrunk, static_cast<std::uint32_t>(judged_unsafe));
    EXPECT_EQ(session.shutdown(), 0);
  }
}

TEST(PilFirmware, BuiltInBlobRunsFromBootUntilReconfigured) {
  pil::SessionOptions options = session_options();
  options.firmware = g_demo_firmware;
  pil::PilSession session(options);
  const pil::HelloReply& boot = session.boot_hello();
  EXPECT_TRUE(boot.configured);
  EXPECT_EQ(boot.state_dim, 2);
  EXPECT_EQ(boot.action_dim, 1);
  EXPECT_EQ(boot.policy_source, pil::PolicySource::kBuiltIn);
  EXPECT_EQ(boot.builtin_blob_error, 0);
  EXPECT_NE(boot.content_id, 0u);
  const pil::StepReply step = session.step({0.1f, 0.0f});
  EXPECT_EQ(step.fallback_reason, 0);
  EXPECT_LE(std::fabs(step.action[0]), 2.0f);  // squash bound of the demo blob

  // A plant of the blob's dims keeps the built-in blob; another plant refuses it.
  EXPECT_EQ(session.configure(pil_test::plant_config(2, 1, 1.0f)).policy_source, pil::PolicySource::kBuiltIn);
  const pil::HelloReply other = session.configure(pil_test::plant_config(3, 1, 1.0f));
  EXPECT_EQ(other.policy_source, pil::PolicySource::kFallback);
  EXPECT_EQ(other.builtin_blob_error, static_cast<std::uint8_t>(safepilco::BlobError::kDimsMismatch));
  EXPECT_EQ(session.step({0.0f, 0.0f, 0.0f}).fallback_reason,
            static_cast<std::uint8_t>(safepilco::FallbackReason::kNoPolicy));
  EXPECT_EQ(session.shutdown(), 0);
}

namespace {
// A stand-in for qemu-system-arm: a shell script, to fake a QEMU that dies or stalls.
std::filesystem::path fake_qemu(const std::string& name, const std::string& body) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("safepilco-pil-" + name + "-" + std::to_string(::getpid()));
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

// The PilError message a session with these options ends in ("" if it started).
std::string session_error(const pil::SessionOptions& options) {
  try {
    pil::PilSession session(options);
  } catch (const pil::PilError& error) {
    return error.what();
  }
  return "";
}
}  // namespace

TEST(PilFirmware, DeadOrStalledQemuGivesAClearErrorAndNoStrayProcess) {
  const int children_before = child_processes();
  pil::SessionOptions options = session_options();
  options.boot_timeout = std::chrono::milliseconds(1500);

  options.qemu = fake_qemu("dies", "echo 'qemu: something broke' >&2; exit 3").string();
  std::string message = session_error(options);
  EXPECT_NE(message.find("exited with status 3"), std::string::npos) << message;
  EXPECT_NE(message.find("something broke"), std::string::npos) << message;
  std::filesystem::remove(options.qemu);

  options.qemu = fake_qemu("stalls", "exec sleep 60").string();
  message = session_error(options);
  EXPECT_NE(message.find("no reply to hello at boot within 1500 ms"), std::string::npos) << message;
  std::filesystem::remove(options.qemu);

  options.qemu = "safepilco-no-such-qemu";
  message = session_error(options);
  EXPECT_NE(message.find("exec of qemu-system-arm failed"), std::string::npos) << message;

  options = session_options();
  options.firmware = "/nonexistent/safepilco-pil.elf";
  message = session_error(options);
  EXPECT_NE(message.find("firmware image not found: /nonexistent/safepilco-pil.elf"), std::string::npos) << message;
  EXPECT_EQ(child_processes(), children_before);
}

TEST(PilFirmware, RefusedBlobIsAClearRunPilError) {
  std::vector<std::uint8_t> blob = pil_test::make_blob(mountain_car_policy(13));
  blob[0] ^= 0xff;  // magic
  auto plant = safepilco::envs::make_env("mountain-car");
  pil::PilOptions options;
  options.board = g_board;
  options.firmware = g_firmware;
  try {
    pil::run_pil(*plant, blob, options);
    ADD_FAILURE() << "a corrupt blob must not run";
  } catch (const pil::PilError& error) {
    EXPECT_NE(std::string(error.what()).find("bad_magic"), std::string::npos) << error.what();
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s <board> <firmware.elf> <demo-firmware.elf>\n", argv[0]);
    return 2;
  }
  g_board = argv[1];
  g_firmware = argv[2];
  g_demo_firmware = argv[3];
  if (!std::filesystem::is_regular_file(g_firmware)) {
    std::printf(
        "SKIP: no PIL firmware for %s at %s. Build the cross preset first "
        "(cmake --preset %s && cmake --build --preset %s), see docs/pil.md.\n",
        g_board.c_str(), g_firmware.c_str(), g_board == "mps2-an385" ? "cortex-m3" : "cortex-m4f",
        g_board == "mps2-an385" ? "cortex-m3" : "cortex-m4f");
    // In CI (CI set, as CI services do) a missing firmware is a broken pipeline, not a skip.
    if (std::getenv("CI") != nullptr) {
      std::printf("FAIL: CI is set, so the firmware must have been built\n");
      return 1;
    }
    return 77;
  }
  return RUN_ALL_TESTS();
}
