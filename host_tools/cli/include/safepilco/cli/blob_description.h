// What `safepilco inspect` shows: a validated blob decoded into JSON (every field, arrays with
// their stored float32 values, the safe set in the constraint language), and a readable text form
// of the same description.
#ifndef SAFEPILCO_CLI_BLOB_DESCRIPTION_H_
#define SAFEPILCO_CLI_BLOB_DESCRIPTION_H_

#include <nlohmann/json.hpp>
#include <string>

#include "safepilco/cli/blob_file.h"
#include "safepilco/safe_set.h"

namespace safepilco::cli {

nlohmann::json describe_blob(const BlobFile& blob);
std::string format_blob_description(const nlohmann::json& description);

// "x[0] outside [-1, 1] or x[2] outside [-1, 1]" per clause, clauses joined by " and ".
std::string format_safe_set(const SafeSet& set);
nlohmann::json safe_set_json(const SafeSet& set);

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_BLOB_DESCRIPTION_H_
