#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# How soon `fuzzyq solve` ends after a SIGTERM that arrives in the middle of a long sweep, per
# variant: a 2-state map of 5 x 5 centres and 20,000 actions (sweeps of 4e10 corner x action terms,
# seconds each), signalled 4 s in. docs/RELIABILITY.md quotes it.
#
#   bench/stop_latency.sh BUILD_DIR [VARIANT...]     (default: parallel serial)
set -euo pipefail
build=${1:?usage: bench/stop_latency.sh BUILD_DIR [VARIANT...]}
shift
variants=("${@:-parallel serial}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$work/many.toml" <<'PY'
import sys
values = ", ".join(str(i * 1e-4) for i in range(20000))
open(sys.argv[1], "w").write(f"""[model]
kind = "map"
sample_time = 1
next = ["x + 0.0001*u", "v"]
reward = "-x*x"
max_abs_reward = 100
[[state]]
name = "x"
bounds = [-1, 1]
linspace = 5
[[state]]
name = "v"
bounds = [-1, 1]
linspace = 5
[[action]]
name = "u"
values = [{values}]
""")
PY
grep -m1 "model name" /proc/cpuinfo
for v in ${variants[@]}; do
  "$build/tools/fuzzyq/fuzzyq" -q solve --problem-file "$work/many.toml" --variant "$v" \
    --checkpoint "$work/ck-$v" --out "$work/out-$v" 2>"$work/$v.log" &
  pid=$!
  sleep 4
  t0=$(date +%s.%N)
  kill -TERM "$pid"
  status=0
  wait "$pid" || status=$?
  t1=$(date +%s.%N)
  printf '%s: exit %d, %.2f s after SIGTERM, checkpoint: %s\n' "$v" "$status" \
    "$(echo "$t1 - $t0" | bc)" "$(ls "$work/ck-$v" | tr '\n' ' ')"
done
