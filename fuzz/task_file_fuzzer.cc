// libFuzzer target: the task-file parser (TOML to learn::TaskConfig). A bad file must end in
// CliError (exit 4 for the user); any other exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "safepilco/cli/exit_code.h"
#include "safepilco/cli/task_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)safepilco::cli::parse_task_file(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const safepilco::cli::CliError&) {
  }
  return 0;
}
