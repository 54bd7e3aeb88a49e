// One ByteLink::read_some for every descriptor the links read (QEMU's socket pair, a serial port).
#ifndef SAFEPILCO_PIL_FD_READ_H_
#define SAFEPILCO_PIL_FD_READ_H_

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace safepilco::pil {

// Waits up to `timeout` for `fd` to be readable and reads what is there: the byte count, 0 on
// timeout (or an interrupted wait), std::nullopt when the other end closed or the read failed.
std::optional<std::size_t> read_fd(int fd, std::uint8_t* out, std::size_t capacity, std::chrono::milliseconds timeout);

}  // namespace safepilco::pil

#endif  // SAFEPILCO_PIL_FD_READ_H_
