// A PIL firmware under qemu-system-arm with its serial link on a pseudo-terminal (/dev/pts/N),
// the way a board's USB-serial adapter appears (/dev/ttyUSB0), instead of PilSession's socket
// pair, and QEMU's monitor for a system reset. `safepilco upload --port` talks to it as to a
// board; tests/pil uses it to check the update service end to end (docs/flashing.md).
#ifndef SAFEPILCO_PIL_EMULATED_DEVICE_H_
#define SAFEPILCO_PIL_EMULATED_DEVICE_H_

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace safepilco::pil {

class QemuProcess;

class EmulatedDevice {
 public:
  // Starts QEMU; throws PilError when the firmware is missing or QEMU opens no pseudo-terminal.
  EmulatedDevice(const std::string& board, const std::filesystem::path& firmware,
                 const std::string& qemu = "qemu-system-arm");
  ~EmulatedDevice();  // kills and reaps QEMU
  EmulatedDevice(const EmulatedDevice&) = delete;
  EmulatedDevice& operator=(const EmulatedDevice&) = delete;

  // The link's pseudo-terminal, e.g. /dev/pts/3.
  const std::string& port() const { return port_; }
  // QEMU's system_reset: the core restarts from the reset vector and the image is loaded again;
  // RAM outside the image keeps its contents (the PIL firmware's simulated flash). Throws
  // PilError when the monitor is gone.
  void system_reset();
  // QEMU's exit status once it has ended.
  std::optional<int> exit_status();
  // The semihosting console and QEMU's own messages so far.
  std::string log() const;

 private:
  std::unique_ptr<QemuProcess> qemu_;
  std::string port_;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_EMULATED_DEVICE_H_
