#include "safepilco/envs/csv.h"

#include <fmt/format.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <istream>
#include <map>
#include <sstream>
#include <vector>

#include "safepilco/envs/input_file.h"

namespace safepilco::envs {
namespace {

std::string error_message(const std::string& file, long line, const std::string& column, const std::string& what) {
  std::string message = file;
  if (line > 0) message += ":" + std::to_string(line);
  message += ": ";
  if (!column.empty()) message += "column '" + column + "': ";
  return message + what;
}

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream stream(line);
  while (std::getline(stream, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// The columns of one role (state, action, next state): header position of index i.
using RoleColumns = std::map<std::size_t, std::size_t>;

struct Layout {
  std::size_t episode = 0;
  RoleColumns state, action, next_state;
  std::size_t fields = 0;
};

// "x12" with prefix "x" -> 12; anything else (including leading zeros) -> nullopt.
std::optional<std::size_t> role_index(const std::string& name, const std::string& prefix) {
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return {};
  const std::string digits = name.substr(prefix.size());
  if (digits.size() > 1 && digits[0] == '0') return {};
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (ec != std::errc() || end != digits.data() + digits.size()) return {};
  return index;
}

class Parser {
 public:
  Parser(std::string file, const CsvReadOptions& options) : file_(std::move(file)), options_(options) {}

  [[noreturn]] void fail(long line, const std::string& column, const std::string& what) const {
    throw DataError(file_, line, column, what);
  }

  Layout parse_header(const std::string& line, long line_number) const {
    const CsvColumns& c = options_.columns;
    const std::vector<std::string> prefixes = {c.state, c.action, c.next_state};
    for (std::size_t i = 0; i < prefixes.size(); ++i) {
      for (std::size_t j = i + 1; j < prefixes.size(); ++j) {
        if (prefixes[i].empty() || prefixes[i] == prefixes[j]) {
          fail(0, "", "the column prefixes must be non-empty and distinct");
        }
      }
    }
    Layout layout;
    const std::vector<std::string> names = split(line);
    layout.fields = names.size();
    bool has_episode = false;
    std::map<std::string, bool> seen;
    for (std::size_t pos = 0; pos < names.size(); ++pos) {
      const std::string& name = names[pos];
      if (name.empty()) {
        fail(line_number, "", "empty column name at position " + std::to_string(pos + 1));
      }
      if (seen[name]) fail(line_number, name, "duplicate column");
      seen[name] = true;
      if (name == c.episode) {
        layout.episode = pos;
        has_episode = true;
      } else if (auto i = role_index(name, c.state)) {
        layout.state[*i] = pos;
      } else if (auto i = role_index(name, c.action)) {
        layout.action[*i] = pos;
      } else if (auto i = role_index(name, c.next_state)) {
        layout.next_state[*i] = pos;
      } else if (!options_.ignore_unknown_columns) {
        fail(line_number, name,
             "unknown column (expected " + c.episode + ", " + c.state + "<i>, " + c.action + "<i>, " + c.next_state +
                 "<i>)");
      }
    }
    if (!has_episode) fail(line_number, c.episode, "missing column");
    check_contiguous(layout.state, c.state, line_number);
    check_contiguous(layout.action, c.action, line_number);
    check_contiguous(layout.next_state, c.next_state, line_number);
    // x and x' must have the same D: name the first column one of them lacks.
    for (std::size_t i = 0; i < std::max(layout.state.size(), layout.next_state.size()); ++i) {
      if (!layout.state.count(i)) fail(line_number, c.state + std::to_string(i), "missing column");
      if (!layout.next_state.count(i)) {
        fail(line_number, c.next_state + std::to_string(i), "missing column");
      }
    }
    check_dim(layout.state.size(), options_.state_dim, "state", c.state, line_number);
    check_dim(layout.action.size(), options_.action_dim, "action", c.action, line_number);
    return layout;
  }

  double parse_number(const std::string& field, long line, const std::string& column) const {
    if (field.empty()) fail(line, column, "empty value");
    double value = 0.0;
    const char* begin = field.data();
    if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
    const auto [end, ec] = std::from_chars(begin, field.data() + field.size(), value);
    if (ec == std::errc::result_out_of_range) {
      fail(line, column, "value out of range: '" + field + "'");
    }
    if (ec != std::errc() || end != field.data() + field.size()) {
      fail(line, column, "not a number: '" + field + "'");
    }
    if (!std::isfinite(value)) fail(line, column, "value is not finite: '" + field + "'");
    return value;
  }

  std::int64_t parse_episode(const std::string& field, long line, const std::string& column) const {
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (field.empty() || ec != std::errc() || end != field.data() + field.size()) {
      fail(line, column, "episode id is not an integer: '" + field + "'");
    }
    if (value < 0) fail(line, column, "negative episode id " + field);
    return value;
  }

 private:
  void check_contiguous(const RoleColumns& role, const std::string& prefix, long line) const {
    std::size_t expected = 0;
    for (const auto& [index, pos] : role) {
      if (index != expected) fail(line, prefix + std::to_string(expected), "missing column");
      ++expected;
    }
    if (role.empty()) fail(line, prefix + "0", "missing column");
  }

  void check_dim(std::size_t got, const std::optional<Eigen::Index>& want, const char* what, const std::string& prefix,
                 long line) const {
    if (want && static_cast<Eigen::Index>(got) != *want) {
      fail(line, "",
           std::string("the header has ") + std::to_string(got) + " " + what + " columns (" + prefix +
               "0..), expected " + std::to_string(*want));
    }
  }

  std::string file_;
  const CsvReadOptions& options_;
};

Eigen::VectorXd gather(const RoleColumns& role, const std::vector<double>& values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(role.size()));
  for (const auto& [index, pos] : role) v[static_cast<Eigen::Index>(index)] = values[pos];
  return v;
}

std::string header_name(const std::vector<std::string>& names, std::size_t pos) {
  return pos < names.size() ? names[pos] : "";
}

}  // namespace

DataError::DataError(std::string file, long line, std::string column, const std::string& what)
    : std::runtime_error(error_message(file, line, column, what)),
      file_(std::move(file)),
      line_(line),
      column_(std::move(column)) {}

TransitionDataset parse_transitions_csv(std::istream& in, const std::string& source_name,
                                        const CsvReadOptions& options) {
  Parser parser(source_name, options);
  std::string line;
  long line_number = 0;
  std::optional<Layout> layout;
  std::vector<std::string> names;
  std::optional<TransitionDataset> data;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string content = trim(line);
    if (content.empty() || content[0] == '#') continue;  // blank lines and comments
    if (!layout) {
      layout = parser.parse_header(content, line_number);
      names = split(content);
      data.emplace(static_cast<Eigen::Index>(layout->state.size()), static_cast<Eigen::Index>(layout->action.size()));
      continue;
    }
    const std::vector<std::string> fields = split(content);
    if (fields.size() != layout->fields) {
      parser.fail(line_number, "",
                  std::to_string(fields.size()) + " fields, the header has " + std::to_string(layout->fields));
    }
    std::vector<double> values(fields.size(), 0.0);
    const auto parse_role = [&](const RoleColumns& role) {
      for (const auto& [index, pos] : role) {
        values[pos] = parser.parse_number(fields[pos], line_number, header_name(names, pos));
      }
    };
    parse_role(layout->state);
    parse_role(layout->action);
    parse_role(layout->next_state);
    const std::string& episode_column = header_name(names, layout->episode);
    const std::int64_t episode = parser.parse_episode(fields[layout->episode], line_number, episode_column);
    if (!data->empty() && episode < data->transitions().back().episode) {
      parser.fail(line_number, episode_column,
                  "episode " + std::to_string(episode) + " after episode " +
                      std::to_string(data->transitions().back().episode) +
                      " (episodes must be contiguous and in increasing order)");
    }
    data->add(episode, gather(layout->state, values), gather(layout->action, values),
              gather(layout->next_state, values));
  }
  if (in.bad()) parser.fail(0, "", "read error");
  if (!layout) parser.fail(0, "", "no header line (the file is empty)");
  if (data->empty()) parser.fail(0, "", "no data rows after the header");
  return std::move(*data);
}

TransitionDataset read_transitions_csv(const std::string& path, const CsvReadOptions& options) {
  std::string bytes;
  try {
    bytes = read_regular_file(path, "CSV log", kMaxCsvLogBytes);
  } catch (const InputFileError& error) {
    throw DataError(path, 0, "", "cannot read CSV log: " + error.problem());
  }
  std::istringstream in(std::move(bytes));
  return parse_transitions_csv(in, path, options);
}

void write_transitions_csv(std::ostream& out, const TransitionDataset& data, const CsvColumns& columns) {
  std::string text = columns.episode;
  const auto header = [&](const std::string& prefix, Eigen::Index n) {
    for (Eigen::Index i = 0; i < n; ++i) text += "," + prefix + std::to_string(i);
  };
  header(columns.state, data.state_dim());
  header(columns.action, data.action_dim());
  header(columns.next_state, data.state_dim());
  text += "\n";
  const auto values = [&](const Eigen::VectorXd& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) text += fmt::format(",{}", v[i]);
  };
  for (const Transition& t : data.transitions()) {
    text += std::to_string(t.episode);
    values(t.x);
    values(t.u);
    values(t.x_next);
    text += "\n";
  }
  out << text;
}

void write_transitions_csv(const std::string& path, const TransitionDataset& data, const CsvColumns& columns) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) throw DataError(path, 0, "", "cannot open " + temporary + " for writing");
    write_transitions_csv(out, data, columns);
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      throw DataError(path, 0, "", "write error (disk full?)");
    }
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw DataError(path, 0, "", "cannot rename " + temporary + " to the file");
  }
}

}  // namespace safepilco::envs
