// The request handler of the PIL firmware, independent of the board: it owns the controller
// (policy + safety gate, A/B slots), the upload staging buffer and the protocol state, and turns
// one received frame into one reply frame.
#ifndef SAFEPILCO_PORTS_PIL_SERVER_H_
#define SAFEPILCO_PORTS_PIL_SERVER_H_

#include <cstddef>
#include <cstdint>

#include "safepilco/blob_layout.h"
#include "safepilco/config.h"
#include "safepilco/controller.h"
#include "safepilco/pil_protocol.h"

namespace safepilco::pil {

// Largest blob the firmware's capacity admits: the staging buffer size.
inline constexpr std::size_t kMaxBlobSize =
    blob::header::kSize +
    blob::policy_section_size(blob::PolicyKind::kRbf, kMaxStateDim, kMaxActionDim, kMaxBasis) +
    blob::gate_fixed_size(kMaxActionDim) + kMaxClauses * blob::gate_clause_size(kMaxLiteralsPerClause) +
    blob::metadata::kSize + blob::kCrcSize;
static_assert(blob::policy_section_size(blob::PolicyKind::kRbf, kMaxStateDim, kMaxActionDim, kMaxBasis) >=
                  blob::policy_section_size(blob::PolicyKind::kLinear, kMaxStateDim, kMaxActionDim, 0),
              "the RBF policy bounds the blob size");

struct BlobView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

class PilServer {
 public:
  // builtin: the blob linked into the image (data null: none). When there is one, the
  // controller starts configured from it (its dims, its squash bounds as hardware bounds, a zero
  // fallback), so that the firmware controls a plant right after boot.
  PilServer(const char* board_name, BlobView builtin);

  // Handles one frame; writes the reply frame to out (kMaxFrameSize bytes) and returns its size.
  std::size_t handle(const Frame& frame, std::uint8_t* out);
  // The reply to a frame the decoder refused.
  std::size_t refuse(LinkError error, std::uint8_t type, std::uint8_t sequence, std::uint8_t* out) const;

  bool shutdown_requested() const { return shutdown_; }

 private:
  std::size_t reply(const Frame& request, const std::uint8_t* payload, std::size_t size,
                    std::uint8_t* out) const;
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

  void install_config(const ControllerConfig& config);
  void install_builtin();
  std::uint64_t active_content_id() const;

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
  bool shutdown_ = false;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PORTS_PIL_SERVER_H_
