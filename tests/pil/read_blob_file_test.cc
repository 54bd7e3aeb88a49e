// pil::read_blob_file reads like every input file (envs/input_file.h): a regular file of at most
// the blob format's 1 MiB; a device, a FIFO (without blocking on it) or a larger file is refused
// with a PilError naming the file and the problem.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "safepilco/blob_layout.h"
#include "safepilco/pil/pil.h"

namespace safepilco::pil {
namespace {

namespace fs = std::filesystem;

std::string error_reading(const fs::path& path) {
  try {
    read_blob_file(path);
  } catch (const PilError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReadBlobFile, IsBoundedAndReadsOnlyRegularFiles) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("pil-read-blob-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string zero = (dir / "zero.blob").string(), fifo = (dir / "fifo.blob").string(),
                    huge = (dir / "huge.blob").string(), full = (dir / "full.blob").string(),
                    empty = (dir / "empty.blob").string();
  fs::create_symlink("/dev/zero", zero);
  EXPECT_EQ(error_reading(zero), "pil: " + zero + ": cannot read blob: is a device, not a regular file");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  EXPECT_EQ(error_reading(fifo), "pil: " + fifo + ": cannot read blob: is a FIFO, not a regular file");
  std::ofstream(huge, std::ios::binary).put('x');
  fs::resize_file(huge, std::uintmax_t{8} << 30);  // sparse, 8 GiB
  EXPECT_EQ(error_reading(huge),
            "pil: " + huge + ": cannot read blob: larger than 1048576 bytes, the most a blob may hold");
  EXPECT_EQ(error_reading(dir / "missing.blob"),
            "pil: " + (dir / "missing.blob").string() + ": cannot read blob: No such file or directory");
  std::ofstream(empty, std::ios::binary).flush();
  EXPECT_EQ(error_reading(empty), "pil: blob file " + empty + " is empty");
  // Exactly the cap is read whole (the loader, not the reader, judges the content).
  std::ofstream(full, std::ios::binary) << std::string(blob::kMaxTotalSize, '\x5a');
  const std::vector<std::uint8_t> bytes = read_blob_file(full);
  EXPECT_EQ(bytes.size(), blob::kMaxTotalSize);
  EXPECT_EQ(bytes.back(), 0x5a);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace safepilco::pil
