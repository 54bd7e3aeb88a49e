// A file descriptor owned by one scope: closed on every path out of it, unless released.
#ifndef SAFEPILCO_ENVS_UNIQUE_FD_H_
#define SAFEPILCO_ENVS_UNIQUE_FD_H_

#include <unistd.h>

namespace safepilco::envs {

class UniqueFd {
 public:
  explicit UniqueFd(int fd) noexcept : fd_(fd) {}  // fd < 0: none (a failed open)
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const noexcept { return fd_; }
  // Hands the descriptor to the caller (to close it and check the result, say).
  int release() noexcept {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

 private:
  int fd_;
};

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_UNIQUE_FD_H_
