#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The probe of issue 20, replayed: inputs that once ran without bound, were believed, or crashed.
#   probe.sh FUZZYQ PYTHON WORKDIR
# Each case runs under a 30 s time limit (and, outside the sanitizer builds, a 2 GiB address-space
# limit) and must exit with its expected status, naming the value, and leave no output behind.
set -euo pipefail
fuzzyq=$1 python=$2 work=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
problems=$(cd "$here/../../problems" && pwd)
rm -rf "$work" && mkdir -p "$work" && cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
limit() {  # the address-space cap breaks ASan's and TSan's shadow memory: only without them
  if [ -z "${ASAN_OPTIONS:-}${TSAN_OPTIONS:-}" ]; then ulimit -v 2097152; fi
  timeout 30 "$@"
}
cases=0
# expect STATUS REGEX ARGS...
expect() {
  local want=$1 regex=$2 status=0
  shift 2
  cases=$((cases + 1))
  (limit "$fuzzyq" "$@") >/dev/null 2>stderr.txt || status=$?
  [ "$status" -ne 124 ] || fail "case $cases ran past 30 s: $*"
  [ "$status" -eq "$want" ] || fail "case $cases exits $status, not $want: $* ($(tail -1 stderr.txt))"
  grep -Eq -- "$regex" stderr.txt || fail "case $cases: stderr does not match /$regex/: $(tail -1 stderr.txt)"
  if [ -d out ] && [ -n "$(ls -A out)" ]; then fail "case $cases left output behind: $(ls out)"; fi
}

# base.toml: a 2-state map model on 5 x 5 centers with 3 actions, and variations of one line.
cat > base.toml <<'TOML'
[model]
kind = "map"
sample_time = 1
next = ["x", "v"]
reward = "-(x*x + v*v)"
max_abs_reward = 2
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
values = [-1, 0, 1]
TOML
variant() {  # variant FILE SED-EXPRESSION
  sed "$2" base.toml > "$1"
}

# Unbounded memory and time.
expect 3 "not a regular file" solve --problem-file /dev/zero --out out
expect 3 "not a regular file" solve --problem-file /dev/urandom --out out
variant lin.toml 's/^linspace = 5$/linspace = 1000000000/'
expect 3 "1000000000 centers are more than the 16777216" solve --problem-file lin.toml --out out
"$python" -c "
text = open('base.toml').read().replace('values = [-1, 0, 1]', 'values = [' + ', '.join(str(i) for i in range(100000)) + ']')
open('actions.toml', 'w').write(text)"
expect 6 "one sweep is 1e\+12 corner x action terms" solve --problem-file actions.toml --out out
sed 's/^kind = "map"$/kind = "ode"/; s/^next = \["x", "v"\]$/derivatives = ["v", "u"]\nsubsteps = 1000000000/' \
  base.toml > substeps.toml
expect 3 "substeps: 1000000000 is above the 100000" solve --problem-file substeps.toml --out out
sed 's/^kind = "map"$/kind = "ode"/; s/^next = \["x", "v"\]$/derivatives = ["v", "u"]\nintegrator = "dopri5"\nrel_tol = 1e-300\nabs_tol = 1e-300/' \
  base.toml > tol.toml
expect 3 "rel_tol: 1e-300 is below" solve --problem-file tol.toml --out out
# The same 100,000 actions let through (--max-sweep-terms 0): SIGTERM during the first sweep ends
# the process with the signal's status and keeps nothing, the serial sweep too, whose one state
# is seconds of work (bench/stop_latency.sh measures how soon: a liveness check here, with room
# for the sanitizer builds).
for variant in parallel serial; do
  cases=$((cases + 1))
  rm -f term.txt
  "$fuzzyq" solve --problem-file actions.toml --max-sweep-terms 0 --variant "$variant" --out out \
    2>term.txt >/dev/null & pid=$!
  n=0
  until grep -q "solving" term.txt 2>/dev/null; do
    kill -0 "$pid" 2>/dev/null || fail "case $cases: the solve ended before its sweeps: $(cat term.txt)"
    n=$((n + 1)); [ "$n" -lt 3000 ] || fail "case $cases: no sweep began in 30 s"
    sleep 0.01
  done
  sleep 0.5
  kill -TERM "$pid"
  began=$(date +%s%N) status=0
  wait "$pid" || status=$?
  took=$((($(date +%s%N) - began) / 1000000))
  [ "$status" -eq 143 ] || fail "case $cases: SIGTERM mid-sweep exits $status, not 143: $(tail -1 term.txt)"
  [ "$took" -le 5000 ] || fail "case $cases: SIGTERM took $took ms to end the $variant sweep"
  grep -q "stopped by SIGTERM" term.txt || fail "case $cases: $(tail -1 term.txt)"
  if [ -d out ] && [ -n "$(ls -A out)" ]; then fail "case $cases left output behind: $(ls out)"; fi
