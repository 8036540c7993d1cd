#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The paper's experiment (section 6) on its defaults: builds if needed, solves both damping
# landscapes with parallel and serial fuzzy Q-iteration (gamma 0.98, delta 0.01), and simulates the
# interpolated policy from the four corners at rest. Results land in results/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
fuzzyq="${FUZZYQ_BUILD_DIR:-$root/build}/tools/fuzzyq/fuzzyq"
out="$root/results"

for problem in navigation-uniform navigation-varying; do
  echo
  echo "== $problem: parallel vs serial fuzzy Q-iteration (paper: 343 vs 339 for the uniform case)"
  "$fuzzyq" solve --problem "$problem" --variant both --gamma 0.98 --delta 0.01 --out "$out/$problem"
  "$fuzzyq" --quiet simulate --problem "$problem" --theta "$out/$problem/theta-serial.npy" \
    --policy interpolated --seconds 15 \
    --x0=-5,-5,0,0 --x0=-5,5,0,0 --x0=5,-5,0,0 --x0=5,5,0,0 --out "$out/$problem/trajectories.csv"
done
echo
echo "results: $out/<problem>/results.json, theta-{parallel,serial}.npy, trajectories.csv"
