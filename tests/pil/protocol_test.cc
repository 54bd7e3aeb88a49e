// The PIL frame codec on the host: round trips, and every way a frame can be damaged on the
// link is detected (CRC, length, truncation) with the decoder resynchronising afterwards.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

#include "safepilco/pil_plant_config.h"
#include "safepilco/pil_protocol.h"

namespace pil = safepilco::pil;
using Status = pil::FrameDecoder::Status;

namespace {

std::vector<std::uint8_t> encode(std::uint8_t type, std::uint8_t sequence, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> frame(pil::kMaxFrameSize);
  frame.resize(pil::encode_frame(type, sequence, payload.data(), payload.size(), frame.data(), frame.size()));
  return frame;
}

// Feeds bytes; returns the status after the last byte that completed or refused a frame.
Status feed(pil::FrameDecoder& decoder, const std::vector<std::uint8_t>& bytes) {
  Status last = Status::kNeedMore;
  for (const std::uint8_t byte : bytes) {
    const Status status = decoder.push(byte);
    if (status != Status::kNeedMore) last = status;
  }
  return last;
}

std::vector<std::uint8_t> payload_of(std::size_t size) {
  std::vector<std::uint8_t> payload(size);
  for (std::size_t i = 0; i < size; ++i) payload[i] = static_cast<std::uint8_t>(i * 37 + 11);
  return payload;
}

}  // namespace

TEST(PilProtocol, FrameRoundTripsForEveryPayloadSize) {
  for (std::size_t size : {std::size_t{0}, std::size_t{1}, std::size_t{40}, pil::kMaxPayload}) {
    const std::vector<std::uint8_t> payload = payload_of(size);
    const std::vector<std::uint8_t> frame = encode(0x03, 7, payload);
    ASSERT_EQ(frame.size(), pil::kFrameHeaderSize + size + pil::kFrameCrcSize);
    pil::FrameDecoder decoder;
    ASSERT_EQ(feed(decoder, frame), Status::kFrame);
    EXPECT_EQ(decoder.frame().type, 0x03);
    EXPECT_EQ(decoder.frame().sequence, 7);
    ASSERT_EQ(decoder.frame().length, size);
    EXPECT_TRUE(std::equal(payload.begin(), payload.end(), decoder.frame().payload));
  }
}

TEST(PilProtocol, EncoderRefusesOversizedPayloadAndSmallBuffer) {
  const std::vector<std::uint8_t> payload = payload_of(pil::kMaxPayload + 1);
  std::vector<std::uint8_t> out(pil::kMaxFrameSize + 16);
  EXPECT_EQ(pil::encode_frame(1, 0, payload.data(), payload.size(), out.data(), out.size()), 0u);
  EXPECT_EQ(pil::encode_frame(1, 0, payload.data(), 10, out.data(), 19), 0u);
  EXPECT_EQ(pil::encode_frame(1, 0, payload.data(), 10, out.data(), 20), 20u);
}

TEST(PilProtocol, EverySingleBitFlipIsDetected) {
  const std::vector<std::uint8_t> frame = encode(0x03, 42, payload_of(24));
  for (std::size_t byte = 0; byte < frame.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> damaged = frame;
      damaged[byte] ^= static_cast<std::uint8_t>(1u << bit);
      pil::FrameDecoder decoder;
      Status status = feed(decoder, damaged);
      // A damaged length field may leave the decoder waiting for more bytes: the firmware's
      // inter-byte timeout ends that wait.
      if (status == Status::kNeedMore && decoder.mid_frame()) status = decoder.timeout();
      EXPECT_NE(status, Status::kFrame) << "byte " << byte << " bit " << bit;
      // Whatever happened, the next intact frame decodes.
      EXPECT_EQ(feed(decoder, frame), Status::kFrame) << "byte " << byte << " bit " << bit;
    }
  }
}

TEST(PilProtocol, CrcMismatchNamesTypeAndSequence) {
  std::vector<std::uint8_t> frame = encode(0x05, 9, payload_of(8));
  frame.back() ^= 0x80;
  pil::FrameDecoder decoder;
  ASSERT_EQ(feed(decoder, frame), Status::kError);
  EXPECT_EQ(decoder.error(), pil::LinkError::kBadCrc);
  EXPECT_EQ(decoder.error_type(), 0x05);
  EXPECT_EQ(decoder.error_sequence(), 9);
}

TEST(PilProtocol, LengthAboveMaximumIsRefusedAtTheHeader) {
  std::vector<std::uint8_t> header = {pil::kSync0, pil::kSync1, 0x03, 1, 0, 0};
  pil::put_u16(header.data() + 4, static_cast<std::uint16_t>(pil::kMaxPayload + 1));
  pil::FrameDecoder decoder;
  ASSERT_EQ(feed(decoder, header), Status::kError);
  EXPECT_EQ(decoder.error(), pil::LinkError::kBadLength);
  EXPECT_FALSE(decoder.mid_frame());
}

TEST(PilProtocol, TruncatedFrameTimesOutAndTheNextFrameDecodes) {
  const std::vector<std::uint8_t> frame = encode(0x03, 3, payload_of(16));
  pil::FrameDecoder decoder;
  for (std::size_t cut = 1; cut < frame.size(); ++cut) {
    ASSERT_EQ(feed(decoder, std::vector<std::uint8_t>(frame.begin(), frame.begin() + static_cast<long>(cut))),
              Status::kNeedMore);
    ASSERT_TRUE(decoder.mid_frame());
    ASSERT_EQ(decoder.timeout(), Status::kError);
    EXPECT_EQ(decoder.error(), pil::LinkError::kFrameTimeout);
    EXPECT_EQ(decoder.error_sequence(), cut > 3 ? 3 : 0);
    ASSERT_EQ(feed(decoder, frame), Status::kFrame) << "cut at " << cut;
  }
}

