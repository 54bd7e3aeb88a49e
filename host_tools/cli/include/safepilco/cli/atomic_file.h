// Crash-safe file output: the content goes to a temporary beside the target, is flushed to disk
// (fsync), then renamed over the target, and the directory entry is flushed too. A reader (or a
// run interrupted at any instant) sees either the old file or the complete new one, never a part.
#ifndef SAFEPILCO_CLI_ATOMIC_FILE_H_
#define SAFEPILCO_CLI_ATOMIC_FILE_H_

#include <string>
#include <string_view>

namespace safepilco::cli {

// Throws CliError(kOutput) naming the path and the system error.
void write_file_atomically(const std::string& path, std::string_view content);

// Creates the directory (and its parents) if needed and checks that it is writable; throws
// CliError(kOutput) otherwise.
void ensure_writable_directory(const std::string& path);

// The whole file as bytes; throws CliError(kInputFile) naming the path when it cannot be read.
std::string read_file_bytes(const std::string& path, const std::string& what);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_ATOMIC_FILE_H_
