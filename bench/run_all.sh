#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every benchmark suite and the SciPy baseline on this machine and writes one report:
#   bench/results/report.json, the tables of docs/PERFORMANCE.md (bench/results/tables.md) and
#   docs/perf-ns-per-row.png.
# Takes about 15 minutes on the 2-core machine and needs about 16 GB of memory at the largest grid.
# Options via the environment: REPETITIONS (default 5), SCIPY_GRIDS (default all four).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${FUZZYQ_BUILD_DIR:-$root/build}
out="$root/bench/results"
reps=${REPETITIONS:-5}
mkdir -p "$out"
"$root/tools/build.sh" -DFUZZYQ_BUILD_BENCH=ON -DFUZZYQ_NATIVE=ON

run() {  # run NAME BINARY ARGS...: Google Benchmark JSON into $out/NAME.json
  local name=$1 bin=$2
  shift 2
  echo "== $name"
  "$build/bench/$bin" --benchmark_out="$out/$name.json.tmp" --benchmark_out_format=json "$@"
  mv "$out/$name.json.tmp" "$out/$name.json"
}

run limits fuzzyq_bench_limits
run sweep fuzzyq_bench_sweep --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true
run solve fuzzyq_bench_solve --benchmark_repetitions=1
run iterations fuzzyq_bench_iterations
run paper fuzzyq_bench_paper --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true
echo "== scipy"
/usr/bin/python3 "$root/bench/scipy_baseline.py" --fuzzyq "$build/tools/fuzzyq/fuzzyq" \
  --grids "${SCIPY_GRIDS:-9x9x3x3,21x21x11x11,41x41x21x21,61x61x31x31}" --repeat 3 \
  --out "$out/scipy.json"
/usr/bin/python3 "$root/bench/report.py" "$out" --plot "$root/docs/perf-ns-per-row.png"
