// Recomputes every quantity of an Octave reference file with the C++ core and GP code and
// reports the relative error per quantity: max_i |a_i - r_i| / max_j |r_j| for the computed a
// and the reference r (normwise; element-wise relative errors are meaningless for entries that
// are sums with heavy cancellation, e.g. off-diagonal gp0 S of the bench file, condition ~2e8).
// Derivative blocks with respect to a covariance are symmetrised on both sides first
// (reference-vectors.md 4.4).
#ifndef SAFEPILCO_REFCHECK_REFCHECK_H_
#define SAFEPILCO_REFCHECK_REFCHECK_H_

#include <string>
#include <vector>

#include "safepilco/refcheck/reference_file.h"

namespace safepilco::refcheck {

struct QuantityResult {
  std::string quantity;  // e.g. "gp0d.dSds"
  double max_rel_err = 0.0;
  double tolerance = 0.0;
  std::string error;  // non-empty: could not be computed (then the check fails)
  // Where the largest error sits (column-major element index) and the two values there.
  long worst_index = -1;
  double worst_computed = 0.0, worst_reference = 0.0;
  bool ok() const { return error.empty() && max_rel_err <= tolerance; }
};

struct FileReport {
  std::string layout;  // which kind of reference file it was recognised as
  std::vector<QuantityResult> quantities;
  std::string note;  // e.g. why a known file has no quantities
  bool ok() const;
};

// Default tolerance: 1e-9, or 1e-7 for an ill-conditioned ("trainedhyp") file.
double default_tolerance(const std::string& filename);

// Throws ReferenceError for an unreadable file, malformed JSON or an unknown layout.
// tolerance <= 0 selects default_tolerance(filename).
FileReport check_reference_file(const std::string& filename, double tolerance = 0.0);

}  // namespace safepilco::refcheck

#endif  // SAFEPILCO_REFCHECK_REFCHECK_H_
