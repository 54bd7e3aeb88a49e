// qemu-system-arm running one firmware image, its UART0 connected to a socket pair (the ByteLink)
// or to a pseudo-terminal (then the socket pair carries QEMU's monitor), its stdout and stderr
// (the semihosting console, QEMU's own messages) captured in a temporary log file. The destructor
// kills and reaps it; the child also dies with the parent (PR_SET_PDEATHSIG).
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

#include "safepilco/pil/link.h"

namespace safepilco::pil {

enum class QemuLink : std::uint8_t {
  kSocketPair,  // the link is write_all / read_some
  kPty,         // the link is pty_path(); the socket pair is QEMU's monitor (monitor())
};

class QemuProcess final : public ByteLink {
 public:
  // Throws PilError when the process cannot be created.
  QemuProcess(const std::string& qemu, const std::string& machine, const std::filesystem::path& firmware,
              QemuLink link = QemuLink::kSocketPair);
  ~QemuProcess();
  QemuProcess(const QemuProcess&) = delete;
  QemuProcess& operator=(const QemuProcess&) = delete;

  // Writes every byte to the link; false when the link is closed (QEMU gone).
  bool write_all(const std::uint8_t* data, std::size_t size) override;
  // Waits up to `timeout` for link bytes; returns how many were read, 0 on timeout, and
  // std::nullopt when the link closed.
  std::optional<std::size_t> read_some(std::uint8_t* out, std::size_t capacity,
                                       std::chrono::milliseconds timeout) override;
  // Exit status once QEMU has ended (128 + signal for a signal), without waiting.
  std::optional<int> exit_status();
  // Waits up to `timeout` for QEMU to end by itself; its exit status, or nullopt if it still runs.
  std::optional<int> wait_exit(std::chrono::milliseconds timeout);
  // Waits up to `timeout` for QEMU to end, then kills it; returns its exit status.
  int wait(std::chrono::milliseconds timeout);
  std::string log() const;
  std::string command_line() const;
  // kPty: the pseudo-terminal QEMU opened for the link (from its "char device redirected to"
  // message), waiting up to `timeout` for it; throws PilError when it does not appear.
  std::string pty_path(std::chrono::milliseconds timeout);
  // kPty: sends one monitor command line (e.g. "system_reset"); false when the monitor is gone.
  bool monitor(const std::string& command);

 private:
  void kill_and_reap();

  std::vector<std::string> argv_;
  QemuLink link_;
  pid_t pid_ = -1;
  int link_fd_ = -1;
  std::filesystem::path log_path_;
  std::optional<int> status_;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_QEMU_PROCESS_H_
