// One PIL firmware running under qemu-system-arm, and the request/reply link to it. run_pil()
// is built on this; tests use it to send malformed frames and uploads.
#ifndef SAFEPILCO_PIL_SESSION_H_
#define SAFEPILCO_PIL_SESSION_H_

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/pil/link.h"
#include "safepilco/pil_protocol.h"

namespace safepilco::pil {

struct SessionOptions {
  std::string board = "mps2-an386";
  std::filesystem::path firmware;  // must exist
  std::string qemu = "qemu-system-arm";
  std::chrono::milliseconds boot_timeout{10000};
  std::chrono::milliseconds reply_timeout{5000};
};

class QemuProcess;

class PilSession {
 public:
  // Starts QEMU and waits until the firmware answers kHello; throws PilError on failure.
  explicit PilSession(const SessionOptions& options);
  ~PilSession();  // asks the firmware to shut down, then stops QEMU; never leaves it running
  PilSession(const PilSession&) = delete;
  PilSession& operator=(const PilSession&) = delete;

  // Sends one request frame and returns its reply (throws PilError when none arrives in time,
  // QEMU died, or the reply is malformed).
  Reply request(MessageType type, const std::vector<std::uint8_t>& payload = {});
  // Sends raw bytes (a deliberately broken frame) and returns the next reply frame, whatever
  // its sequence number.
  Reply send_raw(const std::vector<std::uint8_t>& bytes);
  // Sends raw bytes and does not wait for anything.
  void write_raw(const std::vector<std::uint8_t>& bytes);

  HelloReply hello();
  HelloReply configure(const PlantConfig& config);
  StepReply step(const std::vector<float>& state);
  void reset_gate();
  // Uploads a blob in chunks and commits it. Link-level refusals throw PilError; the loader's
  // verdict is in the returned CommitReply (blob_error 0: installed).
  CommitReply upload(const std::vector<std::uint8_t>& blob);
  // Ends the firmware with kShutdown and returns QEMU's exit status (0 on a clean stop).
  int shutdown();

  const HelloReply& boot_hello() const { return boot_hello_; }
  // The firmware's semihosting console and QEMU's own messages so far.
  std::string console_log() const;

 private:
  std::vector<std::uint8_t> frame(MessageType type, const std::vector<std::uint8_t>& payload);
  Reply exchange(MessageType type, const std::vector<std::uint8_t>& payload, std::chrono::milliseconds timeout,
                 const char* what);
  // The next reply frame with this sequence number (any, when nullopt).
  Reply await_reply(const std::optional<std::uint8_t>& sequence, std::chrono::milliseconds timeout, const char* what);
  std::optional<Reply> take_frame(const std::optional<std::uint8_t>& sequence);
  void expect_empty_reply(const Reply& reply, MessageType type);
  // The payload of a `type` reply; fails on an error reply or a malformed one.
  template <typename Payload>
  Payload decode(const Reply& reply, MessageType type, bool (*decoder)(const std::uint8_t*, std::size_t, Payload&));
  [[noreturn]] void fail(const std::string& message);

  SessionOptions options_;
  std::unique_ptr<QemuProcess> qemu_;
  FrameReader reader_;
  std::uint8_t sequence_ = 0;
  HelloReply boot_hello_;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_SESSION_H_
