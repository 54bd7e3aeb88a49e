// The host end of a PIL link: a byte stream to the firmware (QEMU's socket pair, or a serial
// port: serial_port.h) and the reply frames read from it. PilSession (session.h) and the upload
// client (upload.h) are built on these.
#ifndef SAFEPILCO_PIL_LINK_H_
#define SAFEPILCO_PIL_LINK_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "safepilco/pil_protocol.h"

namespace safepilco::pil {

class ByteLink {
 public:
  // Writes every byte; false when the link is closed.
  virtual bool write_all(const std::uint8_t* data, std::size_t size) = 0;
  // Waits up to `timeout` for bytes; returns how many were read, 0 on timeout, and std::nullopt
  // when the link closed.
  virtual std::optional<std::size_t> read_some(std::uint8_t* out, std::size_t capacity,
                                               std::chrono::milliseconds timeout) = 0;

 protected:
  ~ByteLink() = default;
};

// A reply: its frame type and payload. Error replies are returned, not thrown, by request().
struct Reply {
  std::uint8_t type = 0;
  std::vector<std::uint8_t> payload;
  bool is_error() const { return type == static_cast<std::uint8_t>(MessageType::kError); }
  ErrorReply error() const;  // requires is_error(); throws PilError when malformed
};

// Received bytes in, reply frames out. Frames with another sequence number (late replies to
// abandoned requests) are skipped; bytes before a sync pair are skipped by the decoder.
class FrameReader {
 public:
  enum class Status : std::uint8_t { kNone, kFrame, kCorrupt };

  void append(const std::uint8_t* data, std::size_t size);
  // Decodes the bytes received so far up to the next frame with `sequence` (any when nullopt):
  // kFrame with it in `reply`, kNone when none is complete yet, kCorrupt when a frame failed its
  // checks (error() says how; the bytes after it stay for the next call).
  Status take(const std::optional<std::uint8_t>& sequence, Reply& reply);
  LinkError error() const { return decoder_.error(); }
  // Forgets the bytes received so far and any partial frame.
  void clear();

 private:
  FrameDecoder decoder_;
  std::deque<std::uint8_t> pending_;
};

// The request frame bytes; throws PilError when the payload is above kMaxPayload.
std::vector<std::uint8_t> request_frame(MessageType type, std::uint8_t sequence,
                                        const std::vector<std::uint8_t>& payload);
// Upload payloads: blob-begin's (u32 size) and the blob-chunk at `offset` (u32 offset and up
// to kMaxChunkData bytes of the blob from there).
std::vector<std::uint8_t> blob_begin_payload(const std::vector<std::uint8_t>& blob);
std::vector<std::uint8_t> blob_chunk_payload(const std::vector<std::uint8_t>& blob, std::size_t offset);
// "blob-commit" (for messages).
const char* name_of(MessageType type);

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_LINK_H_
