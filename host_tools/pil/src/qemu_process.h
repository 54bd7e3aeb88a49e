// qemu-system-arm running one firmware image, its UART0 connected to a socket pair, its stdout
// and stderr (the semihosting console, QEMU's own messages) captured in a temporary log file.
// The destructor kills and reaps it; the child also dies with the parent (PR_SET_PDEATHSIG).
#ifndef SAFEPILCO_PIL_QEMU_PROCESS_H_
#define SAFEPILCO_PIL_QEMU_PROCESS_H_

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace safepilco::pil {

class QemuProcess {
 public:
  // Throws PilError when the process cannot be created.
  QemuProcess(const std::string& qemu, const std::string& machine, const std::filesystem::path& firmware);
  ~QemuProcess();
  QemuProcess(const QemuProcess&) = delete;
  QemuProcess& operator=(const QemuProcess&) = delete;

  // Writes every byte to the link; false when the link is closed (QEMU gone).
  bool write_all(const std::uint8_t* data, std::size_t size);
  // Waits up to `timeout` for link bytes; returns how many were read, 0 on timeout, and
  // std::nullopt when the link closed.
  std::optional<std::size_t> read_some(std::uint8_t* out, std::size_t capacity,
                                       std::chrono::milliseconds timeout);
  // Exit status once QEMU has ended (128 + signal for a signal), without waiting.
  std::optional<int> exit_status();
  // Waits up to `timeout` for QEMU to end, then kills it; returns its exit status.
  int wait(std::chrono::milliseconds timeout);
  std::string log() const;
  std::string command_line() const;

 private:
  void kill_and_reap();

  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  int link_fd_ = -1;
  std::filesystem::path log_path_;
  std::optional<int> status_;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_QEMU_PROCESS_H_
