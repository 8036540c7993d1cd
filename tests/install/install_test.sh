#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# install_test.sh BUILD_DIR WORK_DIR [CMAKE_ARGS...]: installs the build into WORK_DIR/prefix, then
# configures (with CMAKE_ARGS: the parent's compiler flags, so that a sanitizer build links),
# builds and runs the consumer project against it.
set -euo pipefail
build=$1 work=$2
shift 2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$here" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  "$@" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"
