// The CLI's file input and output. Input is bounded and typed: only regular files, each kind with
// a size cap. Output is crash-safe: the content goes to a temporary beside the target, is flushed
// to disk (fsync), then renamed over the target, and the directory entry is flushed too. A reader
// (or a run interrupted at any instant) sees either the old file or the complete new one.
#ifndef SAFEPILCO_CLI_ATOMIC_FILE_H_
#define SAFEPILCO_CLI_ATOMIC_FILE_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "safepilco/blob_layout.h"
#include "safepilco/envs/input_file.h"

namespace safepilco::cli {

// Throws CliError(kOutput) naming the path and the system error.
void write_file_atomically(const std::string& path, std::string_view content);

// Checks, before anything is written, that write_file_atomically(path) can succeed as far as the
// file system says now: its directory exists and is writable, and `path` is not a directory.
// Throws CliError(kOutput) otherwise.
void check_output_file(const std::string& path);

// Creates the directory (and its parents) if needed and checks that it is writable; throws
// CliError(kOutput) otherwise.
void ensure_writable_directory(const std::string& path);

// The most bytes each kind of input file may hold (README.md, docs/robustness.md).
namespace input_limit {
inline constexpr std::size_t kBlob = blob::kMaxTotalSize;        // the blob format's maximum, 1 MiB
inline constexpr std::size_t kTaskFile = std::size_t{1} << 20;   // task files (TOML)
inline constexpr std::size_t kCsvLog = envs::kMaxCsvLogBytes;    // --from-log CSV plant logs (256 MiB)
inline constexpr std::size_t kRunFile = std::size_t{256} << 20;  // run.json, checkpoint.json, policy.json
}  // namespace input_limit

// The whole file as bytes: envs::read_regular_file (only a regular file, refused without
// blocking otherwise, and at most max_bytes of it), its InputFileError as CliError(kInputFile)
// naming the path, what the file should be and the problem.
std::string read_file_bytes(const std::string& path, const std::string& what, std::size_t max_bytes);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_ATOMIC_FILE_H_
