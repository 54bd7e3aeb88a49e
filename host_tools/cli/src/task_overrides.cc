#include "safepilco/cli/task_overrides.h"

#include <cctype>
#include <sstream>
#include <toml++/toml.h>

#include "safepilco/cli/exit_code.h"

namespace safepilco::cli {
namespace {

[[noreturn]] void usage(const std::string& override, const std::string& what) {
  throw CliError(ExitCode::kUsage, "--set " + override + ": " + what);
}

bool bare_word(std::string_view text) {
  if (text.empty()) return false;
  for (const char c : text)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return !std::isdigit(static_cast<unsigned char>(text.front())) && text.front() != '-' && text.front() != '.';
}

// VALUE as a TOML value (a one-key document); a bare word (linear, safe-pilco) is a string.
toml::table parse_value(const std::string& override, const std::string& value) {
  try {
    return toml::parse("value = " + value, "--set " + override);
  } catch (const toml::parse_error&) {
    if (!bare_word(value)) usage(override, "'" + value + "' is not a TOML value (quote strings: '\"text\"')");
    toml::table doc;
    doc.insert("value", value);
    return doc;
  }
}

std::vector<std::string> split_key(const std::string& override, const std::string& key) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(key);
  while (std::getline(in, part, '.')) {
    if (part.empty()) usage(override, "empty key part in '" + key + "'");
    parts.push_back(part);
  }
  if (key.empty() || key.back() == '.') usage(override, "expected KEY=VALUE with a dotted KEY such as rollouts.N");
  return parts;
}

void apply(toml::table& root, const std::string& override) {
  const std::size_t eq = override.find('=');
  if (eq == std::string::npos || eq == 0) usage(override, "expected KEY=VALUE, e.g. rollouts.N=2");
  const std::vector<std::string> parts = split_key(override, override.substr(0, eq));
  toml::table* table = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* next = table->get(parts[i]);
    if (next == nullptr) next = &table->insert(parts[i], toml::table{}).first->second;
    table = next->as_table();
    if (table == nullptr) usage(override, "'" + parts[i] + "' is not a table in the task file");
  }
  toml::node* existing = table->get(parts.back());
  if (existing != nullptr && existing->is_table())
    usage(override, "'" + parts.back() + "' is a table; set one of its keys");
  const toml::table value = parse_value(override, override.substr(eq + 1));
  value.get("value")->visit([&](const auto& node) { table->insert_or_assign(parts.back(), node); });
}

}  // namespace

std::string overridden_source(const std::string& source, const std::vector<std::string>& overrides) {
  std::string text = source;
  if (!overrides.empty()) text += " with";
  for (const std::string& o : overrides) text += " --set " + o;
  return text;
}

TaskFile override_task(const TaskFile& task, const std::vector<std::string>& overrides) {
  if (overrides.empty()) return task;
  return parse_task_file(apply_overrides(task.text, task.source, overrides), overridden_source(task.source, overrides));
}

std::string apply_overrides(std::string_view text, const std::string& source,
                            const std::vector<std::string>& overrides) {
  if (overrides.empty()) return std::string(text);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& error) {
    std::ostringstream out;
    out << source << ":" << error.source().begin.line << ": malformed TOML: " << error.description();
    throw CliError(ExitCode::kInvalidTask, out.str());
  }
  for (const std::string& o : overrides) apply(root, o);
  std::ostringstream out;
  out << "# " << overridden_source(source, overrides) << "\n" << toml::toml_formatter(root) << "\n";
  return out.str();
}

}  // namespace safepilco::cli
