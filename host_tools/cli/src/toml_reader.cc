#include "toml_reader.h"

#include <cmath>
#include <sstream>

#include "safepilco/cli/exit_code.h"

namespace safepilco::cli {
namespace {

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date or time";
  }
}

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::optional<double> as_number(const toml::node& node) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = node.as_floating_point()) return f->get();
  return std::nullopt;
}

}  // namespace

TomlReader::TomlReader(const toml::table& table, std::string source, std::string prefix)
    : table_(&table), source_(std::move(source)), prefix_(std::move(prefix)) {}

void TomlReader::fail_at(const toml::node& node, const std::string& key, const std::string& what) const {
  std::ostringstream out;
  out << source_ << ":" << node.source().begin.line << ": " << path(key) << ": " << what;
  throw CliError(ExitCode::kInvalidTask, out.str());
}

void TomlReader::fail(const std::string& key, const std::string& what) const {
  const toml::node* n = find(key);
  fail_at(n != nullptr ? *n : static_cast<const toml::node&>(*table_), key, what);
}

const toml::node* TomlReader::find(const std::string& key) const { return table_->get(key); }

const toml::node& TomlReader::node(const std::string& key) const {
  read_.insert(key);
  const toml::node* n = find(key);
  if (n == nullptr) fail_at(*table_, key, "missing required key");
  return *n;
}

bool TomlReader::has(const std::string& key) const { return find(key) != nullptr; }

std::string TomlReader::string(const std::string& key) const {
  const toml::node& n = node(key);
  const auto* s = n.as_string();
  if (s == nullptr) fail_at(n, key, "expected a string, got " + type_name(n));
  return s->get();
}

std::optional<std::string> TomlReader::optional_string(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return string(key);
}

long long TomlReader::integer(const std::string& key, long long lo, long long hi) const {
  const toml::node& n = node(key);
  const auto* i = n.as_integer();
  if (i == nullptr) fail_at(n, key, "expected an integer, got " + type_name(n));
  const long long value = i->get();
  if (value < lo || value > hi) {
    fail_at(
        n, key,
        "value " + std::to_string(value) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return value;
}

long long TomlReader::integer_or(const std::string& key, long long fallback, long long lo, long long hi) const {
  read_.insert(key);
  return has(key) ? integer(key, lo, hi) : fallback;
}

double TomlReader::number(const std::string& key, double lo, double hi) const {
  const toml::node& n = node(key);
  const std::optional<double> value = as_number(n);
  if (!value) fail_at(n, key, "expected a number, got " + type_name(n));
  if (!std::isfinite(*value) || *value < lo || *value > hi) {
    fail_at(n, key,
            "value " + format_number(*value) + " out of range [" + format_number(lo) + ", " + format_number(hi) + "]");
  }
  return *value;
}

std::optional<double> TomlReader::optional_number(const std::string& key, double lo, double hi) const {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  return number(key, lo, hi);
}

bool TomlReader::boolean_or(const std::string& key, bool fallback) const {
  read_.insert(key);
  if (!has(key)) return fallback;
  const toml::node& n = node(key);
  const auto* b = n.as_boolean();
  if (b == nullptr) fail_at(n, key, "expected true or false, got " + type_name(n));
  return b->get();
}

const toml::array& TomlReader::array(const std::string& key) const {
  const toml::node& n = node(key);
  const auto* a = n.as_array();
  if (a == nullptr) fail_at(n, key, "expected an array, got " + type_name(n));
  return *a;
}

Eigen::VectorXd TomlReader::vector(const std::string& key, Eigen::Index length) const {
  const toml::array& a = array(key);
  const auto size = static_cast<Eigen::Index>(a.size());
  if (length >= 0 && size != length) {
    fail_at(a, key, "expected " + std::to_string(length) + " numbers, got " + std::to_string(size));
  }
  Eigen::VectorXd out(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    const toml::node& element = *a.get(static_cast<std::size_t>(i));
    const std::optional<double> value = as_number(element);
    if (!value || !std::isfinite(*value)) {
      fail_at(element, key, "element " + std::to_string(i) + ": expected a finite number, got " + type_name(element));
    }
    out(i) = *value;
  }
  return out;
}

Eigen::MatrixXd TomlReader::square_matrix(const std::string& key, Eigen::Index size) const {
  const toml::node& n = node(key);
  if (const std::optional<double> scalar = as_number(n)) {
    if (!std::isfinite(*scalar)) fail_at(n, key, "expected a finite number");
    return *scalar * Eigen::MatrixXd::Identity(size, size);
  }
  const auto* a = n.as_array();
  if (a == nullptr) fail_at(n, key, "expected a number, a diagonal or a matrix, got " + type_name(n));
  if (a->empty() || !a->get(0)->is_array()) return vector(key, size).asDiagonal();
  if (static_cast<Eigen::Index>(a->size()) != size) {
    fail_at(n, key, "expected " + std::to_string(size) + " rows, got " + std::to_string(a->size()));
  }
  Eigen::MatrixXd out(size, size);
  for (Eigen::Index r = 0; r < size; ++r) {
    const toml::node& row_node = *a->get(static_cast<std::size_t>(r));
    const auto* row = row_node.as_array();
    if (row == nullptr || static_cast<Eigen::Index>(row->size()) != size) {
      fail_at(row_node, key, "row " + std::to_string(r) + ": expected " + std::to_string(size) + " numbers");
    }
    for (Eigen::Index c = 0; c < size; ++c) {
      const std::optional<double> value = as_number(*row->get(static_cast<std::size_t>(c)));
      if (!value || !std::isfinite(*value)) {
        fail_at(row_node, key,
                "row " + std::to_string(r) + ", column " + std::to_string(c) + ": expected a finite number");
      }
      out(r, c) = *value;
    }
  }
  return out;
}

TomlReader TomlReader::table(const std::string& key) const {
  const toml::node& n = node(key);
  const auto* t = n.as_table();
  if (t == nullptr) fail_at(n, key, "expected a table, got " + type_name(n));
  return TomlReader(*t, source_, path(key));
}

std::optional<TomlReader> TomlReader::optional_table(const std::string& key) const {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  return table(key);
}

std::size_t TomlReader::array_size(const std::string& key) const {
  read_.insert(key);
  return has(key) ? array(key).size() : 0;
}

TomlReader TomlReader::array_table(const std::string& key, std::size_t index) const {
  const toml::array& a = array(key);
  const toml::node& element = *a.get(index);
  const auto* t = element.as_table();
  const std::string element_key = key + "[" + std::to_string(index) + "]";
  if (t == nullptr) fail_at(element, element_key, "expected a table, got " + type_name(element));
  return TomlReader(*t, source_, path(element_key));
}

std::map<std::string, std::string> TomlReader::string_map() const {
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : *table_) {
    const std::string name(key.str());
    read_.insert(name);
    if (const auto* s = value.as_string()) {
      out[name] = s->get();
    } else if (const std::optional<double> number = as_number(value)) {
      out[name] = value.is_integer() ? std::to_string(value.as_integer()->get()) : format_number(*number);
    } else if (const auto* b = value.as_boolean()) {
      out[name] = b->get() ? "true" : "false";
    } else {
      fail_at(value, name, "expected a string, number or boolean, got " + type_name(value));
    }
  }
  return out;
}

void TomlReader::finish() const {
  for (const auto& [key, value] : *table_) {
    const std::string name(key.str());
    if (read_.count(name) == 0) fail_at(value, name, "unknown key");
  }
}

}  // namespace safepilco::cli
