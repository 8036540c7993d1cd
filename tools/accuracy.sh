#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The consistency studies of docs/ACCURACY.md: the DC motor (clipped and wrapped), the pendulum
# swing-up and the car on the hill on grids of 5 to 129 centres per dimension against references
# on 1025, then their figure. About a minute on 2 cores.
#   tools/accuracy.sh BUILD_DIR OUT_DIR
set -euo pipefail
build=${1:?usage: tools/accuracy.sh BUILD_DIR OUT_DIR}
out=${2:?usage: tools/accuracy.sh BUILD_DIR OUT_DIR}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mkdir -p "$out"
run() {
  local name=$1
  shift
  "$build/tools/fuzzyq/fuzzyq" study consistency "$@" --grids 5:129 \
    --out "$out/$name.json" --csv "$out/$name.csv"
}
run dc-motor --problem dc-motor
run dc-motor-wrap --problem-file "$root/problems/dc-motor-wrap.toml"
run pendulum-swingup --problem pendulum-swingup
run car-on-hill --problem car-on-hill
/usr/bin/python3 "$root/tools/plot_study.py" "$out"/dc-motor.json "$out"/dc-motor-wrap.json \
  "$out"/pendulum-swingup.json "$out"/car-on-hill.json --out "$out/consistency.png"
