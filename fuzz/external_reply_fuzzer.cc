// libFuzzer target: the external environment's reply parser, one line as the child would send
// it, read as a spec, a reset and a step reply. A bad reply must end in std::runtime_error
// (ExternalEnvError, exit 12 for the user); anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "safepilco/envs/external_env.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace protocol = safepilco::envs::external_protocol;
  const std::string line(reinterpret_cast<const char*>(data), size);
  nlohmann::json reply;
  try {
    reply = protocol::parse_line(line, "step");
  } catch (const std::runtime_error&) {
    return 0;
  }
  for (const auto& parse : {+[](const nlohmann::json& r) { (void)protocol::parse_spec(r); },
                            +[](const nlohmann::json& r) { (void)protocol::parse_reset(r, 2); },
                            +[](const nlohmann::json& r) { (void)protocol::parse_step(r, 2); }}) {
    try {
      parse(reply);
    } catch (const std::runtime_error&) {
    }
  }
  return 0;
}
