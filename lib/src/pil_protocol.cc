#include "safepilco/pil_protocol.h"

#include <cstring>

#include "byte_io.h"
#include "safepilco/crc32.h"

namespace safepilco::pil {

// The blob format's little-endian helpers (byte_io.h): one definition for both formats.
void put_u16(std::uint8_t* out, std::uint16_t value) { byte_io::store_u16(out, value); }
void put_u32(std::uint8_t* out, std::uint32_t value) { byte_io::store_u32(out, value); }
void put_u64(std::uint8_t* out, std::uint64_t value) { byte_io::store_u64(out, value); }
void put_f32(std::uint8_t* out, float value) { byte_io::store_u32(out, byte_io::bits_from_float(value)); }
std::uint16_t get_u16(const std::uint8_t* in) { return byte_io::load_u16(in); }
std::uint32_t get_u32(const std::uint8_t* in) { return byte_io::load_u32(in); }
std::uint64_t get_u64(const std::uint8_t* in) { return byte_io::load_u64(in); }
float get_f32(const std::uint8_t* in) { return byte_io::float_from_bits(get_u32(in)); }

namespace {

void put_floats(std::uint8_t*& out, const float* values, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i, out += 4) put_f32(out, values[i]);
}
void get_floats(const std::uint8_t*& in, float* values, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i, in += 4) values[i] = get_f32(in);
}

std::uint32_t frame_crc(const std::uint8_t* frame, std::size_t payload_length) {
  // Covers type, sequence, length and payload: everything after the sync pair.
  return crc32(frame + 2, kFrameHeaderSize - 2 + payload_length);
}

}  // namespace

std::size_t encode_frame(std::uint8_t type, std::uint8_t sequence, const std::uint8_t* payload, std::size_t length,
                         std::uint8_t* out, std::size_t capacity) {
  const std::size_t size = kFrameHeaderSize + length + kFrameCrcSize;
  if (length > kMaxPayload || size > capacity || (length > 0 && payload == nullptr)) return 0;
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = type;
  out[3] = sequence;
  put_u16(out + 4, static_cast<std::uint16_t>(length));
  if (length > 0) std::memmove(out + kFrameHeaderSize, payload, length);
  put_u32(out + kFrameHeaderSize + length, frame_crc(out, length));
  return size;
}

void FrameDecoder::restart() {
  state_ = State::kAwaitSync0;
  filled_ = 0;
}

FrameDecoder::Status FrameDecoder::fail(LinkError error) {
  error_ = error;
  error_type_ = filled_ > 2 ? buffer_[2] : 0;
  error_sequence_ = filled_ > 3 ? buffer_[3] : 0;
  restart();
  return Status::kError;
}

FrameDecoder::Status FrameDecoder::timeout() { return fail(LinkError::kFrameTimeout); }

FrameDecoder::Status FrameDecoder::push(std::uint8_t byte) {
  switch (state_) {
    case State::kAwaitSync0:
      if (byte == kSync0) {
        buffer_[0] = byte;
        filled_ = 1;
        state_ = State::kAwaitSync1;
      }
      return Status::kNeedMore;
    case State::kAwaitSync1:
      if (byte == kSync1) {
        buffer_[1] = byte;
        filled_ = 2;
        state_ = State::kHeader;
      } else if (byte != kSync0) {
        restart();
      }  // "SSP": the second S may start the frame
      return Status::kNeedMore;
    case State::kHeader:
      buffer_[filled_++] = byte;
      if (filled_ < kFrameHeaderSize) return Status::kNeedMore;
      if (get_u16(buffer_ + 4) > kMaxPayload) return fail(LinkError::kBadLength);
      state_ = get_u16(buffer_ + 4) == 0 ? State::kCrc : State::kPayload;
      return Status::kNeedMore;
    case State::kPayload:
      buffer_[filled_++] = byte;
      if (filled_ == kFrameHeaderSize + get_u16(buffer_ + 4)) state_ = State::kCrc;
      return Status::kNeedMore;
    case State::kCrc: {
      buffer_[filled_++] = byte;
      const std::uint16_t length = get_u16(buffer_ + 4);
      if (filled_ < kFrameHeaderSize + length + kFrameCrcSize) return Status::kNeedMore;
      if (get_u32(buffer_ + kFrameHeaderSize + length) != frame_crc(buffer_, length)) {
        return fail(LinkError::kBadCrc);
      }
      restart();
      frame_ = Frame{buffer_[2], buffer_[3], length, buffer_ + kFrameHeaderSize};
      return Status::kFrame;
    }
  }
  return Status::kNeedMore;
}

