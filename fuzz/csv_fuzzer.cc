// libFuzzer target: the CSV reader of `train --from-log`. A bad log must end in envs::DataError
// (exit 3 for the user); any other exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "safepilco/envs/csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    (void)safepilco::envs::parse_transitions_csv(in, "fuzz.csv");
  } catch (const safepilco::envs::DataError&) {
  }
  return 0;
}