TEST(PilProtocol, GarbageBeforeAFrameIsSkipped) {
  std::vector<std::uint8_t> bytes = {0x00, 0xff, pil::kSync0, 0x12, pil::kSync0, pil::kSync0};
  const std::vector<std::uint8_t> frame = encode(0x01, 5, {});
  bytes.insert(bytes.end(), frame.begin(), frame.end());
  pil::FrameDecoder decoder;
  ASSERT_EQ(feed(decoder, bytes), Status::kFrame);
  EXPECT_EQ(decoder.frame().sequence, 5);
}

TEST(PilProtocol, PayloadCodecsRoundTrip) {
  std::uint8_t buffer[pil::kMaxPayload];

  pil::PlantConfig plant;
  plant.state_dim = 3;
  plant.action_dim = 2;
  plant.accept_forced_export = true;
  plant.predictive = 2;
  plant.action_lo[1] = -2.5f;
  plant.gain[5] = 0.25f;
  plant.setpoint[2] = 3.0f;
  pil::PlantConfig plant_back;
  const std::size_t plant_size = pil::encode_plant_config(plant, buffer);
  ASSERT_TRUE(pil::decode_plant_config(buffer, plant_size, plant_back));
  EXPECT_EQ(plant_back.state_dim, 3);
  EXPECT_TRUE(plant_back.accept_forced_export);
  EXPECT_EQ(plant_back.predictive, 2);
  EXPECT_EQ(pil::controller_config(plant_back).predictive, safepilco::PredictiveGate::kShrink);
  EXPECT_EQ(plant_back.action_lo[1], -2.5f);
  EXPECT_EQ(plant_back.gain[5], 0.25f);
  EXPECT_EQ(plant_back.setpoint[2], 3.0f);
  EXPECT_FALSE(pil::decode_plant_config(buffer, plant_size - 1, plant_back));

  pil::StepReply step;
  step.fallback_reason = 3;
  step.adjustments = 1;
  step.latched = true;
  step.action_dim = 2;
  step.instructions = 123456;
  step.interventions = 7;
  step.action[1] = -0.5f;
  pil::StepReply step_back;
  const std::size_t step_size = pil::encode_step_reply(step, buffer);
  ASSERT_TRUE(pil::decode_step_reply(buffer, step_size, step_back));
  EXPECT_EQ(step_back.instructions, 123456u);
  EXPECT_EQ(step_back.interventions, 7u);
  EXPECT_TRUE(step_back.latched);
  EXPECT_EQ(step_back.action[1], -0.5f);
  EXPECT_FALSE(pil::decode_step_reply(buffer, step_size + 4, step_back));

  pil::HelloReply hello;
  std::strcpy(hello.board, "mps2-an386");
  hello.max_blob_size = 3000;
  hello.policy_source = pil::PolicySource::kUploaded;
  hello.content_id = 0x0123456789abcdefull;
  pil::HelloReply hello_back;
  ASSERT_TRUE(pil::decode_hello_reply(buffer, pil::encode_hello_reply(hello, buffer), hello_back));
  EXPECT_STREQ(hello_back.board, "mps2-an386");
  EXPECT_EQ(hello_back.max_blob_size, 3000u);
  EXPECT_EQ(hello_back.policy_source, pil::PolicySource::kUploaded);
  EXPECT_EQ(hello_back.content_id, 0x0123456789abcdefull);

  pil::CommitReply commit;
  commit.blob_error = 8;
  commit.offset = 77;
  commit.content_id = 99;
  pil::CommitReply commit_back;
  ASSERT_TRUE(pil::decode_commit_reply(buffer, pil::encode_commit_reply(commit, buffer), commit_back));
  EXPECT_EQ(commit_back.blob_error, 8);
  EXPECT_EQ(commit_back.offset, 77u);
  EXPECT_EQ(commit_back.content_id, 99u);

  pil::StoreReply store;
  store.store_error = 1;
  store.blob_error = 8;
  store.blob_field = 3;
  store.slot = 2;
  store.index = 513;
  store.offset = 1234;
  store.sequence = 7;
  store.instructions = 42773;
  store.policy_source = pil::PolicySource::kStored;
  store.content_id = 0xfedcba9876543210ull;
  pil::StoreReply store_back;
  const std::size_t store_size = pil::encode_store_reply(store, buffer);
  ASSERT_TRUE(pil::decode_store_reply(buffer, store_size, store_back));
  EXPECT_EQ(store_back.store_error, 1);
  EXPECT_EQ(store_back.blob_error, 8);
  EXPECT_EQ(store_back.blob_field, 3);
  EXPECT_EQ(store_back.slot, 2);
  EXPECT_EQ(store_back.index, 513);
  EXPECT_EQ(store_back.offset, 1234u);
  EXPECT_EQ(store_back.sequence, 7u);
  EXPECT_EQ(store_back.instructions, 42773u);
  EXPECT_EQ(store_back.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(store_back.content_id, 0xfedcba9876543210ull);
  EXPECT_FALSE(pil::decode_store_reply(buffer, store_size - 1, store_back));
  buffer[20] = 4;  // no such PolicySource
  EXPECT_FALSE(pil::decode_store_reply(buffer, store_size, store_back));

  pil::ErrorReply error_back;
  ASSERT_TRUE(
      pil::decode_error_reply(buffer, pil::encode_error_reply({pil::LinkError::kBadCrc, 3}, buffer), error_back));
  EXPECT_EQ(error_back.error, pil::LinkError::kBadCrc);
  buffer[0] = 200;
  EXPECT_FALSE(pil::decode_error_reply(buffer, 2, error_back));
}
