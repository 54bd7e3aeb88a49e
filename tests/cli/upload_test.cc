// `safepilco upload` against the PIL firmware's update service under QEMU, its serial link on a
// pseudo-terminal (pil::EmulatedDevice) as a board's USB-serial adapter would be: a good blob
// stored, committed and still running after a system reset; a refused blob (corrupt CRC) with the
// loader's error and the old policy kept; a link dropped and a reset mid-transfer, each keeping
// the old policy with the next upload succeeding; bad input with its exit code; on the STM32F4,
// the image on the real flash driver reporting that QEMU cannot erase. The simulated flash is RAM
// outside the image: it survives a reset inside one QEMU process, not a new QEMU.
// Arguments: board, firmware, [flash-driver firmware]. Exits 77 (CTest skip) when the firmware
// has not been built, 1 then when CI is set.
#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_process.h"
#include "safepilco/pil/emulated_device.h"
#include "safepilco/pil/serial_port.h"
#include "safepilco/pil/upload.h"
#include "safepilco/pil_protocol.h"
#include "blob_fixtures.h"

namespace fs = std::filesystem;
namespace pil = safepilco::pil;
using safepilco::cli::testing::CliResult;
using safepilco::cli::testing::contains;
using safepilco::cli::testing::run_cli;

namespace {

std::string g_board;
fs::path g_firmware;
fs::path g_flash_firmware;  // netduinoplus2: the image on the STM32F4 flash driver
fs::path g_work;

// A 2-state, 40-basis blob (648 bytes: two chunks) with its own weights per seed.
std::vector<std::uint8_t> blob(std::uint32_t seed) {
  safepilco::SyntheticPolicy spec{"upload-test", 2, 1, 40};
  spec.seed = seed;
  return pil_test::make_blob(spec);
}

std::string write_file(const std::string& name, const std::vector<std::uint8_t>& bytes) {
  const fs::path path = g_work / name;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

CliResult upload(const std::string& blob_path, const std::string& port, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"upload", "--blob", blob_path, "--port", port};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cli(args, g_work.string());
}

// What the device runs now, from its hello.
pil::HelloReply running(const pil::EmulatedDevice& device) {
  pil::SerialPort port(device.port(), 115200);
  pil::UploadClient client(port, pil::UploadOptions{});
  return client.hello();
}

// An upload left half done: hello, blob-begin and the first chunk, then `half` bytes of the
// second chunk's frame; the port is closed when this returns.
void start_upload(const pil::EmulatedDevice& device, const std::vector<std::uint8_t>& bytes, std::size_t half) {
  ASSERT_GT(bytes.size(), pil::kMaxChunkData);
  pil::SerialPort port(device.port(), 115200);
  pil::UploadClient client(port, pil::UploadOptions{});
  client.hello();
  const auto send = [&](pil::MessageType type, const std::vector<std::uint8_t>& payload, std::uint8_t sequence) {
    const std::vector<std::uint8_t> frame = pil::request_frame(type, sequence, payload);
    ASSERT_TRUE(port.write_all(frame.data(), frame.size()));
  };
  send(pil::MessageType::kBlobBegin, pil::blob_begin_payload(bytes), 101);
  send(pil::MessageType::kBlobChunk, pil::blob_chunk_payload(bytes, 0), 102);
  const std::vector<std::uint8_t> second =
      pil::request_frame(pil::MessageType::kBlobChunk, 103, pil::blob_chunk_payload(bytes, pil::kMaxChunkData));
  ASSERT_TRUE(port.write_all(second.data(), std::min(half, second.size())));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the device takes the bytes in
}

#define EXPECT_UPLOAD(result, code, text)                                                                    \
  do {                                                                                                       \
    const CliResult& r_ = (result);                                                                          \
    EXPECT_EQ(r_.exit_code, code) << "stdout:\n" << r_.out << "\nstderr:\n" << r_.err;                       \
    EXPECT_TRUE(contains(r_.out + r_.err, text)) << "expected '" << (text) << "' in:\n" << r_.out << r_.err; \
  } while (0)

}  // namespace

