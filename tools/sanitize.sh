#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer (the `asan` preset:
# g++, build-asan/), leaks included; any report fails the run. .ci/run runs it. The install test
# is left out: it builds a consumer without the sanitizers against the installed, instrumented
# libraries, which cannot link; the tests stage runs it. The preset builds the kernels' baseline
# copy alone (FUZZYQ_CPU_DISPATCH=OFF): the source paths without 8-lane vectors, which the avx2
# copy shares.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cmake --preset asan
cmake --build --preset asan
# Six kills instead of 24 in cli.kill_artifacts: each costs a whole solve, 4x slower here.
FUZZYQ_KILLS=6 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -E '^install\.' \
    --output-junit ctest-junit.xml

