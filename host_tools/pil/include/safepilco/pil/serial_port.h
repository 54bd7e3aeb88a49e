// A serial port (a USB-serial adapter's /dev/ttyUSB0 or /dev/ttyACM0, or a pseudo-terminal such
// as QEMU's -chardev pty) as a ByteLink: raw 8N1, no flow control, the given baud rate.
#ifndef SAFEPILCO_PIL_SERIAL_PORT_H_
#define SAFEPILCO_PIL_SERIAL_PORT_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "safepilco/pil/link.h"

namespace safepilco::pil {

// The baud rates SerialPort accepts.
const std::vector<int>& serial_baud_rates();

class SerialPort final : public ByteLink {
 public:
  // Opens and configures the port and discards whatever it held; throws PilError naming the
  // port and the problem (missing, not a terminal, cannot be configured, baud rate not in
  // serial_baud_rates()).
  SerialPort(const std::string& path, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  bool write_all(const std::uint8_t* data, std::size_t size) override;
  std::optional<std::size_t> read_some(std::uint8_t* out, std::size_t capacity,
                                       std::chrono::milliseconds timeout) override;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_SERIAL_PORT_H_
