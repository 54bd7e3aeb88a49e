#include "pil_server.h"

#include <cstring>
#include <new>

#include "safepilco/blob_loader.h"
#include "safepilco/board.h"
#include "safepilco/pil_plant_config.h"
#include "safepilco/predictive_gate.h"

namespace safepilco::pil {
namespace {

constexpr std::uint8_t type_of(MessageType type) { return static_cast<std::uint8_t>(type); }

bool changed_action(const StepStatus& status) { return !status.used_policy() || status.adjustments != kAdjustNone; }

// The firmware configuration implied by a validated blob: its dims, its squash bounds +-e as the
// hardware bounds, and the constant fallback 0 (inside +-e).
ControllerConfig config_from_blob(const BlobView& blob) {
  const std::uint8_t* policy = blob.data + blob::header::kSize;
  ControllerConfig config;
  config.state_dim = policy[blob::policy::kStateDim];
  config.action_dim = policy[blob::policy::kActionDim];
  // Policy arrays: input_mean[D], input_scale[D], amplitude[U].
  const std::uint8_t* amplitude = policy + blob::policy::kArrays + 2 * blob::kFloatSize * config.state_dim;
  for (std::size_t a = 0; a < config.action_dim; ++a) {
    const float e = get_f32(amplitude + blob::kFloatSize * a);
    config.action_lo[a] = -e;
    config.action_hi[a] = e;
  }
  return config;
}

std::uint64_t measure_empty() {
  const std::uint64_t begin = board::counter_read();
  __asm volatile("" ::: "memory");
  const std::uint64_t end = board::counter_read();
  return end - begin;
}

StoreConfig cut_to_slot_size(StoreConfig slots) {
  if (slots.slot_size > kStoreSlotSize) slots.slot_size = kStoreSlotSize;
  return slots;
}

}  // namespace

PilServer::PilServer(const char* board_name, BlobView builtin, FlashDevice& flash, StoreConfig slots)
    : board_name_(board_name),
      builtin_(builtin),
      measurement_overhead_(measure_empty()),
      store_(flash, cut_to_slot_size(slots), store_scratch_, sizeof store_scratch_) {
  if (builtin_.data != nullptr) builtin_error_ = load_blob(builtin_.data, builtin_.size, nullptr).error;
  start_from_boot_blob();
}

void PilServer::install_config(const ControllerConfig& config) {
  if (controller_ != nullptr) controller_->~Controller();
  controller_ = new (controller_storage_) Controller(config);
  source_ = PolicySource::kFallback;
  interventions_ = 0;
  uploading_ = false;
}

bool PilServer::attach_predictive_gate(ControllerConfig& config) {
#if SAFEPILCO_PIL_PREDICTIVE_GATE
  config.gate_models = gate_models_;
  config.predictive_step = predictive_gate_step;
  return true;
#else
  (void)config;
  return false;
#endif
}

void PilServer::install_boot_blob(const BootChoice& choice) {
  if (choice.data == nullptr) return;
  const BlobError error = controller_->load(choice.data, choice.size).error;
  if (choice.source == StoreSource::kBuiltin) builtin_error_ = error;
  if (error == BlobError::kOk)
    source_ = choice.source == StoreSource::kBuiltin ? PolicySource::kBuiltIn : PolicySource::kStored;
}

void PilServer::start_from_boot_blob() {
  const BootChoice choice = store_.boot(builtin_.data, builtin_.size);
  if (choice.data == nullptr) return;
  install_config(config_from_blob(BlobView{choice.data, choice.size}));
  install_boot_blob(choice);
}

std::uint32_t PilServer::net_of_measurement(std::uint64_t elapsed) const {
  return static_cast<std::uint32_t>(elapsed > measurement_overhead_ ? elapsed - measurement_overhead_ : 0);
}

std::uint64_t PilServer::active_content_id() const {
  const BlobMetadata* metadata = controller_ == nullptr ? nullptr : controller_->active_metadata();
  return metadata == nullptr ? 0 : metadata->content_id;
}

std::size_t PilServer::reply(const Frame& request, const std::uint8_t* payload, std::size_t size,
                             std::uint8_t* out) const {
  return encode_frame(static_cast<std::uint8_t>(request.type | kReplyBit), request.sequence, payload, size, out,
                      kMaxFrameSize);
}

std::size_t PilServer::refuse(LinkError error, std::uint8_t type, std::uint8_t sequence, std::uint8_t* out) const {
  std::uint8_t payload[8];
  const std::size_t size = encode_error_reply(ErrorReply{error, type}, payload);
  return encode_frame(type_of(MessageType::kError), sequence, payload, size, out, kMaxFrameSize);
}

std::size_t PilServer::refuse(const Frame& request, LinkError error, std::uint8_t* out) {
  const bool upload_request =
      request.type == type_of(MessageType::kBlobBegin) || request.type == type_of(MessageType::kBlobChunk) ||
      request.type == type_of(MessageType::kBlobCommit) || request.type == type_of(MessageType::kBlobStore);
  if (upload_request) uploading_ = false;
  return refuse(error, request.type, request.sequence, out);
}

std::size_t PilServer::handle(const Frame& frame, std::uint8_t* out) {
  switch (static_cast<MessageType>(frame.type)) {
    case MessageType::kHello: return hello(frame, out);
    case MessageType::kConfigure: return configure(frame, out);
    case MessageType::kStep: return step(frame, out);
    case MessageType::kResetGate: return reset_gate(frame, out);
    case MessageType::kBlobBegin: return blob_begin(frame, out);
    case MessageType::kBlobChunk: return blob_chunk(frame, out);
    case MessageType::kBlobCommit: return blob_commit(frame, out);
    case MessageType::kBlobStore: return blob_store(frame, out);
    case MessageType::kShutdown: shutdown_ = true; return reply(frame, nullptr, 0, out);
    case MessageType::kError: break;
  }
  return refuse(frame, LinkError::kUnknownType, out);
}

std::size_t PilServer::hello(const Frame& request, std::uint8_t* out) const {
  if (request.length != 0) return refuse(LinkError::kBadPayloadSize, request.type, request.sequence, out);
  return describe(request, out);
}

std::size_t PilServer::describe(const Frame& request, std::uint8_t* out) const {
  HelloReply hello;
  std::strncpy(hello.board, board_name_, sizeof hello.board - 1);
  hello.max_state_dim = kMaxStateDim;
  hello.max_action_dim = kMaxActionDim;
  hello.max_basis = kMaxBasis;
  hello.max_blob_size = kMaxBlobSize;
  hello.configured = controller_ != nullptr;
  if (controller_ != nullptr) {
    hello.state_dim = controller_->config().state_dim;
    hello.action_dim = controller_->config().action_dim;
  }
  hello.policy_source = source_;
  hello.builtin_blob_error = static_cast<std::uint8_t>(builtin_error_);
  hello.content_id = active_content_id();
  std::uint8_t payload[kMaxPayload];
  return reply(request, payload, encode_hello_reply(hello, payload), out);
}

std::size_t PilServer::configure(const Frame& request, std::uint8_t* out) {
  PlantConfig plant;
  if (!decode_plant_config(request.payload, request.length, plant)) {
    return refuse(request, LinkError::kBadPayloadSize, out);
  }
  ControllerConfig config = controller_config(plant);
  if (config.predictive != PredictiveGate::kOff && !attach_predictive_gate(config)) {
    return refuse(request, LinkError::kNoPredictiveGate, out);
  }
  if (validate(config) != ConfigError::kOk) {
    return refuse(request, LinkError::kBadConfig, out);
  }
  install_config(config);
  install_boot_blob(store_.boot(builtin_.data, builtin_.size));
  return describe(request, out);
}

std::size_t PilServer::step(const Frame& request, std::uint8_t* out) {
  if (controller_ == nullptr) return refuse(request, LinkError::kNotConfigured, out);
  const std::size_t state_dim = controller_->config().state_dim;
  if (request.length != blob::kFloatSize * state_dim) return refuse(request, LinkError::kBadPayloadSize, out);
  float state[kMaxStateDim];
  for (std::size_t d = 0; d < state_dim; ++d) state[d] = get_f32(request.payload + blob::kFloatSize * d);

  StepReply result;
  const std::uint32_t judged_before = controller_->counters().predictive_checks;
  const std::uint64_t begin = board::counter_read();
  __asm volatile("" ::: "memory");
  const StepStatus status = controller_->step(state, result.action);
  __asm volatile("" ::: "memory");
  const std::uint64_t elapsed = board::counter_read() - begin;

  if (changed_action(status)) ++interventions_;
  result.predicted_risk = controller_->step_risk(judged_before);
  result.fallback_reason = static_cast<std::uint8_t>(status.fallback);
  result.adjustments = status.adjustments;
  result.latched = status.latched;
  result.action_dim = controller_->config().action_dim;
  result.instructions = net_of_measurement(elapsed);
  result.interventions = interventions_;
  std::uint8_t payload[kMaxPayload];
  return reply(request, payload, encode_step_reply(result, payload), out);
}

std::size_t PilServer::reset_gate(const Frame& request, std::uint8_t* out) {
  if (controller_ == nullptr) return refuse(request, LinkError::kNotConfigured, out);
  if (request.length != 0) return refuse(request, LinkError::kBadPayloadSize, out);
  controller_->reset_latch();
  interventions_ = 0;
  return reply(request, nullptr, 0, out);
}

std::size_t PilServer::blob_begin(const Frame& request, std::uint8_t* out) {
  if (request.length != 4) return refuse(request, LinkError::kBadPayloadSize, out);
  const std::uint32_t size = get_u32(request.payload);
  if (size == 0 || size > kMaxBlobSize) return refuse(request, LinkError::kBlobTooLarge, out);
  uploading_ = true;
  expected_ = size;
  received_ = 0;
  return reply(request, nullptr, 0, out);
}

std::size_t PilServer::blob_chunk(const Frame& request, std::uint8_t* out) {
  if (!uploading_) return refuse(request, LinkError::kNoUpload, out);
  if (request.length < 4) return refuse(request, LinkError::kBadPayloadSize, out);
  const std::uint32_t offset = get_u32(request.payload);
  const std::size_t size = request.length - 4u;
  if (offset != received_ || size > expected_ - received_) {
    return refuse(request, LinkError::kChunkOutOfOrder, out);
  }
  std::memcpy(staging_ + received_, request.payload + 4, size);
  received_ += size;
  return reply(request, nullptr, 0, out);
}

LinkError PilServer::finish_upload(const Frame& request) {
  if (!uploading_) return LinkError::kNoUpload;
  if (request.length != 0) return LinkError::kBadPayloadSize;
  if (received_ != expected_) return LinkError::kUploadIncomplete;
  uploading_ = false;
  return LinkError::kNone;
}

std::size_t PilServer::blob_commit(const Frame& request, std::uint8_t* out) {
  if (controller_ == nullptr) return refuse(request, LinkError::kNotConfigured, out);
  if (const LinkError error = finish_upload(request); error != LinkError::kNone) return refuse(request, error, out);
  // The controller validates into its inactive slot and swaps only a valid, fitting blob.
  const LoadResult result = controller_->load(staging_, received_);
  if (result.ok()) {
    source_ = PolicySource::kUploaded;
    interventions_ = 0;
  }
  CommitReply commit;
  commit.blob_error = static_cast<std::uint8_t>(result.error);
  commit.blob_field = static_cast<std::uint8_t>(result.field);
  commit.index = result.index;
  commit.offset = result.offset;
  commit.policy_source = source_;
  commit.state_dim = controller_->config().state_dim;
  commit.action_dim = controller_->config().action_dim;
  commit.content_id = active_content_id();
  std::uint8_t payload[kMaxPayload];
  return reply(request, payload, encode_commit_reply(commit, payload), out);
}

std::size_t PilServer::blob_store(const Frame& request, std::uint8_t* out) {
  if (const LinkError error = finish_upload(request); error != LinkError::kNone) return refuse(request, error, out);
  // PolicyStore::update: the loader first (a refused blob never touches flash), then the slot
  // that is not running, read back and checked, committed last.
  const std::uint64_t begin = board::counter_read();
  __asm volatile("" ::: "memory");
  const UpdateResult result = store_.update(staging_, received_);
  __asm volatile("" ::: "memory");
  const std::uint64_t elapsed = board::counter_read() - begin;
  // Run what a restart would run now (the new slot), configured from it.
  if (result.ok()) start_from_boot_blob();
  StoreReply verdict;
  verdict.store_error = static_cast<std::uint8_t>(result.error);
  verdict.blob_error = static_cast<std::uint8_t>(result.load.error);
  verdict.blob_field = static_cast<std::uint8_t>(result.load.field);
  verdict.slot = static_cast<std::uint8_t>(result.slot);
  verdict.index = result.load.index;
  verdict.offset = result.load.offset;
  verdict.sequence = result.sequence;
  verdict.instructions = net_of_measurement(elapsed);
  verdict.policy_source = source_;
  if (controller_ != nullptr) {
    verdict.state_dim = controller_->config().state_dim;
    verdict.action_dim = controller_->config().action_dim;
  }
  verdict.content_id = active_content_id();
  std::uint8_t payload[kMaxPayload];
  return reply(request, payload, encode_store_reply(verdict, payload), out);
}

}  // namespace safepilco::pil
