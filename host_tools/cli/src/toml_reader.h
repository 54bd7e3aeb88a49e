// Typed, checked access to a TOML table. Every error names the full key and its line, e.g.
//   tasks/cars.toml:12: rollouts.J: expected an integer >= 1, got -3
// and finish() rejects any key that was never read (a typo must not be silently ignored).
#ifndef SAFEPILCO_CLI_TOML_READER_H_
#define SAFEPILCO_CLI_TOML_READER_H_

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <toml++/toml.h>

namespace safepilco::cli {

class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string source, std::string prefix = "");

  bool has(const std::string& key) const;
  std::string string(const std::string& key) const;
  std::optional<std::string> optional_string(const std::string& key) const;
  long long integer(const std::string& key, long long lo, long long hi) const;
  long long integer_or(const std::string& key, long long fallback, long long lo, long long hi) const;
  double number(const std::string& key, double lo, double hi) const;
  std::optional<double> optional_number(const std::string& key, double lo, double hi) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  // An array of numbers of the given length (any length when length < 0).
  Eigen::VectorXd vector(const std::string& key, Eigen::Index length) const;
  // A square matrix given as a scalar s (s * I), a diagonal [d1, ..] or rows [[..], ..].
  Eigen::MatrixXd square_matrix(const std::string& key, Eigen::Index size) const;
  // A sub-table, or an array of tables; the readers share this reader's key bookkeeping.
  TomlReader table(const std::string& key) const;
  std::optional<TomlReader> optional_table(const std::string& key) const;
  std::size_t array_size(const std::string& key) const;  // 0 when absent
  TomlReader array_table(const std::string& key, std::size_t index) const;
  const toml::array& array(const std::string& key) const;
  // Every key of this table with a string, integer, number or boolean value, as text.
  std::map<std::string, std::string> string_map() const;

  // Throws for the first key of this table that was never read.
  void finish() const;

  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }
  // "<source>:<line>: <path(key)>: <what>", for checks across several keys.
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  [[noreturn]] void fail_at(const toml::node& node, const std::string& key, const std::string& what) const;

 private:
  const toml::node& node(const std::string& key) const;
  const toml::node* find(const std::string& key) const;

  const toml::table* table_;
  std::string source_;
  std::string prefix_;
  mutable std::set<std::string> read_;
};

}  // namespace safepilco::cli

#endif  // SAFEPILCO_CLI_TOML_READER_H_
