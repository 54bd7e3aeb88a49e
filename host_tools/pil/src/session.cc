#include "safepilco/pil/session.h"

#include <algorithm>
#include <optional>
#include <sstream>

#include "qemu_process.h"
#include "safepilco/pil/pil.h"

namespace safepilco::pil {
namespace {

constexpr std::uint8_t type_of(MessageType type) { return static_cast<std::uint8_t>(type); }

constexpr auto kShutdownWait = std::chrono::milliseconds(2000);
constexpr auto kExitGrace = std::chrono::milliseconds(200);
// How long the boot hello waits for its reply before it is sent again (see PilSession()).
constexpr auto kBootHelloRetry = std::chrono::milliseconds(250);

}  // namespace

PilSession::PilSession(const SessionOptions& options) : options_(options) {
  if (!std::filesystem::is_regular_file(options_.firmware)) {
    throw PilError("pil: firmware image not found: " + options_.firmware.string() + " (build the " + options_.board +
                   " preset first, see docs/pil.md)");
  }
  qemu_ = std::make_unique<QemuProcess>(options_.qemu, options_.board, options_.firmware);
  // Hello at boot, repeated every kBootHelloRetry until boot_timeout: a UART may drop what
  // arrives before the firmware enables it (QEMU's STM32 USART model does, as a real one does
  // before reset ends), and the host writes as soon as QEMU starts. A late reply to an earlier
  // hello is skipped by its sequence number.
  const auto boot_deadline = std::chrono::steady_clock::now() + options_.boot_timeout;
  std::optional<Reply> boot_reply;
  while (!boot_reply) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= boot_deadline) {
      fail("no reply to hello at boot within " + std::to_string(options_.boot_timeout.count()) +
           " ms: the firmware stalled");
    }
    const std::uint8_t sequence = ++sequence_;
    const std::vector<std::uint8_t> bytes = frame(MessageType::kHello, {});
    if (!qemu_->write_all(bytes.data(), bytes.size())) fail("cannot write to QEMU's serial link");
    const auto retry_at = std::min(boot_deadline, now + kBootHelloRetry);
    std::uint8_t buffer[256];
    while (!(boot_reply = take_frame(sequence)) && std::chrono::steady_clock::now() < retry_at) {
      const auto wait =
          std::chrono::duration_cast<std::chrono::milliseconds>(retry_at - std::chrono::steady_clock::now());
      const std::optional<std::size_t> got =
          qemu_->read_some(buffer, sizeof buffer, std::max(wait, std::chrono::milliseconds(1)));
      if (!got) fail("the serial link closed while waiting for the reply to hello at boot");
      if (*got == 0 && qemu_->exit_status()) fail("QEMU ended while waiting for the reply to hello at boot");
      reader_.append(buffer, *got);
    }
  }
  const Reply reply = *boot_reply;
  if (reply.type != (type_of(MessageType::kHello) | kReplyBit) ||
      !decode_hello_reply(reply.payload.data(), reply.payload.size(), boot_hello_)) {
    fail("the firmware's boot reply is not a hello reply: is " + options_.firmware.string() + " the PIL firmware?");
  }
  if (boot_hello_.protocol_version != kProtocolVersion) {
    fail("the firmware speaks PIL protocol version " + std::to_string(boot_hello_.protocol_version) + ", this host " +
         std::to_string(kProtocolVersion));
  }
  if (options_.board != boot_hello_.board) {
    fail("the firmware was built for " + std::string(boot_hello_.board) + ", not " + options_.board);
  }
}

PilSession::~PilSession() {
  if (!qemu_ || qemu_->exit_status()) return;
  // Best effort: a clean stop lets QEMU exit by itself; the process destructor kills otherwise.
  const std::vector<std::uint8_t> bytes = frame(MessageType::kShutdown, {});
  if (qemu_->write_all(bytes.data(), bytes.size())) qemu_->wait(kShutdownWait);
}

std::vector<std::uint8_t> PilSession::frame(MessageType type, const std::vector<std::uint8_t>& payload) {
  return request_frame(type, sequence_, payload);
}

void PilSession::fail(const std::string& message) {
  std::ostringstream text;
  text << "pil: " << message;
  // A closed link usually means QEMU is on its way out: give it a moment to say how it ended.
  if (const auto status = qemu_->wait_exit(kExitGrace)) text << " (QEMU exited with status " << *status << ")";
  const std::string log = qemu_->log();
  if (!log.empty()) text << "\n--- QEMU output (" << qemu_->command_line() << ")\n" << log;
  qemu_->wait(std::chrono::milliseconds(0));  // stop it now: nothing is left to talk to
  throw PilError(text.str());
}

std::optional<Reply> PilSession::take_frame(const std::optional<std::uint8_t>& sequence) {
  Reply reply;
  const FrameReader::Status status = reader_.take(sequence, reply);
  if (status == FrameReader::Status::kCorrupt) {
    fail(std::string("corrupt reply frame from the firmware (") + to_string(reader_.error()) + ")");
  }
  if (status == FrameReader::Status::kNone) return std::nullopt;
  return reply;
}

