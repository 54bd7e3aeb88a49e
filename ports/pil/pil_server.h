// The request handler of the PIL firmware, independent of the board: it owns the controller
// (policy + safety gate, A/B slots), the upload staging buffer, the policy store in the board's
// flash (the update service: kBlobStore) and the protocol state, and turns one received frame
// into one reply frame.
#ifndef SAFEPILCO_PORTS_PIL_SERVER_H_
#define SAFEPILCO_PORTS_PIL_SERVER_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_layout.h"
#include "safepilco/config.h"
#include "safepilco/controller.h"
#include "safepilco/gate_model.h"
#include "safepilco/pil_protocol.h"
#include "safepilco/policy_store.h"

namespace safepilco::pil {

// The predictive gate needs two GateModels (one per A/B slot, about 37 KB each at the default
// capacity) and room for a model section in the staging buffer: the images of boards with that
// much RAM define SAFEPILCO_PIL_PREDICTIVE_GATE=1 (ports/pil/CMakeLists.txt); the others refuse
// a kConfigure that asks for it (kNoPredictiveGate).
#if !defined(SAFEPILCO_PIL_PREDICTIVE_GATE)
#error "SAFEPILCO_PIL_PREDICTIVE_GATE: 1 or 0, set per image by ports/pil/CMakeLists.txt"
#endif
inline constexpr bool kPredictiveGate = SAFEPILCO_PIL_PREDICTIVE_GATE != 0;

// Largest blob the firmware's capacity admits: the staging buffer size.
inline constexpr std::size_t kMaxBlobSize =
    blob::header::kSize + blob::policy_section_size(blob::PolicyKind::kRbf, kMaxStateDim, kMaxActionDim, kMaxBasis) +
    blob::gate_fixed_size(kMaxActionDim) + kMaxClauses * blob::gate_clause_size(kMaxLiteralsPerClause) +
    (kPredictiveGate ? blob::model_section_size(kMaxGateInputs, kMaxStateDim, kMaxGatePoints) : 0) +
    blob::metadata::kSize + blob::kCrcSize;
static_assert(blob::policy_section_size(blob::PolicyKind::kRbf, kMaxStateDim, kMaxActionDim, kMaxBasis) >=
                  blob::policy_section_size(blob::PolicyKind::kLinear, kMaxStateDim, kMaxActionDim, 0),
              "the RBF policy bounds the blob size");

// Bytes per policy store slot: the header and the largest blob, in whole program units (a slot
// may be smaller than its erase sector; the store's scratch buffer is this size).
inline constexpr std::size_t kStoreSlotSize =
    (store::kHeaderSize + kMaxBlobSize + store::kMaxProgramUnit - 1) / store::kMaxProgramUnit * store::kMaxProgramUnit;

struct BlobView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

class PilServer {
 public:
  // builtin: the blob linked into the image (data null: none). flash, slots: the policy store's
  // (slot sizes above kStoreSlotSize are cut to it). At construction the store picks the boot
  // blob: the newest committed slot the loader accepts, else the other one, else the built-in
  // blob. When there is one, the controller starts configured from it (its dims, its squash
  // bounds as hardware bounds, a zero fallback), so that the firmware controls a plant right
  // after boot.
  PilServer(const char* board_name, BlobView builtin, FlashDevice& flash, StoreConfig slots);

  // Handles one frame; writes the reply frame to out (kMaxFrameSize bytes) and returns its size.
  std::size_t handle(const Frame& frame, std::uint8_t* out);
  // The reply to a frame the decoder refused.
  std::size_t refuse(LinkError error, std::uint8_t type, std::uint8_t sequence, std::uint8_t* out) const;

  bool shutdown_requested() const { return shutdown_; }

 private:
  std::size_t reply(const Frame& request, const std::uint8_t* payload, std::size_t size, std::uint8_t* out) const;
  std::size_t refuse(const Frame& request, LinkError error, std::uint8_t* out);

  std::size_t hello(const Frame& request, std::uint8_t* out) const;
  // A HelloReply-payload reply to `request` (kHello and kConfigure).
  std::size_t describe(const Frame& request, std::uint8_t* out) const;
  std::size_t configure(const Frame& request, std::uint8_t* out);
  std::size_t step(const Frame& request, std::uint8_t* out);
  std::size_t reset_gate(const Frame& request, std::uint8_t* out);
  std::size_t blob_begin(const Frame& request, std::uint8_t* out);
  std::size_t blob_chunk(const Frame& request, std::uint8_t* out);
  std::size_t blob_commit(const Frame& request, std::uint8_t* out);
  std::size_t blob_store(const Frame& request, std::uint8_t* out);
  // The upload is complete and no longer in progress; else the reason to refuse `request`.
  LinkError finish_upload(const Frame& request);

  void install_config(const ControllerConfig& config);
  // Gives a configuration that asks for the predictive gate the models' storage and the gate's
  // step; false when this image has none.
  bool attach_predictive_gate(ControllerConfig& config);
  // Loads the store's boot choice into the configured controller (when it fits).
  void install_boot_blob(const BootChoice& choice);
  // Re-creates the controller from the boot choice's configuration and loads it (as at boot).
  void start_from_boot_blob();
  std::uint64_t active_content_id() const;
  // A counter difference less the cost of an empty measurement.
  std::uint32_t net_of_measurement(std::uint64_t elapsed) const;

  const char* board_name_;
  BlobView builtin_;
  BlobError builtin_error_ = BlobError::kOk;
  alignas(Controller) unsigned char controller_storage_[sizeof(Controller)];
  Controller* controller_ = nullptr;
  PolicySource source_ = PolicySource::kFallback;
  std::uint32_t interventions_ = 0;
  std::uint64_t measurement_overhead_ = 0;  // counter units of an empty measurement
  // Upload in progress: bytes [0, received_) of expected_ have arrived.
  bool uploading_ = false;
  std::size_t expected_ = 0;
  std::size_t received_ = 0;
  std::uint8_t staging_[kMaxBlobSize] = {};
  std::uint8_t store_scratch_[kStoreSlotSize] = {};
  PolicyStore store_;
#if SAFEPILCO_PIL_PREDICTIVE_GATE
  GateModel gate_models_[2];
#endif
  bool shutdown_ = false;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PORTS_PIL_SERVER_H_
