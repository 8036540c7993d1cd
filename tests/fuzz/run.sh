#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every libFuzzer target of a FUZZYQ_FUZZ build for SECONDS each (default 60), from its seeds
# (tests/fuzz/seeds/<target>, and for the problem-file parser every shipped problem file) into a
# scratch corpus, and prints what each ran. Fails on the first finding, with the input's bytes.
# The mutations follow a fixed seed (FUZZYQ_FUZZ_SEED, default 1), so that a run repeats the
# first part of any longer run with the same seed; other seeds explore elsewhere.
#   tests/fuzz/run.sh BUILD_DIR [SECONDS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=$1
seconds=${2:-60}
seed=${FUZZYQ_FUZZ_SEED:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/toml"
cp "$root"/problems/*.toml "$root"/tests/data/*.toml "$work/toml/"
for target in npy problem_file solution table checkpoint cli_parse; do
  corpus="$work/corpus-$target"
  mkdir -p "$corpus"
  seeds=()
  if [ -d "$root/tests/fuzz/seeds/$target" ]; then seeds+=("$root/tests/fuzz/seeds/$target"); fi
  if [ "$target" = problem_file ]; then seeds+=("$work/toml"); fi
  log="$work/$target.log"
  if ! "$build/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -seed="$seed" \
      -print_final_stats=1 -artifact_prefix="$work/" "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    tail -n 80 "$log"
    for f in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
      [ -e "$f" ] && { echo "fuzz_$target: the input, $(wc -c <"$f") bytes:"; head -c 640 "$f" | od -c; }
    done
    echo "fuzz_$target: a finding (above)" >&2
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || echo '?')
  units=$(ls "$corpus" | wc -l)
  echo "fuzz_$target: $runs inputs in ${seconds} s, no finding; corpus grew by $units inputs"
done
