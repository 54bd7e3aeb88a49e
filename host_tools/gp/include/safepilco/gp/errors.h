// Errors of the GP fitting library. Bad training data (NaN/Inf, mismatched shapes, too few points)
// and invalid options are reported as exceptions whose message names the offending value.
#ifndef SAFEPILCO_GP_ERRORS_H_
#define SAFEPILCO_GP_ERRORS_H_

#include <stdexcept>

namespace safepilco::gp {

// Training data that cannot be fitted: non-finite entries, mismatched shapes, empty sets.
class InvalidDataError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Options or hyperparameters outside their domain (negative fixed noise, M < 1, wrong hyp shape).
class InvalidOptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A factorisation failed even at the largest allowed jitter (the matrix is not finite, or the
// jitter policy was configured too tight).
class FactorisationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace safepilco::gp

#endif  // SAFEPILCO_GP_ERRORS_H_
