// `safepilco export --c-array`: the blob as a C header/source pair for firmware builds, e.g.
//   extern const unsigned char safepilco_blob[];   (4-byte aligned)
//   extern const unsigned int safepilco_blob_size;
// The firmware passes both to Controller::load(); the loader validates the bytes as from flash.
#ifndef SAFEPILCO_CLI_C_ARRAY_H_
#define SAFEPILCO_CLI_C_ARRAY_H_

#include <cstdint>
#include <string>
#include <vector>

namespace safepilco::cli {

struct CArraySource {
  std::string header;  // <stem>.h
  std::string source;  // <stem>.c, includes the header by its file name
};

// Throws CliError(kUsage) unless `symbol` is an identifier and not a keyword of C (C23) or C++
// (the header is included from both).
void check_c_symbol(const std::string& symbol);

// `symbol` must pass check_c_symbol; `header_name` is the header's file
// name as the source includes it; `comment` (e.g. task and risk) goes into both files.
CArraySource render_c_array(const std::vector<std::uint8_t>& bytes, const std::string& symbol,
                            const std::string& header_name, const std::string& comment);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_C_ARRAY_H_
