// The update service's host side without a device: UploadClient over a scripted device that
// decodes each request with lib's codec and answers as told (or not at all, or with garbage),
// and SerialPort's refusals of what is not a serial port.
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <algorithm>
#include <deque>
#include <functional>
#include <string>

#include "safepilco/pil/pil.h"
#include "safepilco/pil/serial_port.h"
#include "safepilco/pil/upload.h"

namespace pil = safepilco::pil;

namespace {

using Answer = std::function<std::vector<std::uint8_t>(const pil::Frame&)>;

std::vector<std::uint8_t> frame_bytes(std::uint8_t type, std::uint8_t sequence,
                                      const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(pil::kMaxFrameSize);
  out.resize(pil::encode_frame(type, sequence, payload.data(), payload.size(), out.data(), out.size()));
  return out;
}

std::vector<std::uint8_t> reply_to(const pil::Frame& request, const std::vector<std::uint8_t>& payload = {}) {
  return frame_bytes(static_cast<std::uint8_t>(request.type | pil::kReplyBit), request.sequence, payload);
}

pil::HelloReply device_hello() {
  pil::HelloReply hello;
  std::snprintf(hello.board, sizeof hello.board, "fake");
  hello.max_blob_size = 2660;
  hello.policy_source = pil::PolicySource::kBuiltIn;
  hello.content_id = 11;
  return hello;
}

// The device's side: each complete request frame goes to `answer`, whose bytes come back.
class FakeDevice final : public pil::ByteLink {
 public:
  explicit FakeDevice(Answer answer) : answer_(std::move(answer)) {}
  bool write_all(const std::uint8_t* data, std::size_t size) override {
    if (closed) return false;
    for (std::size_t i = 0; i < size; ++i) {
      if (decoder_.push(data[i]) != pil::FrameDecoder::Status::kFrame) continue;
      const pil::Frame& frame = decoder_.frame();
      requests.push_back(static_cast<pil::MessageType>(frame.type));
      if (frame.type == static_cast<std::uint8_t>(pil::MessageType::kBlobChunk)) {
        received.insert(received.end(), frame.payload + 4, frame.payload + frame.length);
      }
      const std::vector<std::uint8_t> bytes = answer_(frame);
      to_host_.insert(to_host_.end(), bytes.begin(), bytes.end());
    }
    return true;
  }
  std::optional<std::size_t> read_some(std::uint8_t* out, std::size_t capacity, std::chrono::milliseconds) override {
    if (to_host_.empty() && closed) return std::nullopt;
    std::size_t n = 0;
    for (; n < capacity && !to_host_.empty(); ++n) {
      out[n] = to_host_.front();
      to_host_.pop_front();
    }
    return n;
  }

  bool closed = false;
  std::vector<pil::MessageType> requests;
  std::vector<std::uint8_t> received;

 private:
  Answer answer_;
  pil::FrameDecoder decoder_;
  std::deque<std::uint8_t> to_host_;
};

// A good update service: hello, empty replies to begin and chunks, `verdict` for blob-store.
Answer service(const pil::StoreReply& verdict) {
  return [verdict](const pil::Frame& request) {
    std::uint8_t payload[pil::kMaxPayload];
    switch (static_cast<pil::MessageType>(request.type)) {
      case pil::MessageType::kHello: {
        const std::size_t n = pil::encode_hello_reply(device_hello(), payload);
        return reply_to(request, std::vector<std::uint8_t>(payload, payload + n));
      }
      case pil::MessageType::kBlobStore: {
        const std::size_t n = pil::encode_store_reply(verdict, payload);
        return reply_to(request, std::vector<std::uint8_t>(payload, payload + n));
      }
      default: return reply_to(request);
    }
  };
}

pil::UploadOptions quick() {
  pil::UploadOptions options;
  options.hello_timeout = std::chrono::milliseconds(300);
  options.hello_retry = std::chrono::milliseconds(20);
  options.reply_timeout = std::chrono::milliseconds(100);
  options.store_timeout = std::chrono::milliseconds(100);
  return options;
}

std::vector<std::uint8_t> blob_of(std::size_t size) {
  std::vector<std::uint8_t> blob(size);
  for (std::size_t i = 0; i < size; ++i) blob[i] = static_cast<std::uint8_t>(i * 7 + 1);
  return blob;
}

std::string failure_of(const std::function<void()>& body) {
  try {
    body();
  } catch (const pil::PilError& error) {
    return error.what();
  }
  return "(no error)";
}

}  // namespace

