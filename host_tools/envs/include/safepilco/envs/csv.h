// Transition datasets as CSV. The header names the columns; the default convention is
//   episode,x0,...,x{D-1},u0,...,u{U-1},xn0,...,xn{D-1}
// (prefixes configurable; columns may come in any order; D and U are read from the header).
// See docs/environments-notes.md for the full convention.
#ifndef SAFEPILCO_ENVS_CSV_H_
#define SAFEPILCO_ENVS_CSV_H_

#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>

#include "safepilco/envs/dataset.h"

namespace safepilco::envs {

struct CsvColumns {
  std::string episode = "episode";
  std::string state = "x";        // x0, x1, ...
  std::string action = "u";       // u0, u1, ...
  std::string next_state = "xn";  // xn0, xn1, ...
};

struct CsvReadOptions {
  CsvColumns columns;
  std::optional<Eigen::Index> state_dim;   // set: the header must give exactly this D
  std::optional<Eigen::Index> action_dim;  // set: the header must give exactly this U
  bool ignore_unknown_columns = false;     // false: an unrecognised column is an error
};

// A problem in a data file: the message is "file:line: column 'c': what"; line and column are
// 0 / "" where they do not apply.
class DataError : public std::runtime_error {
 public:
  DataError(std::string file, long line, std::string column, const std::string& what);
  const std::string& file() const { return file_; }
  long line() const { return line_; }
  const std::string& column() const { return column_; }

 private:
  std::string file_;
  long line_;
  std::string column_;
};

// read_transitions_csv reads the file like every input file (envs/input_file.h): a regular file of
// at most kMaxCsvLogBytes (256 MiB), never blocking on a FIFO or a device.
// Throws DataError for a missing/unreadable file (also a directory, FIFO, device or a file above
// the cap: "<path>: cannot read CSV log: <problem>"), bad header (missing, duplicate or unknown
// columns, gaps in the indices, D or U not as required), wrong field counts, non-numeric or
// non-finite values, non-integer or decreasing episode ids, and files without data rows.
TransitionDataset read_transitions_csv(const std::string& path, const CsvReadOptions& options = {});
TransitionDataset parse_transitions_csv(std::istream& in, const std::string& source_name,
                                        const CsvReadOptions& options = {});

// Writes shortest round-trip decimal values (reading the file back gives the same doubles). The
// file is written to a temporary beside `path` and renamed, so a failure never leaves a
// half-written file; errors throw DataError.
void write_transitions_csv(const std::string& path, const TransitionDataset& data, const CsvColumns& columns = {});
void write_transitions_csv(std::ostream& out, const TransitionDataset& data, const CsvColumns& columns = {});

}  // namespace safepilco::envs

#endif  // SAFEPILCO_ENVS_CSV_H_
