#include "qemu_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "fd_read.h"
#include "safepilco/pil/pil.h"

namespace safepilco::pil {
namespace {

std::string errno_text() { return std::strerror(errno); }

int decode_status(int raw) {
  if (WIFEXITED(raw)) return WEXITSTATUS(raw);
  if (WIFSIGNALED(raw)) return 128 + WTERMSIG(raw);
  return -1;
}

// The descriptor number the child sees its end of the link as.
constexpr int kChildLinkFd = 3;

}  // namespace

QemuProcess::QemuProcess(const std::string& qemu, const std::string& machine, const std::filesystem::path& firmware,
                         QemuLink link)
    : link_(link) {
  const std::string socket = "socket,id=link,fd=" + std::to_string(kChildLinkFd);
  argv_ = {qemu, "-M", machine, "-nographic", "-monitor", "none"};
  if (link_ == QemuLink::kSocketPair) {
    argv_.insert(argv_.end(), {"-chardev", socket, "-serial", "chardev:link"});
  } else {
    argv_.insert(argv_.end(),
                 {"-chardev", "pty,id=link", "-serial", "chardev:link", "-chardev",
                  "socket,id=mon,fd=" + std::to_string(kChildLinkFd), "-mon", "chardev=mon,mode=readline"});
  }
  argv_.insert(argv_.end(),
               {"-semihosting-config", "enable=on,target=native", "-icount", "shift=0", "-kernel", firmware.string()});

  int sockets[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sockets) != 0) {
    throw PilError("pil: socketpair failed: " + errno_text());
  }
  std::string log_template = (std::filesystem::temp_directory_path() / "safepilco-pil-XXXXXX").string();
  const int log_fd = ::mkostemp(log_template.data(), O_CLOEXEC);
  if (log_fd < 0) {
    ::close(sockets[0]);
    ::close(sockets[1]);
    throw PilError("pil: cannot create a QEMU log file in " + std::filesystem::temp_directory_path().string() + ": " +
                   errno_text());
  }
  log_path_ = log_template;

  std::vector<char*> args;
  for (std::string& arg : argv_) args.push_back(arg.data());
  args.push_back(nullptr);
  const pid_t parent = ::getpid();

  pid_ = ::fork();
  if (pid_ == 0) {
    // Child: async-signal-safe calls only.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    ::dup2(null_fd, STDIN_FILENO);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    if (sockets[1] == kChildLinkFd) {
      ::fcntl(kChildLinkFd, F_SETFD, 0);
    } else {
      ::dup2(sockets[1], kChildLinkFd);  // dup2 clears FD_CLOEXEC on the copy
    }
    ::execvp(args[0], args.data());
    static const char kExecFailed[] = "pil: exec of qemu-system-arm failed\n";
    (void)!::write(STDERR_FILENO, kExecFailed, sizeof kExecFailed - 1);
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::close(log_fd);
  ::close(sockets[1]);
  if (pid_ < 0) {
    ::close(sockets[0]);
    std::filesystem::remove(log_path_);
    throw PilError("pil: fork failed: " + std::string(std::strerror(fork_errno)));
  }
  link_fd_ = sockets[0];
}

QemuProcess::~QemuProcess() {
  kill_and_reap();
  if (link_fd_ >= 0) ::close(link_fd_);
  std::error_code ignored;
  std::filesystem::remove(log_path_, ignored);
}

void QemuProcess::kill_and_reap() {
  if (pid_ <= 0 || status_) return;
  ::kill(pid_, SIGKILL);
  int raw = 0;
  while (::waitpid(pid_, &raw, 0) < 0 && errno == EINTR) {
  }
  status_ = decode_status(raw);
}

bool QemuProcess::write_all(const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t sent = ::send(link_fd_, data, size, MSG_NOSIGNAL);
    if (sent < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += sent;
    size -= static_cast<std::size_t>(sent);
  }
  return true;
}

std::optional<std::size_t> QemuProcess::read_some(std::uint8_t* out, std::size_t capacity,
                                                  std::chrono::milliseconds timeout) {
  return read_fd(link_fd_, out, capacity, timeout);
}

std::optional<int> QemuProcess::exit_status() {
  if (!status_ && pid_ > 0) {
    int raw = 0;
    if (::waitpid(pid_, &raw, WNOHANG) == pid_) status_ = decode_status(raw);
  }
  return status_;
}

std::optional<int> QemuProcess::wait_exit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!exit_status() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return exit_status();
}

int QemuProcess::wait(std::chrono::milliseconds timeout) {
  wait_exit(timeout);
  kill_and_reap();
  return *status_;
}

std::string QemuProcess::log() const {
  std::ifstream in(log_path_);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string QemuProcess::pty_path(std::chrono::milliseconds timeout) {
  const std::string marker = "char device redirected to ";
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const std::string text = log();
    const std::size_t at = text.find(marker);
    const std::size_t end = at == std::string::npos ? at : text.find(' ', at + marker.size());
    if (end != std::string::npos) return text.substr(at + marker.size(), end - at - marker.size());
    if (exit_status() || std::chrono::steady_clock::now() >= deadline) {
      throw PilError("pil: QEMU did not open a pseudo-terminal for the link (" + command_line() + ")\n" + text);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool QemuProcess::monitor(const std::string& command) {
  const std::string line = command + "\n";
  return write_all(reinterpret_cast<const std::uint8_t*>(line.data()), line.size());
}

std::string QemuProcess::command_line() const {
  std::string line;
  for (const std::string& arg : argv_) line += (line.empty() ? "" : " ") + arg;
  return line;
}

}  // namespace safepilco::pil
