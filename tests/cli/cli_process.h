// Runs the safepilco binary as a child process for the end-to-end tests: exit code, stdout and
// stderr, or a running child that a test can signal.
#ifndef SAFEPILCO_TESTS_CLI_CLI_PROCESS_H_
#define SAFEPILCO_TESTS_CLI_CLI_PROCESS_H_

#include <sys/types.h>

#include <string>
#include <vector>

namespace safepilco::cli::testing {

struct CliResult {
  int exit_code = -1;  // -1: killed by a signal
  std::string out;
  std::string err;
};

class CliProcess {
 public:
  // Starts SAFEPILCO_CLI_BINARY with `args` in `work_dir`; output goes to files in work_dir.
  CliProcess(const std::vector<std::string>& args, const std::string& work_dir);
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;
  ~CliProcess();

  void signal(int signal_number) const;
  CliResult wait();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  std::string out_path_, err_path_;
};

// Runs to completion.
CliResult run_cli(const std::vector<std::string>& args, const std::string& work_dir);

}  // namespace safepilco::cli::testing

#endif  // SAFEPILCO_TESTS_CLI_CLI_PROCESS_H_