TEST(UploadClient, SendsTheBlobInChunksAndReturnsTheVerdict) {
  pil::StoreReply verdict;
  verdict.slot = 2;
  verdict.sequence = 5;
  verdict.policy_source = pil::PolicySource::kStored;
  FakeDevice device(service(verdict));
  pil::UploadClient client(device, quick());
  const pil::HelloReply hello = client.hello();
  EXPECT_STREQ(hello.board, "fake");
  const std::vector<std::uint8_t> blob = blob_of(1200);  // three chunks: 508 + 508 + 184
  const pil::StoreReply got = client.store(blob);
  EXPECT_EQ(got.store_error, 0);
  EXPECT_EQ(got.sequence, 5u);
  EXPECT_EQ(got.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(device.received, blob);
  const std::vector<pil::MessageType> expected = {pil::MessageType::kHello,     pil::MessageType::kBlobBegin,
                                                  pil::MessageType::kBlobChunk, pil::MessageType::kBlobChunk,
                                                  pil::MessageType::kBlobChunk, pil::MessageType::kBlobStore};
  EXPECT_EQ(device.requests, expected);
}

TEST(UploadClient, TheDevicesRefusalIsAVerdictNotAnError) {
  pil::StoreReply verdict;
  verdict.store_error = 1;  // StoreError::kBlobRefused
  verdict.blob_error = 8;
  verdict.offset = 268;
  FakeDevice device(service(verdict));
  pil::UploadClient client(device, quick());
  client.hello();
  const pil::StoreReply got = client.store(blob_of(272));
  EXPECT_EQ(got.store_error, 1);
  EXPECT_EQ(got.blob_error, 8);
  EXPECT_EQ(got.offset, 268u);
}

TEST(UploadClient, HelloIsRepeatedUntilTheDeviceAnswersAndLateRepliesAreSkipped) {
  int hellos = 0;
  const Answer good = service(pil::StoreReply{});
  FakeDevice device([&](const pil::Frame& request) {
    if (request.type != static_cast<std::uint8_t>(pil::MessageType::kHello)) return good(request);
    ++hellos;
    if (hellos < 3) return std::vector<std::uint8_t>{};  // dropped (a UART not yet enabled)
    // A stale reply to an earlier sequence number first, then the real one.
    pil::Frame stale = request;
    stale.sequence = static_cast<std::uint8_t>(request.sequence - 1);
    std::vector<std::uint8_t> bytes = reply_to(stale);
    const std::vector<std::uint8_t> real = good(request);
    bytes.insert(bytes.end(), real.begin(), real.end());
    return bytes;
  });
  pil::UploadClient client(device, quick());
  EXPECT_EQ(client.hello().content_id, 11u);
  EXPECT_EQ(hellos, 3);
}

TEST(UploadClient, ASilentDeviceTimesOut) {
  FakeDevice device([](const pil::Frame&) { return std::vector<std::uint8_t>{}; });
  pil::UploadClient client(device, quick());
  const std::string message = failure_of([&] { client.hello(); });
  EXPECT_NE(message.find("no reply to hello within 300 ms"), std::string::npos) << message;
}

TEST(UploadClient, GarbageRepliesAreReported) {
  FakeDevice device([](const pil::Frame& request) {
    std::vector<std::uint8_t> bytes = reply_to(request);
    bytes.back() ^= 0x5A;  // CRC broken
    return bytes;
  });
  pil::UploadClient client(device, quick());
  const std::string message = failure_of([&] { client.hello(); });
  EXPECT_NE(message.find("corrupt reply to hello (bad_crc)"), std::string::npos) << message;
}

TEST(UploadClient, LineNoiseWithoutAFrameIsATimeout) {
  FakeDevice device([](const pil::Frame&) { return std::vector<std::uint8_t>(64, 0xAA); });
  pil::UploadClient client(device, quick());
  EXPECT_NE(failure_of([&] { client.hello(); }).find("no reply to hello"), std::string::npos);
}

TEST(UploadClient, AReplyOfTheWrongTypeOrSizeIsReported) {
  FakeDevice wrong_type([](const pil::Frame& request) {
    return frame_bytes(0x83, request.sequence, {});  // a step reply
  });
  pil::UploadClient client(wrong_type, quick());
  std::string message = failure_of([&] { client.hello(); });
  EXPECT_NE(message.find("is it running the SafePILCO firmware?"), std::string::npos) << message;

  FakeDevice short_store([](const pil::Frame& request) {
    if (request.type == static_cast<std::uint8_t>(pil::MessageType::kHello)) return service({})(request);
    if (request.type == static_cast<std::uint8_t>(pil::MessageType::kBlobStore)) return reply_to(request, {1, 2, 3});
    return reply_to(request);
  });
  pil::UploadClient other(short_store, quick());
  other.hello();
  message = failure_of([&] { other.store(blob_of(100)); });
  EXPECT_NE(message.find("malformed reply to blob-store"), std::string::npos) << message;
}

TEST(UploadClient, ALinkRefusalNamesTheRequestAndTheError) {
  FakeDevice device([](const pil::Frame& request) {
    if (request.type == static_cast<std::uint8_t>(pil::MessageType::kHello)) return service({})(request);
    std::uint8_t payload[8];
    const std::size_t n = pil::encode_error_reply({pil::LinkError::kBlobTooLarge, request.type}, payload);
    return frame_bytes(0xFF, request.sequence, std::vector<std::uint8_t>(payload, payload + n));
  });
  pil::UploadClient client(device, quick());
  client.hello();
  const std::string message = failure_of([&] { client.store(blob_of(100)); });
  EXPECT_NE(message.find("the device refused blob-begin: blob_too_large"), std::string::npos) << message;
}

// A device that refuses the first `damaged` blob-chunks with `error`, as for bytes garbled on the way.
Answer damaging(int damaged, pil::LinkError error) {
  return [damaged, error, count = 0](const pil::Frame& request) mutable {
    if (request.type != static_cast<std::uint8_t>(pil::MessageType::kBlobChunk) || count++ >= damaged) {
      return service({})(request);
    }
    std::uint8_t payload[8];
    const std::size_t n = pil::encode_error_reply({error, request.type}, payload);
    return frame_bytes(0xFF, request.sequence, std::vector<std::uint8_t>(payload, payload + n));
  };
}

TEST(UploadClient, ATransferDamagedOnTheLineStartsAgain) {
  FakeDevice device(damaging(1, pil::LinkError::kBadCrc));
  pil::UploadClient client(device, quick());
  client.hello();
  const std::vector<std::uint8_t> blob = blob_of(600);
  EXPECT_EQ(client.store(blob).store_error, 0);
  const auto begins = std::count(device.requests.begin(), device.requests.end(), pil::MessageType::kBlobBegin);
  EXPECT_EQ(begins, 2);
  // What arrived: the first chunk of the damaged attempt (refused), then the whole blob again.
  EXPECT_EQ(std::vector<std::uint8_t>(device.received.end() - 600, device.received.end()), blob);

  FakeDevice hopeless(damaging(100, pil::LinkError::kFrameTimeout));
  pil::UploadClient other(hopeless, quick());
  other.hello();
  const std::string message = failure_of([&] { other.store(blob); });
  EXPECT_NE(message.find("damaged frames (frame_timeout) in each of 3 attempts"), std::string::npos) << message;
}

TEST(UploadClient, AClosedLinkIsReported) {
  FakeDevice device([](const pil::Frame&) { return std::vector<std::uint8_t>{}; });
  device.closed = true;
  pil::UploadClient client(device, quick());
  EXPECT_NE(failure_of([&] { client.hello(); }).find("cannot write hello"), std::string::npos);
}

TEST(UploadClient, AProtocolVersionMismatchIsReported) {
  FakeDevice device([](const pil::Frame& request) {
    pil::HelloReply hello = device_hello();
    hello.protocol_version = pil::kProtocolVersion + 1;
    std::uint8_t payload[pil::kMaxPayload];
    const std::size_t n = pil::encode_hello_reply(hello, payload);
    return reply_to(request, std::vector<std::uint8_t>(payload, payload + n));
  });
  pil::UploadClient client(device, quick());
  const std::string message = failure_of([&] { client.hello(); });
  EXPECT_NE(message.find("protocol version " + std::to_string(pil::kProtocolVersion + 1) + ", this host " +
                         std::to_string(pil::kProtocolVersion)),
            std::string::npos)
      << message;
}

TEST(SerialPort, RefusesWhatIsNotASerialPort) {
  std::string message = failure_of([] { pil::SerialPort port("/dev/null", 115200); });
  EXPECT_NE(message.find("serial port /dev/null: not a terminal"), std::string::npos) << message;
  message = failure_of([] { pil::SerialPort port("/nonexistent/ttyUSB9", 115200); });
  EXPECT_NE(message.find("cannot open serial port /nonexistent/ttyUSB9: No such file or directory"), std::string::npos)
      << message;
  message = failure_of([] { pil::SerialPort port("/dev/null", 12345); });
  EXPECT_NE(message.find("unsupported baud rate 12345"), std::string::npos) << message;
}

TEST(SerialPort, CarriesBytesBothWaysOnAPseudoTerminal) {
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::close(slave);
  {
    pil::SerialPort port(name, 115200);
    const std::uint8_t out[] = {0x53, 0x50, 0x0A, 0x0D, 0x00, 0xFF};  // raw: no CR/LF translation
    ASSERT_TRUE(port.write_all(out, sizeof out));
    std::uint8_t seen[sizeof out] = {};
    ASSERT_EQ(::read(master, seen, sizeof seen), static_cast<ssize_t>(sizeof seen));
    EXPECT_EQ(std::vector<std::uint8_t>(seen, seen + sizeof seen), std::vector<std::uint8_t>(out, out + sizeof out));
    ASSERT_EQ(::write(master, out, sizeof out), static_cast<ssize_t>(sizeof out));
    std::uint8_t back[16] = {};
    std::size_t got = 0;
    while (got < sizeof out) {
      const std::optional<std::size_t> n =
          port.read_some(back + got, sizeof back - got, std::chrono::milliseconds(500));
      ASSERT_TRUE(n && *n > 0);
      got += *n;
    }
    EXPECT_EQ(std::vector<std::uint8_t>(back, back + got), std::vector<std::uint8_t>(out, out + sizeof out));
    std::uint8_t none[4];
    EXPECT_EQ(port.read_some(none, sizeof none, std::chrono::milliseconds(20)), std::optional<std::size_t>(0));
  }
  ::close(master);
}
