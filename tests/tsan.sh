#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The library's tests under ThreadSanitizer (the `tsan` preset): the sweeps of every variant and
# layout, the parallel compile, the evaluation, checkpoints and determinism, all of which run on
# oneTBB's threads. Sound only over a oneTBB built under TSan (tools/tsan-tbb.sh): this script
# refuses to run when the test binary would load any other libtbb, since the system's would give
# only false reports.
#   tests/tsan.sh BUILD_DIR [CATCH_ARGS...]
set -euo pipefail
build=${1:?usage: tests/tsan.sh BUILD_DIR [CATCH_ARGS...]}
shift
binary="$build/tests/fuzzyq_tests"
tbb=$(ldd "$binary" | awk '/libtbb\.so/ { print $3 }')
case "$tbb" in
  */build-tsan-tbb/*) echo "tsan: $binary runs over $tbb" ;;
  *) echo "tsan: $binary would load '$tbb', not a oneTBB built by tools/tsan-tbb.sh" >&2; exit 1 ;;
esac
# A report fails the run at once; the deadlock detector's second stack names both lock orders.
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 ${TSAN_OPTIONS:-}"
"$binary" "$@"