std::size_t encode_plant_config(const PlantConfig& config, std::uint8_t* out) {
  const std::size_t d = config.state_dim;
  const std::size_t u = config.action_dim;
  if (d > kMaxStateDim || u > kMaxActionDim) return 0;
  std::uint8_t* p = out;
  *p++ = config.state_dim;
  *p++ = config.action_dim;
  *p++ = config.accept_forced_export ? 1 : 0;
  *p++ = config.predictive;
  put_floats(p, config.action_lo, u);
  put_floats(p, config.action_hi, u);
  put_floats(p, config.offset, u);
  put_floats(p, config.gain, u * d);
  put_floats(p, config.setpoint, d);
  return static_cast<std::size_t>(p - out);
}

bool decode_plant_config(const std::uint8_t* payload, std::size_t length, PlantConfig& config) {
  if (length < 4) return false;
  const std::size_t d = payload[0];
  const std::size_t u = payload[1];
  if (d > kMaxStateDim || u > kMaxActionDim || payload[2] > 1) return false;
  if (length != 4 + 4 * (3 * u + u * d + d)) return false;
  config.state_dim = payload[0];
  config.action_dim = payload[1];
  config.accept_forced_export = payload[2] == 1;
  config.predictive = payload[3];
  const std::uint8_t* p = payload + 4;
  get_floats(p, config.action_lo, u);
  get_floats(p, config.action_hi, u);
  get_floats(p, config.offset, u);
  get_floats(p, config.gain, u * d);
  get_floats(p, config.setpoint, d);
  return true;
}

namespace {
constexpr std::size_t kHelloSize = 2 + 16 + 1 + 1 + 2 + 4 + 8 + 8;
constexpr std::size_t kStepHeadSize = 16;
constexpr std::size_t kCommitSize = 20;
constexpr std::size_t kStoreSize = 32;
constexpr std::size_t kErrorSize = 2;

// The active policy that ends CommitReply and StoreReply (12 bytes): u8 PolicySource, u8 D,
// u8 U, u8 0, u64 content id.
template <typename Reply>
void put_active_policy(const Reply& reply, std::uint8_t* out) {
  out[0] = static_cast<std::uint8_t>(reply.policy_source);
  out[1] = reply.state_dim;
  out[2] = reply.action_dim;
  out[3] = 0;
  put_u64(out + 4, reply.content_id);
}

template <typename Reply>
bool get_active_policy(const std::uint8_t* in, Reply& reply) {
  if (in[0] > kLastPolicySource) return false;
  reply.policy_source = static_cast<PolicySource>(in[0]);
  reply.state_dim = in[1];
  reply.action_dim = in[2];
  reply.content_id = get_u64(in + 4);
  return true;
}
}  // namespace

std::size_t encode_hello_reply(const HelloReply& reply, std::uint8_t* out) {
  put_u16(out, reply.protocol_version);
  std::memcpy(out + 2, reply.board, sizeof reply.board);
  out[18] = reply.max_state_dim;
  out[19] = reply.max_action_dim;
  put_u16(out + 20, reply.max_basis);
  put_u32(out + 22, reply.max_blob_size);
  out[26] = reply.configured ? 1 : 0;
  out[27] = reply.state_dim;
  out[28] = reply.action_dim;
  out[29] = static_cast<std::uint8_t>(reply.policy_source);
  out[30] = reply.builtin_blob_error;
  out[31] = out[32] = out[33] = 0;
  put_u64(out + 34, reply.content_id);
  return kHelloSize;
}

bool decode_hello_reply(const std::uint8_t* payload, std::size_t length, HelloReply& reply) {
  if (length != kHelloSize || payload[26] > 1 || payload[29] > kLastPolicySource) return false;
  reply.protocol_version = get_u16(payload);
  std::memcpy(reply.board, payload + 2, sizeof reply.board);
  reply.board[sizeof reply.board - 1] = '\0';
  reply.max_state_dim = payload[18];
  reply.max_action_dim = payload[19];
  reply.max_basis = get_u16(payload + 20);
  reply.max_blob_size = get_u32(payload + 22);
  reply.configured = payload[26] == 1;
  reply.state_dim = payload[27];
  reply.action_dim = payload[28];
  reply.policy_source = static_cast<PolicySource>(payload[29]);
  reply.builtin_blob_error = payload[30];
  reply.content_id = get_u64(payload + 34);
  return true;
}

