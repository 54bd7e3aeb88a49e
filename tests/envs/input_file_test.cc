// read_regular_file: the bounded, regular-file-only reader every host tool uses for a file a user
// names; and read_transitions_csv through it. A device, a FIFO (opened without blocking: a
// blocking open would hang this test until CTest's timeout) and a file above the cap are refused
// with the path and the problem; a regular file within the cap is read exactly.
#include "safepilco/envs/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "safepilco/envs/csv.h"

namespace safepilco::envs {
namespace {

namespace fs = std::filesystem;

class InputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("envs-input-file-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }

  fs::path dir_;
};

// The problem part of the InputFileError the reader throws, or "no error".
std::string problem_reading(const std::string& path, std::size_t cap) {
  try {
    read_regular_file(path, "test file", cap);
  } catch (const InputFileError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot read test file: " + e.problem());
    EXPECT_EQ(e.path(), path);
    return e.problem();
  }
  return "no error";
}

TEST_F(InputFile, ReadsARegularFileExactlyUpToItsCap) {
  const std::string text = std::string("a\0b\nc", 5) + std::string(1000, 'x');
  write("exact", text);
  EXPECT_EQ(read_regular_file(path("exact"), "test file", text.size()), text);
  write("empty", "");
  EXPECT_EQ(read_regular_file(path("empty"), "test file", 0), "");
  EXPECT_EQ(problem_reading(path("exact"), text.size() - 1),
            "larger than " + std::to_string(text.size() - 1) + " bytes, the most a test file may hold");
}

TEST_F(InputFile, RefusesWhatIsNotARegularFileWithoutBlocking) {
  EXPECT_EQ(problem_reading(path("missing"), 100), "No such file or directory");
  EXPECT_EQ(problem_reading(dir_.string(), 100), "is a directory");
  EXPECT_EQ(problem_reading("/dev/zero", 100), "is a device, not a regular file");
  fs::create_symlink("/dev/zero", path("zero-link"));
  EXPECT_EQ(problem_reading(path("zero-link"), 100), "is a device, not a regular file");
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0644), 0);
  EXPECT_EQ(problem_reading(path("fifo"), 100), "is a FIFO, not a regular file");
}

TEST_F(InputFile, RefusesAnOversizedFileBeforeReadingIt) {
  write("huge", "");
  fs::resize_file(path("huge"), std::uintmax_t{8} << 30);  // sparse: 8 GiB that a naive reader would allocate
  EXPECT_EQ(problem_reading(path("huge"), 1 << 20), "larger than 1048576 bytes, the most a test file may hold");
}

// The CSV reader reads through it: every refusal is a DataError naming the file.
TEST_F(InputFile, TransitionCsvReaderIsBounded) {
  const auto csv_error = [](const std::string& file) -> std::string {
    try {
      read_transitions_csv(file);
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), file);
      return e.what();
    }
    return "no error";
  };
  fs::create_symlink("/dev/zero", path("zero.csv"));
  EXPECT_EQ(csv_error(path("zero.csv")), path("zero.csv") + ": cannot read CSV log: is a device, not a regular file");
  ASSERT_EQ(::mkfifo(path("fifo.csv").c_str(), 0644), 0);
  EXPECT_EQ(csv_error(path("fifo.csv")), path("fifo.csv") + ": cannot read CSV log: is a FIFO, not a regular file");
  write("huge.csv", "");
  fs::resize_file(path("huge.csv"), kMaxCsvLogBytes + 1);
  EXPECT_EQ(csv_error(path("huge.csv")), path("huge.csv") +
                                             ": cannot read CSV log: larger than 268435456 bytes, the "
                                             "most a CSV log may hold");
  write("ok.csv", "episode,x0,u0,xn0\n0,1,2,3\n");
  EXPECT_EQ(read_transitions_csv(path("ok.csv")).size(), 1);
}

}  // namespace
}  // namespace safepilco::envs
