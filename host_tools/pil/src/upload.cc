#include "safepilco/pil/upload.h"

#include <algorithm>
#include <string>

#include "safepilco/pil/pil.h"

namespace safepilco::pil {
namespace {

using Clock = std::chrono::steady_clock;

std::uint8_t reply_type(MessageType type) {
  return static_cast<std::uint8_t>(static_cast<std::uint8_t>(type) | kReplyBit);
}

std::string ms(std::chrono::milliseconds t) { return std::to_string(t.count()) + " ms"; }

[[noreturn]] void fail(const std::string& message) { throw PilError("upload: " + message); }

void check_not_refused(const Reply& reply, MessageType type) {
  if (reply.is_error())
    fail(std::string("the device refused ") + name_of(type) + ": " + to_string(reply.error().error));
  if (reply.type != reply_type(type)) {
    fail(std::string("the device answered ") + name_of(type) + " with a frame of type " + std::to_string(reply.type) +
         ": is it running the SafePILCO firmware?");
  }
}

}  // namespace

UploadClient::UploadClient(ByteLink& link, const UploadOptions& options) : link_(link), options_(options) {}

bool UploadClient::await(std::uint8_t sequence, Clock::time_point deadline, MessageType type, Reply& reply) {
  std::uint8_t buffer[256];
  for (;;) {
    const FrameReader::Status status = reader_.take(sequence, reply);
    if (status == FrameReader::Status::kFrame) return true;
    if (status == FrameReader::Status::kCorrupt) {
      fail(std::string("corrupt reply to ") + name_of(type) + " (" + to_string(reader_.error()) +
           "): line noise, a wrong baud rate, or not the SafePILCO firmware");
    }
    const auto now = Clock::now();
    if (now >= deadline) return false;
    const auto wait =
        std::min(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now), std::chrono::milliseconds(50));
    const std::optional<std::size_t> got =
        link_.read_some(buffer, sizeof buffer, std::max(wait, std::chrono::milliseconds(1)));
    if (!got) fail(std::string("the serial link closed while waiting for the reply to ") + name_of(type));
    reader_.append(buffer, *got);
  }
}

Reply UploadClient::exchange(MessageType type, const std::vector<std::uint8_t>& payload,
                             std::chrono::milliseconds timeout) {
  const std::uint8_t sequence = ++sequence_;
  const std::vector<std::uint8_t> bytes = request_frame(type, sequence, payload);
  if (!link_.write_all(bytes.data(), bytes.size()))
    fail(std::string("cannot write ") + name_of(type) + " to the serial link");
  Reply reply;
  if (!await(sequence, Clock::now() + timeout, type, reply)) {
    fail(std::string("no reply to ") + name_of(type) + " within " + ms(timeout));
  }
  return reply;
}

void UploadClient::expect_empty(const Reply& reply, MessageType type) {
  check_not_refused(reply, type);
  if (!reply.payload.empty()) fail(std::string("malformed reply to ") + name_of(type));
}

HelloReply UploadClient::hello() {
  const auto deadline = Clock::now() + options_.hello_timeout;
  Reply reply;
  for (;;) {
    const auto now = Clock::now();
    if (now >= deadline) {
      fail("no reply to hello within " + ms(options_.hello_timeout) +
           ": is the device connected, powered and running the SafePILCO firmware, at this baud rate?");
    }
    const std::uint8_t sequence = ++sequence_;
    const std::vector<std::uint8_t> bytes = request_frame(MessageType::kHello, sequence, {});
    if (!link_.write_all(bytes.data(), bytes.size())) fail("cannot write hello to the serial link");
    // A late reply to an earlier hello is skipped by its sequence number.
    if (await(sequence, std::min(deadline, now + options_.hello_retry), MessageType::kHello, reply)) break;
  }
  check_not_refused(reply, MessageType::kHello);
  HelloReply hello;
  if (!decode_hello_reply(reply.payload.data(), reply.payload.size(), hello)) fail("malformed reply to hello");
  if (hello.protocol_version != kProtocolVersion) {
    fail("the device speaks protocol version " + std::to_string(hello.protocol_version) + ", this host " +
         std::to_string(kProtocolVersion));
  }
  return hello;
}

std::optional<LinkError> UploadClient::transfer(const std::vector<std::uint8_t>& blob, Reply& stored) {
  // The device refusing a request for bytes damaged on the way (the frame's CRC, its length, a
  // frame cut short) is worth another try; any other refusal is final.
  const auto damaged = [](const Reply& reply) -> std::optional<LinkError> {
    if (!reply.is_error()) return std::nullopt;
    const LinkError error = reply.error().error;
    if (error == LinkError::kBadCrc || error == LinkError::kBadLength || error == LinkError::kFrameTimeout)
      return error;
    return std::nullopt;
  };
  Reply reply = exchange(MessageType::kBlobBegin, blob_begin_payload(blob), options_.reply_timeout);
  if (const auto error = damaged(reply)) return error;
  expect_empty(reply, MessageType::kBlobBegin);
  for (std::size_t offset = 0; offset < blob.size(); offset += kMaxChunkData) {
    reply = exchange(MessageType::kBlobChunk, blob_chunk_payload(blob, offset), options_.reply_timeout);
    if (const auto error = damaged(reply)) return error;
    expect_empty(reply, MessageType::kBlobChunk);
  }
  stored = exchange(MessageType::kBlobStore, {}, options_.store_timeout);
  return damaged(stored);
}

StoreReply UploadClient::store(const std::vector<std::uint8_t>& blob) {
  Reply reply;
  for (int attempt = 1;; ++attempt) {
    const std::optional<LinkError> damaged = transfer(blob, reply);
    if (!damaged) break;
    if (attempt == options_.transfer_attempts) {
      fail(std::string("the device received damaged frames (") + to_string(*damaged) + ") in each of " +
           std::to_string(attempt) + " attempts: line noise, a wrong baud rate, or a line that stalls mid-frame");
    }
  }
  check_not_refused(reply, MessageType::kBlobStore);
  StoreReply verdict;
  if (!decode_store_reply(reply.payload.data(), reply.payload.size(), verdict)) fail("malformed reply to blob-store");
  return verdict;
}

}  // namespace safepilco::pil
