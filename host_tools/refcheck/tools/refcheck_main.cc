// safepilco-refcheck FILE...: recomputes every quantity of Octave reference files
// (../shared/docs/reference-vectors.md) and prints "<file> <quantity> <max_rel_err>" per quantity.
// Exit status: 0 all within tolerance; 1 a quantity beyond tolerance or not computable;
// 2 a file that cannot be read, is malformed or has an unknown layout; 64 usage error.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "safepilco/refcheck/refcheck.h"

namespace {

void usage(FILE* out) {
  std::fprintf(out,
               "usage: safepilco-refcheck [--tol REL] [--verbose] FILE...\n"
               "  Recomputes every quantity of MATLAB PILCO reference files with the C++ core and\n"
               "  prints '<file> <quantity> <max_rel_err>'. Default tolerance 1e-9 (1e-7 for\n"
               "  'trainedhyp' files). Exit 0: all pass; 1: a quantity fails or cannot be computed;\n"
               "  2: unreadable, malformed or unknown file. --verbose names the worst element.\n");
}

}  // namespace

int main(int argc, char** argv) {
  double tol = 0.0;
  bool verbose = false;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    }
    if (a == "-v" || a == "--verbose") {
      verbose = true;
      continue;
    }
    if (a == "--tol") {
      char* end = nullptr;
      if (i + 1 >= argc || (tol = std::strtod(argv[i + 1], &end), *end != '\0') || !(tol > 0.0)) {
        std::fprintf(stderr, "safepilco-refcheck: --tol needs a positive number\n");
        return 64;
      }
      ++i;
      continue;
    }
    files.push_back(a);
  }
  if (files.empty()) {
    usage(stderr);
    return 64;
  }
  int status = 0;
  for (const std::string& f : files) {
    try {
      const safepilco::refcheck::FileReport r = safepilco::refcheck::check_reference_file(f, tol);
      if (!r.note.empty()) std::fprintf(stderr, "%s: %s\n", f.c_str(), r.note.c_str());
      for (const auto& q : r.quantities) {
        if (!q.error.empty()) {
          std::printf("%s %s nan\n", f.c_str(), q.quantity.c_str());
          std::fprintf(stderr, "FAIL %s %s: cannot be computed: %s\n", f.c_str(), q.quantity.c_str(), q.error.c_str());
        } else {
          std::printf("%s %s %.3e\n", f.c_str(), q.quantity.c_str(), q.max_rel_err);
          if (verbose && q.worst_index >= 0) {
            std::fprintf(stderr, "  %s: worst element %ld (column-major): computed %.17g reference %.17g\n",
                         q.quantity.c_str(), q.worst_index, q.worst_computed, q.worst_reference);
          }
          if (!q.ok()) {
            std::fprintf(stderr, "FAIL %s %s: max relative error %.3e > tolerance %.1e\n", f.c_str(),
                         q.quantity.c_str(), q.max_rel_err, q.tolerance);
          }
        }
      }
      if (!r.ok() && status == 0) status = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "safepilco-refcheck: %s\n", e.what());
      status = 2;
    }
  }
  return status;
}