TEST(Upload, AStoredBlobRunsAndSurvivesAReset) {
  pil::EmulatedDevice device(g_board, g_firmware);
  EXPECT_EQ(running(device).policy_source, pil::PolicySource::kFallback);  // empty slots, no built-in blob
  const std::string a = write_file("a.blob", blob(1));
  const std::string b = write_file("b.blob", blob(2));
  const CliResult first = upload(a, device.port());
  EXPECT_UPLOAD(first, 0, "in slot_a, sequence 1: verified and committed");
  std::printf("%s", first.out.c_str());  // docs/BENCHMARKS.md: the store's update, in instructions
  const pil::HelloReply after_a = running(device);
  EXPECT_EQ(after_a.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(after_a.state_dim, 2);
  device.system_reset();
  const pil::HelloReply rebooted = running(device);
  EXPECT_EQ(rebooted.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(rebooted.content_id, after_a.content_id);

  EXPECT_UPLOAD(upload(b, device.port()), 0, "in slot_b, sequence 2: verified and committed");
  const std::uint64_t b_id = running(device).content_id;
  EXPECT_NE(b_id, after_a.content_id);
  device.system_reset();
  EXPECT_EQ(running(device).content_id, b_id);  // the newer slot wins at boot
  EXPECT_UPLOAD(upload(a, device.port(), {"--baud", "57600"}), 0, "in slot_a, sequence 3");
}

TEST(Upload, ARefusedBlobLeavesTheOldPolicyRunning) {
  pil::EmulatedDevice device(g_board, g_firmware);
  EXPECT_UPLOAD(upload(write_file("a.blob", blob(1)), device.port()), 0, "verified and committed");
  const std::uint64_t a_id = running(device).content_id;
  std::vector<std::uint8_t> corrupt = blob(2);
  corrupt.back() ^= 0x01;  // the blob's CRC no longer matches
  const CliResult refused = upload(write_file("corrupt.blob", corrupt), device.port());
  EXPECT_UPLOAD(refused, 5, "the device's loader refused the blob: crc_mismatch in crc at byte");
  EXPECT_TRUE(contains(refused.err, "flash untouched")) << refused.err;
  EXPECT_EQ(running(device).content_id, a_id);
  device.system_reset();
  const pil::HelloReply rebooted = running(device);
  EXPECT_EQ(rebooted.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(rebooted.content_id, a_id);
}

TEST(Upload, ALinkDroppedMidTransferKeepsTheOldPolicyAndTheNextUploadSucceeds) {
  pil::EmulatedDevice device(g_board, g_firmware);
  EXPECT_UPLOAD(upload(write_file("a.blob", blob(1)), device.port()), 0, "verified and committed");
  const std::uint64_t a_id = running(device).content_id;
  const std::vector<std::uint8_t> b = blob(2);
  start_upload(device, b, 100);  // and the port closes mid-frame
  const pil::HelloReply after_drop = running(device);
  EXPECT_EQ(after_drop.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(after_drop.content_id, a_id);
  EXPECT_UPLOAD(upload(write_file("b.blob", b), device.port()), 0, "in slot_b, sequence 2: verified and committed");
  EXPECT_NE(running(device).content_id, a_id);
}

TEST(Upload, AResetMidTransferKeepsTheOldPolicyAndTheNextUploadSucceeds) {
  pil::EmulatedDevice device(g_board, g_firmware);
  EXPECT_UPLOAD(upload(write_file("a.blob", blob(1)), device.port()), 0, "verified and committed");
  const std::uint64_t a_id = running(device).content_id;
  const std::vector<std::uint8_t> b = blob(2);
  start_upload(device, b, 0);
  device.system_reset();
  const pil::HelloReply after_reset = running(device);
  EXPECT_EQ(after_reset.policy_source, pil::PolicySource::kStored);
  EXPECT_EQ(after_reset.content_id, a_id);
  EXPECT_UPLOAD(upload(write_file("b.blob", b), device.port()), 0, "in slot_b, sequence 2: verified and committed");
}

TEST(Upload, BadInputGetsItsExitCode) {
  pil::EmulatedDevice device(g_board, g_firmware);
  const std::string a = write_file("a.blob", blob(1));
  EXPECT_UPLOAD(upload((g_work / "missing.blob").string(), device.port()), 3, "missing.blob");
  EXPECT_UPLOAD(upload(write_file("empty.blob", {}), device.port()), 3, "the blob file is empty");
  const std::uint32_t staging = running(device).max_blob_size;  // the MPS2 images' holds a gate model too
  EXPECT_UPLOAD(upload(write_file("big.blob", std::vector<std::uint8_t>(staging + 1, 0x5A)), device.port()), 5,
                "is larger than the device's staging buffer (" + std::to_string(staging) + " bytes): nothing was sent");
  EXPECT_UPLOAD(upload(a, "/dev/null"), 9, "serial port /dev/null: not a terminal");
  EXPECT_UPLOAD(upload(a, "/nonexistent/ttyUSB9"), 9, "cannot open serial port /nonexistent/ttyUSB9");
  EXPECT_UPLOAD(upload(a, device.port(), {"--baud", "12345"}), 2, "12345");
  // A serial port with nothing behind it: no answer, a timeout.
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  EXPECT_UPLOAD(upload(a, name, {"--timeout", "0.5"}), 9, "no reply to hello within 500 ms");
  ::close(slave);
  ::close(master);
  EXPECT_EQ(running(device).policy_source, pil::PolicySource::kFallback);  // nothing reached the device
}

TEST(Upload, TheChipFlashImageReportsWhatQemuCannotDo) {
  if (g_flash_firmware.empty()) GTEST_SKIP() << "only the STM32F4 has a flash-driver image";
  pil::EmulatedDevice device(g_board, g_flash_firmware);
  // QEMU emulates no flash controller: the driver's blank check after the erase fails.
  EXPECT_UPLOAD(upload(write_file("a.blob", blob(1)), device.port()), 9,
                "the device could not store the blob in slot_a (erase_failed); nothing was committed");
  EXPECT_EQ(running(device).policy_source, pil::PolicySource::kFallback);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s BOARD FIRMWARE [FLASH_FIRMWARE]\n", argv[0]);
    return 2;
  }
  g_board = argv[1];
  g_firmware = argv[2];
  if (argc > 3) g_flash_firmware = argv[3];
  for (const fs::path& image : {g_firmware, g_flash_firmware}) {
    if (!image.empty() && !fs::is_regular_file(image)) {
      std::fprintf(stderr, "firmware not built: %s (build the cross presets first, docs/pil.md)\n", image.c_str());
      return std::getenv("CI") != nullptr ? 1 : 77;
    }
  }
  g_work = fs::temp_directory_path() / ("safepilco-upload-test-" + std::to_string(::getpid()));
  fs::create_directories(g_work);
  const int status = RUN_ALL_TESTS();
  fs::remove_all(g_work);
  return status;
}
