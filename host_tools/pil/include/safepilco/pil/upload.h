// The host side of the firmware's update service (`safepilco upload`, docs/flashing.md): over any
// ByteLink (a serial port in the CLI, a scripted device in the tests) it says hello until the
// device answers, then sends the blob with blob-begin and blob-chunk and ends with blob-store,
// whose StoreReply is the device's verdict (written, verified, committed, or refused with the
// loader's error). The frames are lib's safepilco/pil_protocol.h, as for PIL.
#ifndef SAFEPILCO_PIL_UPLOAD_H_
#define SAFEPILCO_PIL_UPLOAD_H_

#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include "safepilco/pil/link.h"
#include "safepilco/pil_protocol.h"

namespace safepilco::pil {

struct UploadOptions {
  // Hello is repeated every hello_retry until the device answers or hello_timeout passes (a
  // board may be booting, a UART may drop what arrives before it is enabled).
  std::chrono::milliseconds hello_timeout{10000};
  std::chrono::milliseconds hello_retry{250};
  std::chrono::milliseconds reply_timeout{5000};   // blob-begin, each blob-chunk
  std::chrono::milliseconds store_timeout{20000};  // blob-store: erase and program a flash sector
  // A transfer the device refuses for damaged frames (bad_crc, bad_length, frame_timeout: the
  // upload is abandoned, nothing stored) starts again, up to this many times in all.
  int transfer_attempts = 3;
};

// Every failure of the link or the device (no answer in time, the link closed, a reply that is
// corrupt, of the wrong type or malformed, a refused request) is thrown as PilError naming the
// request and the problem; the device's verdict on the blob is returned, not thrown.
class UploadClient {
 public:
  UploadClient(ByteLink& link, const UploadOptions& options);

  // The device's hello reply.
  HelloReply hello();
  // Sends the blob and returns the device's verdict (store_error 0: stored and running).
  StoreReply store(const std::vector<std::uint8_t>& blob);

 private:
  // Sends one request and waits `timeout` for its reply (by sequence number).
  Reply exchange(MessageType type, const std::vector<std::uint8_t>& payload, std::chrono::milliseconds timeout);
  // The reply with `sequence` if it arrives before `deadline`; throws PilError on a corrupt
  // frame or a closed link.
  bool await(std::uint8_t sequence, std::chrono::steady_clock::time_point deadline, MessageType type, Reply& reply);
  void expect_empty(const Reply& reply, MessageType type);
  // blob-begin, the chunks and blob-store once; the transmission error when the device refused a
  // request for damaged bytes (the upload is then abandoned), else nullopt with blob-store's
  // reply in `stored`.
  std::optional<LinkError> transfer(const std::vector<std::uint8_t>& blob, Reply& stored);

  ByteLink& link_;
  UploadOptions options_;
  FrameReader reader_;
  std::uint8_t sequence_ = 0;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_UPLOAD_H_
