#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The paper's experiment (section 6) on its defaults: builds if needed, then for both damping
# landscapes solves with parallel and serial fuzzy Q-iteration (gamma 0.98, delta 0.01), simulates
# the interpolated policy from the four corners at rest, evaluates both policies over a grid of
# starts, and draws the figures (Fig. 1-3 and convergence). Everything lands in results/<problem>/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
fuzzyq="${FUZZYQ_BUILD_DIR:-$root/build}/tools/fuzzyq/fuzzyq"
out="$root/results"

for problem in navigation-uniform navigation-varying; do
  dir="$out/$problem"
  echo
  echo "== $problem: parallel vs serial fuzzy Q-iteration (paper: 343 vs 339 for the uniform case)"
  "$fuzzyq" solve --problem "$problem" --variant both --gamma 0.98 --delta 0.01 --out "$dir"
  "$fuzzyq" --quiet simulate --solution "$dir" --policy interpolated --seconds 15 \
    --x0=-5,-5,0,0 --x0=-5,5,0,0 --x0=5,-5,0,0 --x0=5,5,0,0 --out "$dir/trajectories.csv"
  echo "-- policy evaluation over a 9 x 9 grid of starts at rest"
  "$fuzzyq" --quiet evaluate --solution "$dir" --starts-grid 9,9,1,1 --out "$dir/evaluation.json" \
    --csv "$dir/evaluation.csv"
  "$fuzzyq" --quiet plot --solution "$dir" --out "$dir/figures"
done
echo
echo "results: $out/<problem>/results.json, theta-{parallel,serial}.npy, trajectories.csv,"
echo "         evaluation.{json,csv}, figures/{policy,partition,convergence}.{png,svg}"
