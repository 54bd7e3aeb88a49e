#include "safepilco/envs/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include "safepilco/envs/unique_fd.h"

namespace safepilco::envs {

InputFileError::InputFileError(const std::string& path, const std::string& kind, const std::string& problem)
    : std::runtime_error(path + ": cannot read " + kind + ": " + problem), path_(path), problem_(problem) {}

std::string read_regular_file(const std::string& path, const std::string& kind, std::size_t max_bytes) {
  const auto refuse = [&](const std::string& problem) { throw InputFileError(path, kind, problem); };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; the type check below refuses it.
  const UniqueFd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) refuse(std::strerror(errno));
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) refuse(std::strerror(errno));
  if (S_ISDIR(info.st_mode)) refuse("is a directory");
  if (S_ISFIFO(info.st_mode)) refuse("is a FIFO, not a regular file");
  if (S_ISCHR(info.st_mode) || S_ISBLK(info.st_mode)) refuse("is a device, not a regular file");
  if (!S_ISREG(info.st_mode)) refuse("not a regular file");
  const auto too_large = [&] {
    refuse("larger than " + std::to_string(max_bytes) + " bytes, the most a " + kind + " may hold");
  };
  if (static_cast<std::uintmax_t>(info.st_size) > max_bytes) too_large();
  // The size may change while reading: read at most max_bytes + 1 bytes, whatever fstat said.
  std::string bytes(static_cast<std::size_t>(info.st_size) + 1, '\0');
  std::size_t used = 0;
  for (;;) {
    if (used == bytes.size()) {
      if (bytes.size() > max_bytes) too_large();
      bytes.resize(std::min(max_bytes + 1, 2 * bytes.size()));
    }
    const ssize_t got = ::read(fd.get(), &bytes[used], bytes.size() - used);
    if (got < 0) {
      if (errno == EINTR) continue;
      refuse(std::string("read error: ") + std::strerror(errno));
    }
    if (got == 0) break;
    used += static_cast<std::size_t>(got);
  }
  bytes.resize(used);
  return bytes;
}

}  // namespace safepilco::envs
