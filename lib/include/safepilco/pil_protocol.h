// Processor-in-the-loop link protocol between the host driver (host_tools/pil) and the PIL
// firmware (ports/pil), over a byte stream (the board's UART). It lives in lib/ so that both ends
// may include it (host_tools/ includes nothing from ports/) and follows lib's rules: no heap, no
// exceptions, no RTTI, no I/O, float32 only; the same code runs on both ends. Target
// safepilco::pil_protocol (lib/CMakeLists.txt). docs/pil.md specifies every byte.
//
// Frame, all integers little-endian:
//   0      u8   sync 'S' (0x53)
//   1      u8   sync 'P' (0x50)
//   2      u8   MessageType
//   3      u8   sequence number, echoed by the reply
//   4      u16  payload length L, at most kMaxPayload
//   6      L    payload
//   6+L    u32  CRC-32 (zlib polynomial) of bytes 2 .. 6+L-1
// Every request gets exactly one reply: its type | kReplyBit, or kError naming what was wrong.
#ifndef SAFEPILCO_PIL_PROTOCOL_H_
#define SAFEPILCO_PIL_PROTOCOL_H_

#include <cstddef>
#include <cstdint>
#include <limits>

#include "safepilco/config.h"

namespace safepilco::pil {

inline constexpr std::uint16_t kProtocolVersion = 2;  // 2: PlantConfig byte 3 selects the predictive gate
inline constexpr std::uint8_t kSync0 = 0x53;          // 'S'
inline constexpr std::uint8_t kSync1 = 0x50;          // 'P'
inline constexpr std::size_t kFrameHeaderSize = 6;
inline constexpr std::size_t kFrameCrcSize = 4;
inline constexpr std::size_t kMaxPayload = 512;
inline constexpr std::size_t kMaxFrameSize = kFrameHeaderSize + kMaxPayload + kFrameCrcSize;
inline constexpr std::uint8_t kReplyBit = 0x80;
// Largest blob data in one kBlobChunk frame (the payload also carries a u32 offset).
inline constexpr std::size_t kMaxChunkData = kMaxPayload - 4;

enum class MessageType : std::uint8_t {
  // Requests (host -> device).
  kHello = 0x01,       // -> HelloReply
  kConfigure = 0x02,   // PlantConfig -> HelloReply; re-creates the controller (drops uploads)
  kStep = 0x03,        // f32 state[D] -> StepReply
  kResetGate = 0x04,   // clears the gate's latch and intervention count (new episode) -> empty
  kBlobBegin = 0x05,   // u32 total size -> empty reply; starts an upload into the staging buffer
  kBlobChunk = 0x06,   // u32 offset, u8 data[] (offsets consecutive from 0) -> empty reply
  kBlobCommit = 0x07,  // -> CommitReply; validates the upload into the inactive slot, swaps
  kShutdown = 0x08,    // -> empty reply, then the firmware exits with status 0
  // The update service (`safepilco upload`, docs/flashing.md): kBlobBegin and kBlobChunk as for
  // kBlobCommit (allowed before any kConfigure), then kBlobStore instead of kBlobCommit.
  kBlobStore = 0x09,  // -> StoreReply; PolicyStore::update of the upload, then boots from the store
  // Replies (device -> host) are the request type | kReplyBit, or:
  kError = 0xFF,  // ErrorReply
};

// Why a request was refused. A refused request changes nothing on the device, except that a
// refused upload request abandons the upload in progress (the running policy is untouched).
enum class LinkError : std::uint8_t {
  kNone = 0,
  kBadCrc = 1,             // frame CRC does not match
  kBadLength = 2,          // payload length above kMaxPayload
  kFrameTimeout = 3,       // a frame stopped arriving mid-way (truncated frame)
  kUnknownType = 4,        // not a request type
  kBadPayloadSize = 5,     // payload size wrong for the type (e.g. state dim != the controller's)
  kNoUpload = 6,           // chunk or commit without kBlobBegin
  kBlobTooLarge = 7,       // announced size above the firmware's staging buffer, or 0
  kChunkOutOfOrder = 8,    // chunk offset is not the next expected byte, or runs past the size
  kUploadIncomplete = 9,   // commit before all announced bytes arrived
  kBadConfig = 10,         // kConfigure: dims above capacity, unordered bounds, bad fallback
  kNotConfigured = 11,     // kStep, kResetGate or kBlobCommit before any configuration
  kNoPredictiveGate = 12,  // kConfigure asked for the predictive gate; this image has no room for its models
};
const char* to_string(LinkError error);
inline constexpr std::uint8_t kLastLinkError = 12;  // highest LinkError value

// The plant side of the controller configuration (safepilco::ControllerConfig): dims, the
// hardware action bounds and the compiled-in fallback u = offset + gain (x - setpoint).
// predictive: the predictive gate's mode, a safepilco::PredictiveGate value (0 off, 1 fallback,
// 2 shrink; the controller's validate() refuses others), used when the active blob has a dynamics
// model (format 2.0).
// Payload: u8 D, u8 U, u8 flags (bit 0: accept forced exports), u8 predictive,
//          f32 action_lo[U], action_hi[U], offset[U], gain[U*D] (row-major), setpoint[D].
struct PlantConfig {
  std::uint8_t state_dim = 0;
  std::uint8_t action_dim = 0;
  bool accept_forced_export = false;
  std::uint8_t predictive = 0;
  float action_lo[kMaxActionDim] = {};
  float action_hi[kMaxActionDim] = {};
  float offset[kMaxActionDim] = {};
  float gain[kMaxActionDim * kMaxStateDim] = {};
  float setpoint[kMaxStateDim] = {};
};

// Where the active policy came from.
enum class PolicySource : std::uint8_t {
  kFallback = 0,  // no valid blob: the compiled-in fallback runs
  kBuiltIn = 1,   // the blob linked into the firmware image
  kUploaded = 2,  // a blob received over the link (kBlobCommit: in RAM until reset)
  kStored = 3,    // a blob from a committed slot of the policy store (kBlobStore, or at boot)
};
inline constexpr std::uint8_t kLastPolicySource = 3;  // highest PolicySource value

// Payload: u16 version, char board[16], u8 max D, u8 max U, u16 max N, u32 max blob size,
//          u8 configured (0/1), u8 D, u8 U, u8 PolicySource, u8 boot BlobError, u8[3] 0,
//          u64 content id.
struct HelloReply {
  std::uint16_t protocol_version = kProtocolVersion;
  char board[16] = {};  // NUL-padded
  std::uint8_t max_state_dim = 0;
  std::uint8_t max_action_dim = 0;
  std::uint16_t max_basis = 0;
  std::uint32_t max_blob_size = 0;
  bool configured = false;
  std::uint8_t state_dim = 0;
  std::uint8_t action_dim = 0;
  PolicySource policy_source = PolicySource::kFallback;
  std::uint8_t builtin_blob_error = 0;  // BlobError of the built-in blob (0: none or installed)
  std::uint64_t content_id = 0;         // active blob's content id (0 without a blob)
};

// Payload: u8 FallbackReason, u8 Adjustment bits, u8 latched, u8 U, u32 instructions,
//          u32 interventions, f32 predicted risk, f32 action[U].
struct StepReply {
  std::uint8_t fallback_reason = 0;  // safepilco::FallbackReason
  std::uint8_t adjustments = 0;      // safepilco::Adjustment bits
  bool latched = false;
  std::uint8_t action_dim = 0;
  std::uint32_t instructions = 0;   // gate + policy, counter units (instructions under QEMU)
  std::uint32_t interventions = 0;  // steps since kResetGate where the gate changed the action
  // The predictive gate's risk of the policy's action (NaN: not judged this step), so that the
  // host can tell a decision at the threshold that float32 rounding tipped from a real difference.
  float predicted_risk = std::numeric_limits<float>::quiet_NaN();
  float action[kMaxActionDim] = {};
};

// Payload: u8 BlobError, u8 BlobField, u16 index, u32 offset, u8 PolicySource, u8 D, u8 U,
//          u8 0, u64 content id (of the active blob after the commit).
struct CommitReply {
  std::uint8_t blob_error = 0;  // safepilco::BlobError; 0: installed and active
  std::uint8_t blob_field = 0;  // safepilco::BlobField
  std::uint16_t index = 0;
  std::uint32_t offset = 0;
  PolicySource policy_source = PolicySource::kFallback;
  std::uint8_t state_dim = 0;
  std::uint8_t action_dim = 0;
  std::uint64_t content_id = 0;
};

// The update service's verdict on kBlobStore. Payload: u8 StoreError, u8 BlobError, u8 BlobField,
//   u8 StoreSource (the slot written), u16 index, u16 0, u32 offset, u32 sequence number,
//   u32 instructions (PolicyStore::update, counter units), u8 PolicySource, u8 D, u8 U, u8 0,
//   u64 content id (of the active blob afterwards). store_error 0: written, verified, committed
//   and running; blob_error/field/index/offset: the loader's verdict when it refused the blob.
struct StoreReply {
  std::uint8_t store_error = 0;  // safepilco::StoreError
  std::uint8_t blob_error = 0;   // safepilco::BlobError
  std::uint8_t blob_field = 0;   // safepilco::BlobField
  std::uint8_t slot = 0;         // safepilco::StoreSource of the slot written (0: none)
  std::uint16_t index = 0;
  std::uint32_t offset = 0;
  std::uint32_t sequence = 0;
  std::uint32_t instructions = 0;
  PolicySource policy_source = PolicySource::kFallback;
  std::uint8_t state_dim = 0;
  std::uint8_t action_dim = 0;
  std::uint64_t content_id = 0;
};

// Payload: u8 LinkError, u8 type byte of the refused frame (0 when not known).
struct ErrorReply {
  LinkError error = LinkError::kNone;
  std::uint8_t request_type = 0;
};

// A decoded frame; payload points into the decoder's buffer (valid until the next push).
struct Frame {
  std::uint8_t type = 0;
  std::uint8_t sequence = 0;
  std::uint16_t length = 0;
  const std::uint8_t* payload = nullptr;
};

// Writes one frame into out[0 .. capacity); returns its size, or 0 if it does not fit or
// length > kMaxPayload.
std::size_t encode_frame(std::uint8_t type, std::uint8_t sequence, const std::uint8_t* payload, std::size_t length,
                         std::uint8_t* out, std::size_t capacity);

// Incremental frame decoder fed one byte at a time. Bytes before a sync pair are skipped, so a
// receiver resynchronises on the next frame after any error.
class FrameDecoder {
 public:
  enum class Status : std::uint8_t { kNeedMore, kFrame, kError };

