// safepilco inspect BLOB: decode, validate and show a policy blob.
#include <cstdio>

#include "commands.h"
#include "safepilco/cli/blob_description.h"
#include "safepilco/cli/blob_file.h"

namespace safepilco::cli {

void add_inspect_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("inspect", "Validate a policy blob with the device loader and print it");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("BLOB", *path, "The blob file (policy.blob)")->required();
  cmd->add_flag("--json", *json, "Print the description as JSON");
  cmd->callback([path, json] {
    const BlobFile blob = read_blob_file(*path);
    const nlohmann::json description = describe_blob(blob);
    const std::string text = *json ? description.dump(2) + "\n" : format_blob_description(description);
    std::fwrite(text.data(), 1, text.size(), stdout);
  });
}

}  // namespace safepilco::cli
