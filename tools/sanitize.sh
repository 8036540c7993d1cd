#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the library, tools and tests with AddressSanitizer and UndefinedBehaviorSanitizer into
# build-asan/ and runs the whole test suite there (about 15 minutes on 2 cores; not part of CI).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FUZZYQ_ASAN_DIR:-$root/build-asan}
# -Wno-maybe-uninitialized: under -fsanitize=address g++ 12 reports std::regex's own std::function
# members as maybe uninitialized (libstdc++'s regex_automaton.h, from engine/src/npy.cpp): GCC bug
# 105616, a false positive of that warning with the sanitizer's instrumentation, which -Werror would
# turn into a failed build.
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -Wno-maybe-uninitialized"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFUZZYQ_WERROR=ON \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
cmake --build "$build" --parallel "$(nproc)"
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