std::size_t encode_step_reply(const StepReply& reply, std::uint8_t* out) {
  if (reply.action_dim > kMaxActionDim) return 0;
  out[0] = reply.fallback_reason;
  out[1] = reply.adjustments;
  out[2] = reply.latched ? 1 : 0;
  out[3] = reply.action_dim;
  put_u32(out + 4, reply.instructions);
  put_u32(out + 8, reply.interventions);
  put_f32(out + 12, reply.predicted_risk);
  std::uint8_t* p = out + kStepHeadSize;
  put_floats(p, reply.action, reply.action_dim);
  return static_cast<std::size_t>(p - out);
}

bool decode_step_reply(const std::uint8_t* payload, std::size_t length, StepReply& reply) {
  if (length < kStepHeadSize) return false;
  const std::size_t u = payload[3];
  if (u > kMaxActionDim || length != kStepHeadSize + 4 * u || payload[2] > 1) return false;
  reply.fallback_reason = payload[0];
  reply.adjustments = payload[1];
  reply.latched = payload[2] == 1;
  reply.action_dim = payload[3];
  reply.instructions = get_u32(payload + 4);
  reply.interventions = get_u32(payload + 8);
  reply.predicted_risk = get_f32(payload + 12);
  const std::uint8_t* p = payload + kStepHeadSize;
  get_floats(p, reply.action, u);
  return true;
}

std::size_t encode_commit_reply(const CommitReply& reply, std::uint8_t* out) {
  out[0] = reply.blob_error;
  out[1] = reply.blob_field;
  put_u16(out + 2, reply.index);
  put_u32(out + 4, reply.offset);
  put_active_policy(reply, out + 8);
  return kCommitSize;
}

bool decode_commit_reply(const std::uint8_t* payload, std::size_t length, CommitReply& reply) {
  if (length != kCommitSize || !get_active_policy(payload + 8, reply)) return false;
  reply.blob_error = payload[0];
  reply.blob_field = payload[1];
  reply.index = get_u16(payload + 2);
  reply.offset = get_u32(payload + 4);
  return true;
}

std::size_t encode_store_reply(const StoreReply& reply, std::uint8_t* out) {
  out[0] = reply.store_error;
  out[1] = reply.blob_error;
  out[2] = reply.blob_field;
  out[3] = reply.slot;
  put_u16(out + 4, reply.index);
  put_u16(out + 6, 0);
  put_u32(out + 8, reply.offset);
  put_u32(out + 12, reply.sequence);
  put_u32(out + 16, reply.instructions);
  put_active_policy(reply, out + 20);
  return kStoreSize;
}

bool decode_store_reply(const std::uint8_t* payload, std::size_t length, StoreReply& reply) {
  if (length != kStoreSize || !get_active_policy(payload + 20, reply)) return false;
  reply.store_error = payload[0];
  reply.blob_error = payload[1];
  reply.blob_field = payload[2];
  reply.slot = payload[3];
  reply.index = get_u16(payload + 4);
  reply.offset = get_u32(payload + 8);
  reply.sequence = get_u32(payload + 12);
  reply.instructions = get_u32(payload + 16);
  return true;
}

std::size_t encode_error_reply(const ErrorReply& reply, std::uint8_t* out) {
  out[0] = static_cast<std::uint8_t>(reply.error);
  out[1] = reply.request_type;
  return kErrorSize;
}

bool decode_error_reply(const std::uint8_t* payload, std::size_t length, ErrorReply& reply) {
  if (length != kErrorSize || payload[0] == 0 || payload[0] > kLastLinkError) return false;
  reply.error = static_cast<LinkError>(payload[0]);
  reply.request_type = payload[1];
  return true;
}

const char* to_string(LinkError error) {
  switch (error) {
    case LinkError::kNone: return "none";
    case LinkError::kBadCrc: return "bad_crc";
    case LinkError::kBadLength: return "bad_length";
    case LinkError::kFrameTimeout: return "frame_timeout";
    case LinkError::kUnknownType: return "unknown_type";
    case LinkError::kBadPayloadSize: return "bad_payload_size";
    case LinkError::kNoUpload: return "no_upload";
    case LinkError::kBlobTooLarge: return "blob_too_large";
    case LinkError::kChunkOutOfOrder: return "chunk_out_of_order";
    case LinkError::kUploadIncomplete: return "upload_incomplete";
    case LinkError::kBadConfig: return "bad_config";
    case LinkError::kNotConfigured: return "not_configured";
    case LinkError::kNoPredictiveGate: return "no_predictive_gate";
  }
  return "unknown";
}

}  // namespace safepilco::pil
