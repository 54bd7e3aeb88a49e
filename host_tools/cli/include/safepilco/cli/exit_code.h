// The CLI's exit codes. They are part of the command-line interface: scripts and CI jobs branch
// on them, so a value never changes meaning (README.md, "Command line", lists them).
#ifndef SAFEPILCO_CLI_EXIT_CODE_H_
#define SAFEPILCO_CLI_EXIT_CODE_H_

#include <stdexcept>
#include <string>

namespace safepilco::cli {

enum class ExitCode : int {
  kOk = 0,
  kInternal = 1,   // a bug or an unexpected failure
  kUsage = 2,      // bad command line (unknown flag, missing argument)
  kInputFile = 3,  // a file to read is missing or unreadable
  kInvalidTask =
      4,  // task file: malformed TOML, unknown key, wrong type, out of range; infeasible (initial risk >= epsilon)
  kInvalidBlob = 5,       // the blob failed decoding or validation (upload: the device's loader refused it)
  kMismatch = 6,          // inputs disagree (task vs blob dimensions, task vs logged data)
  kOutput = 7,            // an output file or directory cannot be written
  kRiskAboveEpsilon = 8,  // export refused: predicted risk above the task's epsilon
  kPilFailure = 9,        // processor-in-the-loop or upload: QEMU, the firmware, the device or its serial link failed
  kPilDisagrees = 10,  // processor-in-the-loop ran, but device and host disagree (returns, lengths, gate interventions)
  kTrainingFailed = 11,  // the learning loop failed (e.g. a non-finite model); sweep: a cell failed
  kEnvironment = 12,     // the external environment's child failed (exit, hang, bad reply)
  kToolMissing = 13,     // a program the command runs is missing (sweep: GNU parallel, flock)
  kInterrupted = 130,    // SIGINT or SIGTERM; the run directory is resumable with --resume
};

// Thrown anywhere in a command; main() prints the message and exits with the code.
class CliError : public std::runtime_error {
 public:
  CliError(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_EXIT_CODE_H_