done
# More threads than cores: capped, with a warning, and the same answer.
"$fuzzyq" -q solve --problem-file base.toml --variant parallel --threads 1024 --out many \
  2>stderr.txt >/dev/null
grep -q "using" stderr.txt || fail "--threads 1024 was not capped: $(cat stderr.txt)"

# Values believed.
"$fuzzyq" -q solve --problem-file base.toml --variant parallel,serial --save-table --out solved \
  >/dev/null
"$python" - <<'PY'
import json, numpy as np
np.save("solved/table/strides.npy", np.zeros(2, dtype=np.int64))
d = json.load(open("solved/results.json")); d["variants"]["serial"]["options"]["gamma"] = 0.5
json.dump(d, open("edited-results.json", "w"))
PY
expect 3 "array 'strides' does not match its checksum" solve --problem-file base.toml \
  --table solved/table --out out
cp edited-results.json solved/results.json
expect 3 "does not match its checksum content_fnv1a" evaluate --solution solved --out out/e.json
"$fuzzyq" -q solve --problem-file base.toml --variant parallel,serial --max-iter 5 \
  --checkpoint ck --out capped >/dev/null 2>&1
"$python" - <<'PY'
import json
d = json.load(open("ck/checkpoint.json")); d["variants"]["parallel"]["deltas"][-1] = 0.001
json.dump(d, open("ck/checkpoint.json", "w"))
PY
expect 3 "does not match its checksum content_fnv1a" solve --problem-file base.toml \
  --variant parallel,serial --resume ck --out out
variant tiny.toml 's/^max_abs_reward = 2$/max_abs_reward = 1e-300/'
expect 3 "declares max_abs_reward = 1e-300, but \|reward\| reaches 2" solve --problem-file tiny.toml --out out
variant assign.toml 's/^next = \["x", "v"\]$/next = ["x = 1", "v"]/'
expect 3 "assigns with '='" solve --problem-file assign.toml --out out
variant comma.toml 's/^next = \["x", "v"\]$/next = ["x, v", "v"]/'
expect 3 "gives 2 values, not one" solve --problem-file comma.toml --out out
variant nan.toml 's/^reward = /terminal = "0\/0"\nreward = /'
expect 3 "is NaN for every state" solve --problem-file nan.toml --out out
expect 2 "lies outside the model's bounds" simulate --solution capped --x0=1e308,0 --out out/t.csv

# Bounds the problem file has, at every other entrance: a built-in model's parameters, the wisdom
# file, the studies' counts, the address-space limit, the length of a trajectory.
printf '[model]\nname = "car-on-hill"\n[model.parameters]\nsubsteps = 1000000\n' > builtin-substeps.toml
expect 3 "'substeps' of problem 'car-on-hill' is 1000000, outside its range \\[1, 100000\\]" \
  solve --problem-file builtin-substeps.toml --max-iter 1 --out out
printf '[model]\nname = "navigation-uniform"\n[model.parameters]\nrel_tol = 1e-300\n' > builtin-tol.toml
expect 3 "'rel_tol' of problem 'navigation-uniform' is 1e-300, outside its range" \
  solve --problem-file builtin-tol.toml --max-iter 1 --out out
expect 3 "wisdom file '/dev/zero' is not a regular file" solve --problem-file base.toml \
  --wisdom /dev/zero --out out
mkfifo wisdom.fifo
expect 3 "wisdom file 'wisdom.fifo' is not a regular file" solve --problem-file base.toml \
  --wisdom wisdom.fifo --out out
expect 2 "reference = 536870913: .* more than the 2147483647 states" study consistency \
  --problem car-on-hill --grids 3:99999999 --out out/s.json
expect 6 "900000000 starts" study consistency --problem car-on-hill --starts 30000 --out out/s.json
expect 2 "--starts: Value -1 not in range" study consistency --problem car-on-hill --starts -1 \
  --out out/s.json
expect 2 "--eval-points: Value -1 not in range" study consistency --problem car-on-hill \
  --eval-points -1 --out out/s.json
if [ -z "${ASAN_OPTIONS:-}${TSAN_OPTIONS:-}" ]; then  # limit()'s 2 GiB address space, so 6, not bad_alloc
  expect 6 "more than the .* GiB of memory available" solve --problem navigation-uniform \
    --grid 100,100,21,21 --max-iter 1 --out out
fi
expect 2 "at most 10000000 are simulated" simulate --solution capped --x0=0,0 --seconds 1e9 \
  --out out/t.csv

# The studies refuse what evaluate refuses: one file as both outputs, a non-finite precision.
expect 2 "is the --out file too" study consistency --problem car-on-hill \
  --grids 5:9 --out out/s.json --csv out/s.json
expect 2 "--epsilon inf must be a positive number" study consistency --problem car-on-hill \
  --grids 5:9 --epsilon inf --out out/s.json