  Status push(std::uint8_t byte);
  // After kFrame: the frame. After kError: what was wrong, and the refused frame's type and
  // sequence bytes (0 when they had not arrived).
  const Frame& frame() const { return frame_; }
  LinkError error() const { return error_; }
  std::uint8_t error_type() const { return error_type_; }
  std::uint8_t error_sequence() const { return error_sequence_; }
  // True between the first sync byte and the end of a frame (for inter-byte timeouts).
  bool mid_frame() const { return state_ != State::kAwaitSync0; }
  // The link went quiet mid-frame: drops the partial frame and reports kFrameTimeout.
  Status timeout();

 private:
  enum class State : std::uint8_t { kAwaitSync0, kAwaitSync1, kHeader, kPayload, kCrc };
  Status fail(LinkError error);
  void restart();

  State state_ = State::kAwaitSync0;
  std::size_t filled_ = 0;
  std::uint8_t buffer_[kMaxFrameSize] = {};
  Frame frame_;
  LinkError error_ = LinkError::kNone;
  std::uint8_t error_type_ = 0;
  std::uint8_t error_sequence_ = 0;
};

// Payload codecs. encode_* write into out (capacity kMaxPayload) and return the payload size
// (0 when a count is above capacity); decode_* return false when the payload size or a count is
// wrong, leaving the output unspecified.
std::size_t encode_plant_config(const PlantConfig& config, std::uint8_t* out);
bool decode_plant_config(const std::uint8_t* payload, std::size_t length, PlantConfig& config);
std::size_t encode_step_reply(const StepReply& reply, std::uint8_t* out);
bool decode_step_reply(const std::uint8_t* payload, std::size_t length, StepReply& reply);
std::size_t encode_hello_reply(const HelloReply& reply, std::uint8_t* out);
bool decode_hello_reply(const std::uint8_t* payload, std::size_t length, HelloReply& reply);
std::size_t encode_commit_reply(const CommitReply& reply, std::uint8_t* out);
bool decode_commit_reply(const std::uint8_t* payload, std::size_t length, CommitReply& reply);
std::size_t encode_store_reply(const StoreReply& reply, std::uint8_t* out);
bool decode_store_reply(const std::uint8_t* payload, std::size_t length, StoreReply& reply);
std::size_t encode_error_reply(const ErrorReply& reply, std::uint8_t* out);
bool decode_error_reply(const std::uint8_t* payload, std::size_t length, ErrorReply& reply);

// Little-endian field access on unaligned bytes.
void put_u16(std::uint8_t* out, std::uint16_t value);
void put_u32(std::uint8_t* out, std::uint32_t value);
void put_u64(std::uint8_t* out, std::uint64_t value);
void put_f32(std::uint8_t* out, float value);
std::uint16_t get_u16(const std::uint8_t* in);
std::uint32_t get_u32(const std::uint8_t* in);
std::uint64_t get_u64(const std::uint8_t* in);
float get_f32(const std::uint8_t* in);

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_PROTOCOL_H_
