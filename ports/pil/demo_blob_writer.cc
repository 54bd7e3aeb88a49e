// Writes the PIL demo firmware's built-in blob as C source, in the form `safepilco export
// --c-array` gives: a MountainCar-size RBF policy (2 states, 1 action, 25 basis functions) with
// synthetic parameters, encoded by lib's encoder on the target itself, so it always matches the
// format.
// Run under QEMU at build time (ports/pil/CMakeLists.txt); prints to the semihosting console.
#include <cstdio>

#include "synthetic_blob.h"

namespace {
std::uint8_t g_blob[4096];
}

int main() {
  const safepilco::SyntheticPolicy demo{"pil-demo", 2, 1, 25};
  const std::size_t size = safepilco::make_synthetic_blob(demo, g_blob, sizeof g_blob);
  if (size == 0) return 1;
  std::printf("/* PIL demo blob: %s, written by ports/pil/demo_blob_writer.cc. */\n", demo.task);
  std::printf("const unsigned char safepilco_blob[%u] = {", static_cast<unsigned>(size));
  for (std::size_t i = 0; i < size; ++i) std::printf("%s0x%02x,", i % 12 == 0 ? "\n  " : " ", g_blob[i]);
  std::printf("\n};\n");
  return 0;
}
