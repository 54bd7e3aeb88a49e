#include "safepilco/cli/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "safepilco/cli/exit_code.h"
#include "safepilco/envs/input_file.h"
#include "safepilco/envs/unique_fd.h"

namespace safepilco::cli {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw CliError(ExitCode::kOutput, path + ": " + what + ": " + std::strerror(error));
}

void write_all(int fd, std::string_view content, const std::string& path) {
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail(path, "write failed", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

void sync_directory(const std::filesystem::path& directory) {
  const int fd = ::open(directory.empty() ? "." : directory.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // the rename is done; a directory that cannot be opened is not an error
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_file_atomically(const std::string& path, std::string_view content) {
  const std::filesystem::path target(path);
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  envs::UniqueFd fd(::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (fd.get() < 0) fail(path, "cannot create", errno);
  try {
    write_all(fd.get(), content, path);
    if (::fsync(fd.get()) != 0) fail(path, "fsync failed", errno);
    if (::close(fd.release()) != 0) fail(path, "close failed", errno);
    if (::rename(temp.c_str(), path.c_str()) != 0) fail(path, "rename failed", errno);
  } catch (...) {
    ::unlink(temp.c_str());
    throw;
  }
  sync_directory(target.parent_path());
}

void check_output_file(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string directory = parent.empty() ? "." : parent.string();
  std::error_code error;
  if (!std::filesystem::is_directory(directory, error))
    throw CliError(ExitCode::kOutput, path + ": no directory " + directory);
  if (::access(directory.c_str(), W_OK | X_OK) != 0) fail(path, "directory not writable", errno);
  if (std::filesystem::is_directory(path, error)) throw CliError(ExitCode::kOutput, path + ": is a directory");
}

void ensure_writable_directory(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw CliError(ExitCode::kOutput, path + ": cannot create directory: " + error.message());
  if (!std::filesystem::is_directory(path)) throw CliError(ExitCode::kOutput, path + ": not a directory");
  if (::access(path.c_str(), W_OK | X_OK) != 0) fail(path, "directory not writable", errno);
}

std::string read_file_bytes(const std::string& path, const std::string& what, std::size_t max_bytes) {
  try {
    return envs::read_regular_file(path, what, max_bytes);
  } catch (const envs::InputFileError& error) {
    throw CliError(ExitCode::kInputFile, error.what());
  }
}

}  // namespace safepilco::cli
