#include "safepilco/pil/link.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <string>

#include "fd_read.h"
#include "safepilco/pil/pil.h"

namespace safepilco::pil {

ErrorReply Reply::error() const {
  ErrorReply reply;
  if (!decode_error_reply(payload.data(), payload.size(), reply)) {
    throw PilError("pil: malformed error reply from the firmware");
  }
  return reply;
}

std::optional<std::size_t> read_fd(int fd, std::uint8_t* out, std::size_t capacity, std::chrono::milliseconds timeout) {
  pollfd ready_fd{fd, POLLIN, 0};
  const int ready = ::poll(&ready_fd, 1, static_cast<int>(timeout.count()));
  if (ready == 0) return std::size_t{0};
  if (ready < 0) return errno == EINTR ? std::optional<std::size_t>{0} : std::nullopt;
  const ssize_t got = ::read(fd, out, capacity);
  if (got > 0) return static_cast<std::size_t>(got);
  if (got < 0 && (errno == EINTR || errno == EAGAIN)) return std::size_t{0};
  return std::nullopt;  // 0: the other end closed; EIO: a serial adapter went away
}

void FrameReader::append(const std::uint8_t* data, std::size_t size) {
  pending_.insert(pending_.end(), data, data + size);
}

FrameReader::Status FrameReader::take(const std::optional<std::uint8_t>& sequence, Reply& reply) {
  while (!pending_.empty()) {
    const std::uint8_t byte = pending_.front();
    pending_.pop_front();
    const FrameDecoder::Status status = decoder_.push(byte);
    if (status == FrameDecoder::Status::kError) return Status::kCorrupt;
    if (status != FrameDecoder::Status::kFrame) continue;
    const Frame& frame = decoder_.frame();
    if (sequence && frame.sequence != *sequence) continue;  // a late reply to an abandoned request
    reply = Reply{frame.type, std::vector<std::uint8_t>(frame.payload, frame.payload + frame.length)};
    return Status::kFrame;
  }
  return Status::kNone;
}

void FrameReader::clear() {
  pending_.clear();
  decoder_ = FrameDecoder();
}

std::vector<std::uint8_t> request_frame(MessageType type, std::uint8_t sequence,
                                        const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> bytes(kMaxFrameSize);
  const std::size_t size = encode_frame(static_cast<std::uint8_t>(type), sequence, payload.data(), payload.size(),
                                        bytes.data(), bytes.size());
  if (size == 0) throw PilError("pil: request payload of " + std::to_string(payload.size()) + " bytes too large");
  bytes.resize(size);
  return bytes;
}

std::vector<std::uint8_t> blob_begin_payload(const std::vector<std::uint8_t>& blob) {
  std::vector<std::uint8_t> payload(4);
  put_u32(payload.data(), static_cast<std::uint32_t>(blob.size()));
  return payload;
}

std::vector<std::uint8_t> blob_chunk_payload(const std::vector<std::uint8_t>& blob, std::size_t offset) {
  const std::size_t size = std::min(kMaxChunkData, blob.size() - offset);
  std::vector<std::uint8_t> chunk(4 + size);
  put_u32(chunk.data(), static_cast<std::uint32_t>(offset));
  std::copy_n(blob.begin() + static_cast<std::ptrdiff_t>(offset), size, chunk.begin() + 4);
  return chunk;
}

const char* name_of(MessageType type) {
  switch (type) {
    case MessageType::kHello: return "hello";
    case MessageType::kConfigure: return "configure";
    case MessageType::kStep: return "step";
    case MessageType::kResetGate: return "reset-gate";
    case MessageType::kBlobBegin: return "blob-begin";
    case MessageType::kBlobChunk: return "blob-chunk";
    case MessageType::kBlobCommit: return "blob-commit";
    case MessageType::kBlobStore: return "blob-store";
    case MessageType::kShutdown: return "shutdown";
    case MessageType::kError: return "error";
  }
  return "unknown";
}

}  // namespace safepilco::pil
