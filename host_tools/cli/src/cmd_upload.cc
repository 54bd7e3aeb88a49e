// safepilco upload --blob B --port DEVICE: sends a blob over a serial line to the firmware's
// update service, which validates it with the device loader, writes it to the flash slot that
// is not running, verifies and commits it, and runs it (docs/flashing.md, "Uploading a policy").
#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "commands.h"
#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/blob_file.h"
#include "safepilco/cli/exit_code.h"
#include "safepilco/pil/pil.h"
#include "safepilco/pil/serial_port.h"
#include "safepilco/pil/upload.h"
#include "safepilco/policy_store.h"

namespace safepilco::cli {
namespace {

std::string describe_source(pil::PolicySource source, std::uint64_t content_id) {
  switch (source) {
    case pil::PolicySource::kFallback: return "the fallback controller (no blob)";
    case pil::PolicySource::kBuiltIn: return fmt::format("the built-in blob {:016x}", content_id);
    case pil::PolicySource::kUploaded: return fmt::format("the blob {:016x} uploaded to RAM", content_id);
    case pil::PolicySource::kStored: return fmt::format("the stored blob {:016x}", content_id);
  }
  return "an unknown policy source";
}

const char* slot_name(std::uint8_t slot) { return to_string(static_cast<StoreSource>(slot)); }

struct Args {
  std::string blob, port;
  int baud = 115200;
  double timeout_s = 10.0;
};

void run_upload(const Args& args) {
  const std::string bytes = read_file_bytes(args.blob, "blob", input_limit::kBlob);
  if (bytes.empty()) throw CliError(ExitCode::kInputFile, args.blob + ": the blob file is empty");
  const std::vector<std::uint8_t> blob(bytes.begin(), bytes.end());
  pil::UploadOptions options;
  options.hello_timeout = std::chrono::milliseconds(static_cast<long long>(args.timeout_s * 1000.0));

  pil::HelloReply hello;
  pil::StoreReply verdict;
  try {
    pil::SerialPort port(args.port, args.baud);
    pil::UploadClient client(port, options);
    hello = client.hello();
    std::printf("device: %s, protocol %u, staging buffer %u bytes; running %s\n", hello.board,
                static_cast<unsigned>(hello.protocol_version), static_cast<unsigned>(hello.max_blob_size),
                describe_source(hello.policy_source, hello.content_id).c_str());
    if (blob.size() > hello.max_blob_size) {
      throw CliError(ExitCode::kInvalidBlob,
                     fmt::format("{}: the blob ({} bytes) is larger than the device's staging buffer ({} bytes): "
                                 "nothing was sent; the device still runs {}",
                                 args.blob, blob.size(), hello.max_blob_size,
                                 describe_source(hello.policy_source, hello.content_id)));
    }
    verdict = client.store(blob);
  } catch (const pil::PilError& error) {
    throw CliError(ExitCode::kPilFailure, std::string("device upload failed: ") + error.what());
  }
  const std::string running = describe_source(verdict.policy_source, verdict.content_id);
  const auto store_error = static_cast<StoreError>(verdict.store_error);
  if (store_error == StoreError::kBlobRefused) {
    LoadResult load;
    load.error = static_cast<BlobError>(verdict.blob_error);
    load.field = static_cast<BlobField>(verdict.blob_field);
    load.index = verdict.index;
    load.offset = verdict.offset;
    throw CliError(ExitCode::kInvalidBlob, fmt::format("{}: the device's loader refused the blob: {}; flash untouched, "
                                                       "the device still runs {}",
                                                       args.blob, describe_load_error(load), running));
  }
  if (store_error == StoreError::kTooLarge) {
    throw CliError(ExitCode::kInvalidBlob, fmt::format("{}: the blob ({} bytes) does not fit the device's policy slot; "
                                                       "the device still runs {}",
                                                       args.blob, blob.size(), running));
  }
  if (store_error != StoreError::kOk) {
    throw CliError(ExitCode::kPilFailure,
                   fmt::format("device upload failed: the device could not store the blob in {} ({}); nothing was "
                               "committed, the device still runs {}",
                               slot_name(verdict.slot), to_string(store_error), running));
  }
  std::printf(
      "stored %s (%zu bytes) in %s, sequence %u: verified and committed; running %s (%u state and %u action "
      "dimensions); "
      "the store's update took %u instructions\n",
      args.blob.c_str(), blob.size(), slot_name(verdict.slot), static_cast<unsigned>(verdict.sequence), running.c_str(),
      static_cast<unsigned>(verdict.state_dim), static_cast<unsigned>(verdict.action_dim),
      static_cast<unsigned>(verdict.instructions));
}

}  // namespace

void add_upload_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "upload", "Store a blob in a device's flash over its serial line (the firmware's update service)");
  auto args = std::make_shared<Args>();
  cmd->add_option("--blob", args->blob, "The blob file (policy.blob)")->required();
  cmd->add_option("--port", args->port, "The device's serial port (e.g. /dev/ttyUSB0, /dev/ttyACM0)")->required();
  cmd->add_option("--baud", args->baud, "Baud rate (default 115200)")->check(CLI::IsMember(pil::serial_baud_rates()));
  cmd->add_option("--timeout", args->timeout_s, "Seconds to wait for the device's first answer (default 10)")
      ->check(CLI::Range(0.1, 3600.0));
  cmd->callback([args] { run_upload(*args); });
}

}  // namespace safepilco::cli
