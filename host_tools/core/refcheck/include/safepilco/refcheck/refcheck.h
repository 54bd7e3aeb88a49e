// Recomputes every quantity of an Octave reference file with the C++ core and GP code and
// reports the largest relative error per quantity. Error metric, per element i of a quantity
// with reference r and result a: |a_i - r_i| / max(|r_i|, 1e-3 max_j |r_j|); derivative blocks
// with respect to a covariance are symmetrised on both sides first (reference-vectors.md 4.4).
#ifndef SAFEPILCO_REFCHECK_REFCHECK_H_
#define SAFEPILCO_REFCHECK_REFCHECK_H_

#include <string>
#include <vector>

#include "safepilco/refcheck/reference_file.h"

namespace safepilco::refcheck {

struct QuantityResult {
  std::string quantity;   // e.g. "gp0d.dSds"
  double max_rel_err = 0.0;
  double tolerance = 0.0;
  std::string error;      // non-empty: could not be computed (then the check fails)
  bool ok() const { return error.empty() && max_rel_err <= tolerance; }
};

struct FileReport {
  std::string layout;     // which kind of reference file it was recognised as
  std::vector<QuantityResult> quantities;
  std::string note;       // e.g. why a known file has no quantities
  bool ok() const;
};

// Default tolerance: 1e-9, or 1e-7 for an ill-conditioned ("trainedhyp") file.
double default_tolerance(const std::string& filename);

// Throws ReferenceError for an unreadable file, malformed JSON or an unknown layout.
// tolerance <= 0 selects default_tolerance(filename).
FileReport check_reference_file(const std::string& filename, double tolerance = 0.0);

}  // namespace safepilco::refcheck

#endif  // SAFEPILCO_REFCHECK_REFCHECK_H_
