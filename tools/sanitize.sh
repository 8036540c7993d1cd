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
# cli.kill_artifacts is left out too: its runs are SIGKILLed, so the sanitizers never report on
# them, and its whole runs (solve, checkpoint, resume) are cli.checkpoint_resume's, which runs
# here. Under ASan it would be the stage's longest test; the tests stage runs it.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir build-asan --output-on-failure -j"$(nproc)" -E '^(install\.|cli\.kill_artifacts$)' \
    --output-junit ctest-junit.xml

