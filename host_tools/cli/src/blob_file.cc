#include "safepilco/cli/blob_file.h"

#include "safepilco/cli/atomic_file.h"
#include "safepilco/cli/builtin_tasks.h"
#include "safepilco/cli/exit_code.h"

namespace safepilco::cli {

std::string describe_load_error(const LoadResult& result) {
  std::string text = to_string(result.error);
  if (result.field != BlobField::kNone) {
    text += std::string(" in ") + to_string(result.field);
    if (result.index != 0) text += "[" + std::to_string(result.index) + "]";
  }
  return text + " at byte " + std::to_string(result.offset);
}

TaskFile load_task_for_blob(const BlobFile& blob, const std::string& task) {
  if (!task.empty()) return load_task(task);
  const std::string named = blob.blob->metadata.task_name;
  if (!builtin_task(named)) {
    throw CliError(ExitCode::kUsage, blob.path + ": the blob's task '" + named +
                                         "' is not a built-in task; give its task file with --task");
  }
  return load_task(named);
}

BlobFile read_blob_file(const std::string& path) {
  const std::string bytes = read_file_bytes(path, "blob", input_limit::kBlob);
  BlobFile file;
  file.path = path;
  file.bytes.assign(bytes.begin(), bytes.end());
  file.blob = std::make_unique<LoadedBlob>();
  file.model = std::make_unique<GateModel>();
  const LoadResult result = load_blob(file.bytes.data(), file.bytes.size(), file.blob.get(), file.model.get());
  if (!result.ok()) {
    throw CliError(ExitCode::kInvalidBlob, path + ": not a valid policy blob: " + describe_load_error(result));
  }
  return file;
}

}  // namespace safepilco::cli
