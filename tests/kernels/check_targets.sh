#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The kernels' per-target copies may hold their own instructions only inside their own namespace
# (kernels/src/target.hpp): every other function an avx2 or avx512 object defines (standard and
# oneTBB templates the linker keeps one copy of, from any object) must be baseline code, or a
# baseline caller could land in AVX code on a CPU without it. Usage: check_targets.sh OBJECT...
# (the objects of the fuzzyq_kernels_avx2, fuzzyq_kernels_avx512 and fuzzyq_kernel_references_avx2
# libraries).
set -euo pipefail
status=0
checked=0
for object in "$@"; do
  case "$object" in
    */fuzzyq_kernels_avx2.dir/* | */fuzzyq_kernel_references_avx2.dir/*) ns=avx2 ;;
    */fuzzyq_kernels_avx512.dir/*) ns=avx512 ;;
    *) continue ;;
  esac
  checked=$((checked + 1))
  # Functions defined here whose names (their template arguments included) involve nothing of
  # fuzzyq::kernels::<target>: the ones another copy defines under the same name.
  mapfile -t mangled < <(nm --defined-only "$object" | awk '$2 ~ /^[TtWw]$/ {print $3}')
  mapfile -t demangled < <(printf '%s\n' "${mangled[@]}" | c++filt)
  for i in "${!mangled[@]}"; do
    [[ "${demangled[$i]}" == *"fuzzyq::kernels::$ns::"* ]] && continue
    # A name c++filt leaves mangled (a lambda inside nested templates) is checked on its mangled
    # form: the target's namespace is the prefix 6fuzzyq7kernels<length><target>.
    [[ "${mangled[$i]}" == *"6fuzzyq7kernels${#ns}${ns}"* ]] && continue
    # ymm/zmm registers, mask registers or a VEX/EVEX-only mnemonic (v...).
    if objdump -d --no-show-raw-insn --disassemble="${mangled[$i]}" "$object" |
        awk 'NR > 6' | grep -Eq '%[yz]mm|%k[0-7]|^\s+[0-9a-f]+:\s+v[a-z]'; then
      echo "$object: ${demangled[$i]} is outside fuzzyq::kernels::$ns and uses AVX"
      status=1
    fi
  done
done
if [[ $checked -eq 0 ]]; then
  echo "no avx2 or avx512 kernel objects among the arguments" >&2
  exit 1
fi
[[ $status -eq 0 ]] && echo "$checked objects: no AVX code outside their target's namespace"
exit $status
