#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The studies of docs/ACCURACY.md on the DC motor (clipped and wrapped), the pendulum swing-up and
# the car on the hill, against references on 1025 centres per dimension (2049 for the pendulum's
# consistency), and their figures:
#  - consistency: uniform grids of 5 to 129 centres per dimension;
#  - refine: from 5 x 5 to a target or a budget of 129^2 states, each interval scored by the
#    largest and by the mean residual, against uniform grids.
# The tables of docs/ACCURACY.md are written to OUT_DIR/tables.md. About five minutes on 2 cores.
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
# The pendulum's Q* converges slowest (rate 0.8 in the max): its reference is one doubling finer.
run pendulum-swingup --problem pendulum-swingup --reference 2049
run car-on-hill --problem car-on-hill
/usr/bin/python3 "$root/tools/plot_study.py" "$out"/dc-motor.json "$out"/dc-motor-wrap.json \
  "$out"/pendulum-swingup.json "$out"/car-on-hill.json --out "$out/consistency.png"

# The targets are what the largest-residual refinement can reach within the budget; the car on the
# hill's estimate stays at its jump's residual, so its budget ends it.
refine() {
  local name=$1 target=$2
  shift 2
  for score in max mean; do
    "$build/tools/fuzzyq/fuzzyq" study refine "$@" --target "$target" --score "$score" \
      --max-states 16641 --reference 1025 --out "$out/refine-$name-$score.json" \
      --csv "$out/refine-$name-$score.csv"
  done
}
refine dc-motor 25 --problem dc-motor
refine dc-motor-wrap 25 --problem-file "$root/problems/dc-motor-wrap.toml"
refine pendulum-swingup 1000 --problem pendulum-swingup
refine car-on-hill 0.5 --problem car-on-hill
/usr/bin/python3 "$root/tools/plot_study.py" "$out"/refine-*-max.json --out "$out/refine.png"
{
  /usr/bin/python3 "$root/tools/study_tables.py" consistency "$out"/dc-motor.json \
    "$out"/dc-motor-wrap.json "$out"/pendulum-swingup.json "$out"/car-on-hill.json
  /usr/bin/python3 "$root/tools/study_tables.py" refine "$out"/refine-*-max.json \
    "$out"/refine-*-mean.json
} > "$out/tables.md"
echo "wrote $out/tables.md"
