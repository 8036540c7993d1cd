#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Every shipped problem file solved (both variants, and the serial one in the toolbox's order too),
# evaluated and drawn, then written up: docs/problems/<name>.md, docs/figures/<name>/*.png and the
# index docs/PROBLEMS.md with the iteration counts over gamma and delta. Builds first if needed;
# results land in results/problems/<name>/. About a minute on the 2-core machine.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/tools/build.sh"
build=${FUZZYQ_BUILD_DIR:-$root/build}
fuzzyq="$build/tools/fuzzyq/fuzzyq"
out="$root/results/problems"
mkdir -p "$out"
for file in "$root"/problems/*.toml; do
  name=$(basename "$file" .toml)
  dir="$out/$name"
  echo "== $name"
  "$fuzzyq" -q solve --problem-file "$file" --variant both --out "$dir" >/dev/null
  "$fuzzyq" -q solve --problem-file "$file" --variant serial --serial-order matlab \
    --out "$dir/matlab" >/dev/null
  # Starts: a 9 x 9 grid over the first two state components, the others at the middle of their
  # bounds (the paper's navigation starts at rest).
  starts=$(/usr/bin/python3 -c "import json,sys; d = len(json.load(open(sys.argv[1]))['centers']); print(','.join(['9'] * min(d, 2) + ['1'] * (d - 2)))" \
    "$dir/results.json")
  "$fuzzyq" -q evaluate --solution "$dir" --starts-grid "$starts" --out "$dir/evaluation.json" \
    >/dev/null
  "$fuzzyq" -q plot --solution "$dir" --out "$dir/figures" --formats png
done
"$build/bench/fuzzyq_bench_iterations" --benchmark_out="$out/iterations.json" \
  --benchmark_out_format=json >/dev/null 2>&1
/usr/bin/python3 "$root/tools/problem_pages.py" "$root/problems" "$out" "$root/docs"