# Predicates NaN at some state, whatever their text: refused with the state and the expression.
for test in '0/0 + 0*x' 'sqrt(x)' 'x > 0.5 ? 0/0 : 0'; do
  sed "s|^reward = |terminal = \"$test\"\nreward = |" base.toml > nan-test.toml
  expect 3 "terminal = .* is NaN at the state \\[" solve --problem-file nan-test.toml --out out
done

# Writers checked to the end: a .mat cut short by a file-size limit (as by a full disk) is caught
# when read back, exit 5, and no solution is left.
cases=$((cases + 1))
status=0
(trap '' XFSZ; ulimit -f 80; "$fuzzyq" -q solve --problem navigation-uniform --variant parallel,serial \
  --mat --out out >/dev/null 2>stderr.txt) || status=$?
[ "$status" -eq 5 ] || fail "case $cases: a cut .mat exits $status, not 5: $(tail -1 stderr.txt)"
grep -q "reading it back" stderr.txt || fail "case $cases: $(tail -1 stderr.txt)"
if [ -d out ] && [ -n "$(ls -A out)" ]; then fail "case $cases left output behind: $(ls out)"; fi

# Values re-signed after an edit (FNV-1a is documented: tests/probe/resign.py is the adversary's
# tool): the checksums pass, and what recomputes them refuses.
resign="$python $here/resign.py"
"$fuzzyq" -q solve --problem navigation-uniform --variant parallel,serial --save-table \
  --out signed >/dev/null
cp -r signed signed-gamma
"$python" - <<'PY'
import json
d = json.load(open("signed-gamma/results.json")); d["variants"]["serial"]["options"]["gamma"] = 0.5
json.dump(d, open("signed-gamma/results.json", "w"))
PY
$resign json signed-gamma/results.json
expect 3 "serial theta is not within its recorded bound .*gamma = 0.5" evaluate \
  --solution signed-gamma --out out/e.json
expect 3 "serial theta is not within its recorded bound" verify --solution signed-gamma
cp -r signed signed-theta
"$python" - <<'PY'
import numpy as np
t = np.load("signed-theta/theta-parallel.npy"); t[100] += 5.0; np.save("signed-theta/theta-parallel.npy", t)
PY
$resign theta signed-theta parallel
expect 3 "parallel theta is not within its recorded bound" verify --solution signed-theta
cp -r signed signed-table
"$python" - <<'PY'
import json, numpy as np
d = json.load(open("signed-table/table/table.json"))
r = np.load("signed-table/table/" + d["files"]["reward"]); r[4000] += 0.25
np.save("signed-table/table/" + d["files"]["reward"], r)
PY
$resign table signed-table/table
expect 3 "row 4000 .* is not the model's: its reward" verify --solution signed-table
expect 3 "row 4000 .* is not the model's: its reward" solve --problem navigation-uniform \
  --table signed-table/table --variant parallel --out out
"$fuzzyq" -q solve --problem navigation-uniform --variant parallel,serial --max-iter 30 \
  --checkpoint signed-ck --out signed-capped >/dev/null 2>&1
"$python" - <<'PY'
import json
d = json.load(open("signed-ck/checkpoint.json")); d["variants"]["parallel"]["deltas"][-1] = 0.001
json.dump(d, open("signed-ck/checkpoint.json", "w"))
PY
$resign json signed-ck/checkpoint.json
expect 3 "claims to be finished after 30 sweeps is not within its recorded bound" solve \
  --problem navigation-uniform --variant parallel,serial --resume signed-ck --out out
"$fuzzyq" -q verify --solution signed >/dev/null || fail "the unedited solution does not verify"

# Smaller ones, and a valid input once refused: the coarse grid's span solve with no --bound.
"$fuzzyq" -q solve --grid 17,17,5,5 --warm-grid 9,9,3,3 --warm-variant parallel --out warm-span \
  >/dev/null || fail "--warm-variant parallel without --bound is refused"

expect 2 "more than the problem's 5" solve --problem-file base.toml --warm-grid 41,41 --out out
expect 2 "are one directory" solve --problem-file base.toml --checkpoint out --out out
expect 2 "'gif' is not one of" plot --solution capped --formats gif --out out
# Four writers of one --out at once: each exits 0 with its output complete, the last one's stays
# (a table that loads), and no temporary is left beside it.
cases=$((cases + 1))
pids=()
for k in 1 2 3 4; do
  "$fuzzyq" -q compile --problem-file base.toml --out racing 2>"racing-$k.txt" & pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid" || fail "case $cases: a writer of one --out failed: $(cat racing-*.txt)"; done
"$fuzzyq" -q solve --problem-file base.toml --table racing --variant parallel --out raced >/dev/null \
  || fail "case $cases: the table the writers left does not load"
if ls -a | grep -q "fuzzyq-tmp"; then fail "case $cases left a temporary: $(ls -a)"; fi
echo "PASS: $cases probe cases, each within 30 s and with its status"