Reply PilSession::await_reply(const std::optional<std::uint8_t>& sequence, std::chrono::milliseconds timeout,
                              const char* what) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::uint8_t buffer[256];
  for (;;) {
    if (std::optional<Reply> reply = take_frame(sequence)) return *reply;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      fail(std::string("no reply to ") + what + " within " + std::to_string(timeout.count()) +
           " ms: the firmware stalled");
    }
    const auto wait =
        std::min(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now), std::chrono::milliseconds(50));
    const std::optional<std::size_t> got = qemu_->read_some(buffer, sizeof buffer, wait);
    if (!got) fail(std::string("the serial link closed while waiting for the reply to ") + what);
    if (*got == 0 && qemu_->exit_status()) fail(std::string("QEMU ended while waiting for the reply to ") + what);
    reader_.append(buffer, *got);
  }
}

Reply PilSession::exchange(MessageType type, const std::vector<std::uint8_t>& payload,
                           std::chrono::milliseconds timeout, const char* what) {
  const std::uint8_t sequence = ++sequence_;
  const std::vector<std::uint8_t> bytes = frame(type, payload);
  if (!qemu_->write_all(bytes.data(), bytes.size())) fail("cannot write to QEMU's serial link");
  return await_reply(sequence, timeout, what);
}

Reply PilSession::request(MessageType type, const std::vector<std::uint8_t>& payload) {
  return exchange(type, payload, options_.reply_timeout, name_of(type));
}

void PilSession::write_raw(const std::vector<std::uint8_t>& bytes) {
  if (!qemu_->write_all(bytes.data(), bytes.size())) fail("cannot write to QEMU's serial link");
}

Reply PilSession::send_raw(const std::vector<std::uint8_t>& bytes) {
  write_raw(bytes);
  // A broken frame's reply echoes whatever sequence byte the firmware saw: take the next frame.
  return await_reply(std::nullopt, options_.reply_timeout, "a raw frame");
}

void PilSession::expect_empty_reply(const Reply& reply, MessageType type) {
  if (reply.is_error()) {
    fail(std::string("the firmware refused ") + name_of(type) + ": " + to_string(reply.error().error));
  }
  if (reply.type != (type_of(type) | kReplyBit) || !reply.payload.empty()) {
    fail(std::string("unexpected reply to ") + name_of(type));
  }
}

template <typename Payload>
Payload PilSession::decode(const Reply& reply, MessageType type,
                           bool (*decoder)(const std::uint8_t*, std::size_t, Payload&)) {
  if (reply.is_error())
    fail(std::string("the firmware refused ") + name_of(type) + ": " + to_string(reply.error().error));
  Payload payload;
  if (reply.type != (type_of(type) | kReplyBit) || !decoder(reply.payload.data(), reply.payload.size(), payload)) {
    fail(std::string("malformed reply to ") + name_of(type));
  }
  return payload;
}

HelloReply PilSession::hello() { return decode(request(MessageType::kHello), MessageType::kHello, decode_hello_reply); }

HelloReply PilSession::configure(const PlantConfig& config) {
  std::vector<std::uint8_t> payload(kMaxPayload);
  const std::size_t size = encode_plant_config(config, payload.data());
  if (size == 0) {
    throw PilError("pil: plant dims " + std::to_string(config.state_dim) + "/" + std::to_string(config.action_dim) +
                   " exceed the protocol's capacity");
  }
  payload.resize(size);
  const Reply reply = request(MessageType::kConfigure, payload);
  if (reply.is_error() && reply.error().error == LinkError::kNoPredictiveGate) {
    fail("the firmware for " + options_.board +
         " has no predictive gate (no room for its models); run the plain gate, or an MPS2 board");
  }
  return decode(reply, MessageType::kConfigure, decode_hello_reply);
}

StepReply PilSession::step(const std::vector<float>& state) {
  std::vector<std::uint8_t> payload(4 * state.size());
  for (std::size_t d = 0; d < state.size(); ++d) put_f32(payload.data() + 4 * d, state[d]);
  return decode(request(MessageType::kStep, payload), MessageType::kStep, decode_step_reply);
}

void PilSession::reset_gate() { expect_empty_reply(request(MessageType::kResetGate), MessageType::kResetGate); }

CommitReply PilSession::upload(const std::vector<std::uint8_t>& blob) {
  const Reply begun = request(MessageType::kBlobBegin, blob_begin_payload(blob));
  if (begun.is_error() && begun.error().error == LinkError::kBlobTooLarge) {
    fail("the blob (" + std::to_string(blob.size()) + " bytes) does not fit the firmware's staging buffer (" +
         std::to_string(boot_hello_.max_blob_size) + " bytes)");
  }
  expect_empty_reply(begun, MessageType::kBlobBegin);
  for (std::size_t offset = 0; offset < blob.size(); offset += kMaxChunkData) {
    expect_empty_reply(request(MessageType::kBlobChunk, blob_chunk_payload(blob, offset)), MessageType::kBlobChunk);
  }
  return decode(request(MessageType::kBlobCommit), MessageType::kBlobCommit, decode_commit_reply);
}

int PilSession::shutdown() {
  expect_empty_reply(request(MessageType::kShutdown), MessageType::kShutdown);
  return qemu_->wait(kShutdownWait);
}

std::string PilSession::console_log() const { return qemu_->log(); }

}  // namespace safepilco::pil
