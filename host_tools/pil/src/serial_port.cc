#include "safepilco/pil/serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fd_read.h"
#include "safepilco/pil/pil.h"

namespace safepilco::pil {
namespace {

struct Baud {
  int rate;
  speed_t speed;
};
constexpr Baud kBauds[] = {{9600, B9600},     {19200, B19200},   {38400, B38400},   {57600, B57600},
                           {115200, B115200}, {230400, B230400}, {460800, B460800}, {921600, B921600}};

// A write that cannot go on within this time means the line is stuck (flow control, a dead
// adapter): the write fails instead of blocking forever.
constexpr int kWriteStallMs = 2000;

}  // namespace

const std::vector<int>& serial_baud_rates() {
  static const std::vector<int> rates = [] {
    std::vector<int> list;
    for (const Baud& b : kBauds) list.push_back(b.rate);
    return list;
  }();
  return rates;
}

SerialPort::SerialPort(const std::string& path, int baud) : path_(path) {
  const Baud* chosen = nullptr;
  for (const Baud& b : kBauds)
    if (b.rate == baud) chosen = &b;
  if (chosen == nullptr) throw PilError("serial port " + path + ": unsupported baud rate " + std::to_string(baud));
  fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw PilError("cannot open serial port " + path + ": " + std::strerror(errno));
  const auto fail = [&](const std::string& problem) {
    ::close(fd_);
    fd_ = -1;
    throw PilError("serial port " + path + ": " + problem);
  };
  if (!::isatty(fd_)) fail("not a terminal (give the device's serial port, e.g. /dev/ttyUSB0 or /dev/ttyACM0)");
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail(std::string("cannot read its settings: ") + std::strerror(errno));
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, chosen->speed) != 0 || ::cfsetospeed(&tio, chosen->speed) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &tio) != 0) {
    fail(std::string("cannot set raw mode at ") + std::to_string(baud) + " baud: " + std::strerror(errno));
  }
  ::tcflush(fd_, TCIOFLUSH);  // replies to an earlier, abandoned session
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialPort::write_all(const std::uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t sent = ::write(fd_, data, size);
    if (sent < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN) return false;
      pollfd fd{fd_, POLLOUT, 0};
      if (::poll(&fd, 1, kWriteStallMs) <= 0 || (fd.revents & (POLLERR | POLLHUP)) != 0) return false;
      continue;
    }
    data += sent;
    size -= static_cast<std::size_t>(sent);
  }
  return true;
}

std::optional<std::size_t> SerialPort::read_some(std::uint8_t* out, std::size_t capacity,
                                                 std::chrono::milliseconds timeout) {
  return read_fd(fd_, out, capacity, timeout);  // EIO: the adapter went away
}

}  // namespace safepilco::pil
