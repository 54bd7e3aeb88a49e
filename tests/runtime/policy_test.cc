// Policy outputs in float32 against a double-precision evaluation of the same parameters, for
// every policy size of issue 2's table; and no heap use on the evaluation path.
#include <cmath>
#include <cstdio>

#include "harness.h"
#include "rng.h"
#include "safepilco/blob_encoder.h"
#include "safepilco/blob_loader.h"
#include "spec.h"

namespace {

constexpr int kStatesPerCase = 64;
// Allowed error relative to |u|, with |u| floored at 10% of the amplitude e: near u = 0 (squash
// argument near a multiple of pi) float32 rounding of the argument alone gives |du| ~ 1e-7 e, and
// a pure relative error is meaningless. docs/runtime.md states this metric.
constexpr double kTolerance = 1e-5;

std::uint8_t buffer[4096];
safepilco::LoadedBlob loaded;

void check_size(const SizeCase& size) {
  const Spec spec = make_spec(size, 1234u + static_cast<std::uint32_t>(size.state * 100 + size.basis));
  const safepilco::EncodeResult encoded = safepilco::encode_blob(contents_of(spec), buffer, sizeof buffer);
  if (!harness::check(encoded.ok(), "%s: encode %u/%u/%u", size.task, static_cast<unsigned>(size.state),
                      static_cast<unsigned>(size.action), static_cast<unsigned>(size.basis)))
    return;
  const safepilco::LoadResult result = safepilco::load_blob(buffer, encoded.size, &loaded);
  if (!harness::check(result.ok(), "%s: load (%s)", size.task, safepilco::to_string(result.error))) return;

  Rng rng(99u + static_cast<std::uint32_t>(size.basis));
  double worst = 0.0;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < kStatesPerCase; ++k) {
    float x[safepilco::kMaxStateDim];
    for (std::size_t d = 0; d < spec.D; ++d)
      x[d] = static_cast<float>(spec.input_mean[d] + 1.5 * spec.input_scale[d] * rng.normal());
    float u[safepilco::kMaxActionDim];
    loaded.policy.evaluate(x, u);
    double ref[safepilco::kMaxActionDim];
    reference_action(spec, x, ref);
    for (std::size_t a = 0; a < spec.U; ++a) {
      const double denom = std::fmax(std::fabs(ref[a]), 0.1 * spec.amplitude[a]);
      const double err = std::fabs(u[a] - ref[a]) / denom;
      if (err > worst) worst = err;
    }
  }
  Eigen::internal::set_is_malloc_allowed(true);
  char label[24];
  if (size.basis == 0) {
    std::snprintf(label, sizeof label, "linear");
  } else {
    std::snprintf(label, sizeof label, "RBF %u", static_cast<unsigned>(size.basis));
  }
  harness::check(worst <= kTolerance, "%s (%u/%u/%s): max relative error %.2e over %d states (limit %.0e)", size.task,
                 static_cast<unsigned>(size.state), static_cast<unsigned>(size.action), label, worst, kStatesPerCase,
                 kTolerance);
}

}  // namespace

int main() {
  for (const SizeCase& size : kSizeCases) check_size(size);
  // Every state dimension the capacity allows has its own RBF kernel: exercise each of them
  // (the linear kernel is one for every D, entered at a D-dependent point: each entry is checked
  // with one action and with the most actions).
  char names[3 * safepilco::kMaxStateDim][20];
  for (std::size_t d = 1; d <= safepilco::kMaxStateDim; ++d) {
    char* rbf = names[3 * d - 3];
    char* linear = names[3 * d - 2];
    char* linear_most = names[3 * d - 1];
    std::snprintf(rbf, sizeof names[0], "rbf-D%u", static_cast<unsigned>(d));
    std::snprintf(linear, sizeof names[0], "linear-D%u", static_cast<unsigned>(d));
    std::snprintf(linear_most, sizeof names[0], "linear-D%uU%u", static_cast<unsigned>(d),
                  static_cast<unsigned>(safepilco::kMaxActionDim));
    check_size(SizeCase{rbf, d, safepilco::kMaxActionDim, 7});
    check_size(SizeCase{linear, d, 1, 0});
    check_size(SizeCase{linear_most, d, safepilco::kMaxActionDim, 0});
  }
  return harness::finish();
}
