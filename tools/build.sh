#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Configures and builds libfuzzyq, the fuzzyq tool, the tests and the benchmarks into build/.
# Under CI (CI=true) warnings are errors. The build is the portable one a plain `cmake` gives: the
# kernels hold a copy per CPU target (baseline, AVX2, AVX-512) and run the best one the CPU has,
# which measured as fast as -march=native (docs/DESIGN.md, build flavours); FUZZYQ_NATIVE=ON builds
# for this machine's CPU alone. Extra arguments go to the configure step. With Open MPI installed
# (tools/setup.sh installs it) the distributed solver and `mpirun fuzzyq solve` are built too
# (FUZZYQ_WITH_MPI); FUZZYQ_WITH_MPI=OFF leaves them out.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FUZZYQ_BUILD_DIR:-$root/build}
werror=OFF
if [ "${CI:-}" = "true" ]; then werror=ON; fi
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if [ ! -f "$build/CMakeCache.txt" ]; then
  mpi=OFF
  if command -v mpicxx >/dev/null 2>&1; then mpi=ON; fi
  cmake -S "$root" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DFUZZYQ_WERROR=$werror -DFUZZYQ_BUILD_BENCH=ON -DFUZZYQ_NATIVE="${FUZZYQ_NATIVE:-OFF}" \
    -DFUZZYQ_WITH_MPI="${FUZZYQ_WITH_MPI:-$mpi}" "$@"
elif [ $# -gt 0 ] || [ "$werror" = ON ]; then
  cmake "$build" -DFUZZYQ_WERROR=$werror "$@"
fi
# FUZZYQ_BUILD_TARGET builds one target only.
cmake --build "$build" --parallel "$(nproc)" ${FUZZYQ_BUILD_TARGET:+--target "$FUZZYQ_BUILD_TARGET"}
