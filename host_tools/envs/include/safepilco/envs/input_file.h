// Bounded, typed reading of an input file, shared by every host tool that reads a file a user
// names (the CLI, the CSV reader, the PIL driver; docs/robustness.md): only a regular file is
// read (a FIFO or a device is refused without blocking on it), and at most a cap of bytes, so a
// symlink to /dev/zero, a FIFO or a huge file can neither hang the reader nor exhaust memory.
// It lives in envs, the lowest host_tools module, so that envs, learn, pil and cli can all use it.
#ifndef SAFEPILCO_ENVS_INPUT_FILE_H_
#define SAFEPILCO_ENVS_INPUT_FILE_H_

#include <cstddef>
#include <stdexcept>
#include <string>

namespace safepilco::envs {

// The most bytes a CSV transition log may hold (read_transitions_csv, `train --from-log`).
inline constexpr std::size_t kMaxCsvLogBytes = std::size_t{256} << 20;

// what(): "<path>: cannot read <kind>: <problem>"; problem() is the part after the kind, e.g.
// "is a FIFO, not a regular file" or "larger than 1048576 bytes, the most a blob may hold".
class InputFileError : public std::runtime_error {
 public:
  InputFileError(const std::string& path, const std::string& kind, const std::string& problem);
  const std::string& path() const { return path_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string path_;
  std::string problem_;
};

// The whole file as bytes. `kind` names what the file should be ("blob", "task file", "CSV log")
// in the messages. Opens with O_NONBLOCK, checks with fstat that it is a regular file no larger
// than max_bytes, and reads at most max_bytes + 1 bytes whatever fstat said (the file may grow
// while it is read). Throws InputFileError for a missing or unreadable file, a directory, a FIFO,
// a device, a socket, or a file above the cap.
std::string read_regular_file(const std::string& path, const std::string& kind, std::size_t max_bytes);

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_INPUT_FILE_H_
