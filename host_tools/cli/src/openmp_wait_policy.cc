#include "openmp_wait_policy.h"

#include <limits.h>
#include <unistd.h>

#include <cstdlib>

namespace safepilco::cli {

void ensure_passive_openmp_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  // The binary's own path rather than /proc/self/exe, which would rename the process "exe" in
  // ps and top.
  char path[PATH_MAX];
  const ssize_t length = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (length <= 0) return;
  path[length] = '\0';
  if (::setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  ::execv(path, argv);
}

}  // namespace safepilco::cli
