#include "safepilco/pil/emulated_device.h"

#include "qemu_process.h"
#include "safepilco/pil/pil.h"

namespace safepilco::pil {
namespace {
constexpr auto kPtyWait = std::chrono::milliseconds(10000);
}  // namespace

EmulatedDevice::EmulatedDevice(const std::string& board, const std::filesystem::path& firmware,
                               const std::string& qemu) {
  if (!std::filesystem::is_regular_file(firmware))
    throw PilError("pil: firmware image not found: " + firmware.string());
  qemu_ = std::make_unique<QemuProcess>(qemu, board, firmware, QemuLink::kPty);
  port_ = qemu_->pty_path(kPtyWait);
}

EmulatedDevice::~EmulatedDevice() = default;

void EmulatedDevice::system_reset() {
  if (!qemu_->monitor("system_reset")) throw PilError("pil: QEMU's monitor is gone: " + qemu_->log());
}

std::optional<int> EmulatedDevice::exit_status() { return qemu_->exit_status(); }

std::string EmulatedDevice::log() const { return qemu_->log(); }

}  // namespace safepilco::pil
