#!/usr/bin/env bash
# The AVX2 + FMA build of the dense kernels must define nothing the linker could merge with
# baseline code: every global or weak symbol it defines is in its renamed Eigen namespace, or is
# its table, or is the exception personality reference every C++ object file carries, or is an
# AddressSanitizer one-definition indicator (data, under the host-asan preset). A symbol
# outside (an inline function of a std header emitted out of line, say) could be picked for the
# whole program and run AVX2 code on a CPU without it. Arguments: nm, the object file.
set -euo pipefail
nm=$1
object=$2
defined=$("${nm}" -C --defined-only "${object}")
if [ -z "${defined}" ]; then
  echo "check_dense_avx2_symbols: ${object} defines no symbols" >&2
  exit 1
fi
echo "${defined}" | grep -q 'safepilco::core::dense::kAvx2FmaDenseKernels' || {
  echo "check_dense_avx2_symbols: ${object} does not define the AVX2 table" >&2
  exit 1
}
shared=$(echo "${defined}" | awk '$2 !~ /^[a-z]$/ || $2 == "u" || $2 == "v" || $2 == "w"' |
  grep -v -E ' (SafepilcoEigenAvx2Fma::|guard variable for SafepilcoEigenAvx2Fma::|safepilco::core::dense::kAvx2FmaDenseKernels$|DW\.ref\.__gxx_personality_v0$|__odr_asan[._])' || true)
if [ -n "${shared}" ]; then
  echo "check_dense_avx2_symbols: ${object} defines symbols the baseline code could share:" >&2
  echo "${shared}" >&2
  exit 1
fi
echo "check_dense_avx2_symbols: every global symbol of ${object} is its own"
