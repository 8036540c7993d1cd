#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of the fuzzyq command line, one case per ctest test:
#   cli_test.sh CASE FUZZYQ PYTHON WORKDIR
# A bad-argument case passes when fuzzyq exits non-zero, prints a message naming the bad value, and
# leaves no output file behind.
set -euo pipefail
case_name=$1 fuzzyq=$2 python=$3 work=$4
problems=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../problems" && pwd)
rm -rf "$work"
mkdir -p "$work"
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_error REGEX ARGS...: non-zero exit, REGEX on stderr, nothing written to out/.
expect_error() {
  local regex=$1
  shift
  local status=0
  "$fuzzyq" "$@" >stdout.txt 2>stderr.txt || status=$?
  cat stderr.txt
  [ "$status" -ne 0 ] || fail "exit status 0 for: $*"
  grep -Eq -- "$regex" stderr.txt || fail "stderr does not match /$regex/"
  if [ -d out ] && [ -n "$(ls -A out)" ]; then fail "output left behind: $(ls out)"; fi
}

# expect_status STATUS REGEX ARGS...: exactly that exit status, REGEX on stderr, nothing written
# to out/.
expect_status() {
  local want=$1 regex=$2
  shift 2
  local status=0
  "$fuzzyq" "$@" >/dev/null 2>stderr.txt || status=$?
  [ "$status" -eq "$want" ] || fail "exit $status, not $want, for: $* ($(cat stderr.txt))"
  grep -Eq -- "$regex" stderr.txt || fail "stderr does not match /$regex/: $(cat stderr.txt)"
  if [ -d out ] && [ -n "$(ls -A out)" ]; then fail "output left behind: $(ls out)"; fi
}

# wait_for FILE PID: until FILE exists, or fail when PID ends first or after 120 s.
wait_for() {
  local file=$1 pid=$2 n=0
  until [ -e "$file" ]; do
    kill -0 "$pid" 2>/dev/null || fail "the process ended before $file appeared"
    n=$((n + 1))
    [ "$n" -lt 12000 ] || fail "$file did not appear in 120 s"
    sleep 0.01
  done
}

solve_small() {
  "$fuzzyq" --quiet solve --problem navigation-uniform --variant both --out solved >/dev/null
}

case "$case_name" in
  solve_outputs)
    "$fuzzyq" solve --out out | tee table.txt
    grep -Eq '^iterations +343 +339$' table.txt || fail "table lacks 'iterations 343 339'"
    "$python" - <<'PY'
import json, numpy as np
doc = json.load(open("out/results.json"))
for key in ["problem", "gamma", "delta", "max_iter", "centers", "actions", "theta_rows", "theta_cols", "variants"]:
    assert key in doc, key
assert doc["problem"] == "navigation-uniform"
assert [len(c) for c in doc["centers"]] == [9, 9, 3, 3]
assert len(doc["actions"]) == 9 and doc["actions"][1] == [-1, 0]
for name, iters in [("parallel", 343), ("serial", 339)]:
    v = doc["variants"][name]
    assert v["iterations"] == iters, (name, v["iterations"])
    assert v["converged"] and v["stop_reason"] == "converged"
    assert len(v["deltas"]) == iters and v["final_delta"] <= 0.01
    assert abs(v["bound"] - 0.98 * v["final_delta"] / 0.02) < 1e-9
    for key in ["seconds", "threads"]:
        assert key in v, key
    theta = np.load("out/" + v["theta_file"])
    assert theta.shape == (729, 9) and theta.dtype == np.float64, theta.shape
    assert theta.flags["C_CONTIGUOUS"]
    # The goal center (0, 0, 0, 0) is row ((4 * 9 + 4) * 3 + 1) * 3 + 1; with u = (0, 0), column 4,
    # it stays put and collects 10 every step: after tau parallel sweeps its value is
    # 10 (1 - gamma^tau) / (1 - gamma), the largest of the table.
    goal = theta[((4 * 9 + 4) * 3 + 1) * 3 + 1, 4]
    # (Gauss-Seidel order lets other entries run ahead of it, so this holds for parallel only.)
    if name == "parallel":
        assert abs(goal - 10 * (1 - 0.98 ** iters) / 0.02) < 1e-9, goal
        assert goal == theta.max(), (goal, theta.max())
print("results.json and .npy files parse")
PY
    ! ls out | grep -q tmp || fail "temporary file left in out/"
    ;;
  bad_problem)
    expect_error "unknown problem 'nowhere'" solve --problem nowhere --out out ;;
  bad_gamma_high)
    expect_error "gamma = 1.5 is outside \[0, 1\)" solve --gamma 1.5 --out out ;;
  bad_gamma_negative)
    expect_error "gamma = -0.2 is outside" solve --gamma -0.2 --out out ;;
  bad_delta)
    expect_error "delta = 0 must be a positive number" solve --delta 0 --out out ;;
  bad_variant)
    expect_error "--variant 'fast'" solve --variant fast --out out ;;
  bad_flag)
    # An unknown option is bad usage: status 2 exactly, the option named. -q is taken after the
    # subcommand too.
    status=0
    "$fuzzyq" solve --no-such-flag --out out 2>stderr.txt || status=$?
    [ "$status" -eq 2 ] || fail "unknown option exits $status, not 2"
    grep -q -- "--no-such-flag" stderr.txt || fail "stderr does not name --no-such-flag"
    "$fuzzyq" solve -q --variant parallel --out quiet >stdout.txt
    [ -f quiet/results.json ] || fail "solve -q wrote no results" ;;
  bad_theta_missing)
    expect_error "cannot open 'nothing.npy'" simulate --theta nothing.npy --x0 1,1,0,0 --out out/t.csv ;;
  bad_theta_shape)
    solve_small
    expect_error "has shape \(729, 9\) but problem 'navigation-varying' needs \(1404, 9\)" \
      simulate --problem navigation-varying --theta solved/theta-serial.npy --x0 1,1,0,0 --out out/t.csv ;;
  bad_theta_corrupt)
    printf 'not numpy' > corrupt.npy
    expect_error "corrupt.npy' is not a usable .npy file" \
      simulate --theta corrupt.npy --x0 1,1,0,0 --out out/t.csv ;;
  bad_x0_text)
    solve_small
    expect_error "--x0 '1,one,0,0': component 2" \
      simulate --theta solved/theta-serial.npy --x0 1,one,0,0 --out out/t.csv ;;
  bad_x0_count)
    solve_small
    expect_error "--x0 '1,1,0' has 3 components; 4 are needed" \
      simulate --theta solved/theta-serial.npy --x0 1,1,0 --out out/t.csv ;;
  simulate_outputs)
    solve_small
    mkdir -p out
    "$fuzzyq" simulate --theta solved/theta-serial.npy --x0=-4,-4,0,0 --x0 3,2,0,0 --policy interpolated \
      --seconds 15 --out out/runs.csv
    "$python" - <<'PY'
import csv
rows = list(csv.DictReader(open("out/runs.csv")))
assert list(rows[0].keys()) == ["run", "step", "time", "cx", "cy", "vx", "vy", "ux", "uy", "reward"]
for run in ("0", "1"):
    r = [row for row in rows if row["run"] == run]
    assert len(r) == 76, len(r)            # 75 steps of 0.2 s and the final state
    last = r[-1]
    assert all(abs(float(last[k])) <= 0.1 for k in ("cx", "cy", "vx", "vy")), last
    assert last["ux"] == "" and last["reward"] == ""
print("trajectories reach the goal")
PY
    ;;
  evaluate_outputs)
    solve_small
    "$fuzzyq" evaluate --solution solved --starts-grid 3,3,1,1 --out out/eval.json --csv out/eval.csv | tee table.txt
    grep -Eq '^interpolated +9 ' table.txt || fail "no interpolated row in the summary"
    "$python" - <<'PY'
import csv, json
doc = json.load(open("out/eval.json"))
for kind in ("crisp", "interpolated"):
    ev = doc["policies"][kind]
    assert len(ev["starts"]) == 9 and ev["horizon_steps"] == 536, ev["horizon_steps"]
    s = ev["summary"]
    assert s["min_return"] <= s["mean_return"] <= s["max_return"]
assert doc["policies"]["interpolated"]["summary"]["fraction_reaching_goal"] == 1.0
rows = list(csv.DictReader(open("out/eval.csv")))
assert len(rows) == 18 and rows[0]["policy"] == "crisp"
print("evaluation JSON and CSV parse")
PY
    # Both files or neither: an unwritable --csv is found before the work, and the old pair stays.
    mv out ev && cp ev/eval.json old.json
    expect_status 5 "--csv '/proc/eval.csv': cannot write" evaluate --solution solved \
      --starts-grid 3,3,1,1 --out out/new.json --csv /proc/eval.csv
    expect_status 2 "--csv 'ev/eval.json' is the --out file too" evaluate --solution solved \
      --out ev/eval.json --csv ev/eval.json
    cmp -s old.json ev/eval.json || fail "a refused evaluation changed the old output"
    # A start grid too large is refused for memory before it is built.
    expect_status 6 "more than 1.8e19 \(the grid.s product overflows\) starts x 2 policies" evaluate --solution solved \
      --starts-grid 100000,100000,100000,100000 --out out/new.json
    expect_status 6 "more than --max-memory 1M" evaluate --solution solved \
      --starts-grid 40,40,5,5 --max-memory 1M --out out/new.json
    [ ! -e out/new.json ] || fail "a refused evaluation wrote out/new.json"
    ;;
  study_consistency)
    mkdir -p st
    "$fuzzyq" study consistency --problem dc-motor --grids 5:9 --reference 33 --eval-points 11 \
      --starts 3 --out st/c.json --csv st/c.csv | tee table.txt
    grep -q "reference 33 centres per dimension" table.txt || fail "no reference line"
    "$python" - <<'PY'
import csv, json
d = json.load(open("st/c.json"))
assert [g["centers"] for g in d["grids"]] == [5, 9], d["grids"]
assert d["reference"]["centers"] == 33 and d["reference"]["coarse_centers"] == 17
for g in d["grids"]:
    assert 0 < g["q_error_mean"] <= g["q_error_max"] <= g["a_priori_bound"] + 2 * d["reference"]["error"]
    assert len(g["q_error_max_per_action"]) == len(d["actions"]) == 5
    assert max(g["q_error_max_per_action"]) == g["q_error_max"]
assert d["rates"]["q_error_max"] is not None
assert len(list(csv.DictReader(open("st/c.csv")))) == 2
print("consistency JSON and CSV parse")
PY
    # The 9 x 9 grid is a solve warm-started from the 5 x 5 one, to the study's bound: the same
    # sweeps and the same returns as separate solve and evaluate runs.
    bound=$("$python" -c "import json; print(repr(json.load(open('st/c.json'))['solve_bound']))")
    "$fuzzyq" -q solve --problem dc-motor --grid 9,9 --warm-grid 5,5 --variant serial \
      --bound "$bound" --out st/s9 >/dev/null
    "$fuzzyq" -q evaluate --solution st/s9 --starts-grid 3,3 --out st/e9.json >/dev/null
    "$python" - <<'PY'
import json
d = json.load(open("st/c.json"))
g = d["grids"][1]
s = json.load(open("st/s9/results.json"))["variants"]["serial"]
e = json.load(open("st/e9.json"))["policies"]
assert s["iterations"] == g["sweeps"], (s["iterations"], g["sweeps"])
for kind in ("crisp", "interpolated"):
    starts = e[kind]["starts"]
    assert e[kind]["horizon_steps"] == d["return_horizon"]
    mean = sum(x["return"] for x in starts) / len(starts)
    want = g["return_gap"][kind]["mean_return"]
    assert abs(mean - want) <= 1e-9 * max(1.0, abs(want)), (kind, mean, want)
print("the study's grid is a separate solve's and its returns a separate evaluation's")
PY
    "$python" "$problems/../tools/plot_study.py" st/c.json --out st/c.png >/dev/null
    [ -s st/c.png ] || fail "plot_study.py drew nothing"
    expect_status 2 "grids must be increasing" study consistency --problem dc-motor --grids 9,5 \
      --out out/bad.json
    expect_status 2 "reference = 9" study consistency --problem dc-motor --grids 3,5 --reference 9 \
      --out out/bad.json
    # Colliding outputs and a non-finite precision are refused before any work, as evaluate
    # refuses them.
    expect_status 2 "--csv 'out/bad.json' is the --out file too" study consistency \
      --problem dc-motor --grids 3,5 --out out/bad.json --csv out/bad.json
    expect_status 2 "--epsilon inf must be a positive number" study consistency \
      --problem dc-motor --grids 3,5 --epsilon inf --out out/bad.json
    expect_status 2 "--epsilon inf must be a positive number" evaluate --problem dc-motor \
      --theta st/s9/theta-serial.npy --epsilon inf --out out/bad.json
    [ ! -e out/bad.json ] || fail "a refused study wrote its output"
    ;;
  study_refine)
    mkdir -p st
    "$fuzzyq" study refine --problem dc-motor --target 20 --max-states 400 --reference 65 \
      --eval-points 21 --out st/r.json --csv st/r.csv | tee table.txt
    grep -q "^refined: " table.txt || fail "no summary line"
    "$python" - <<'PY' > st/grids.txt
import csv, json
d = json.load(open("st/r.json"))
rounds, uniform = d["rounds"], d["uniform"]
assert d["study"] == "refine" and d["target"] == 20 and len(rounds) >= 2, d
for a, b in zip(rounds, rounds[1:]):
    assert all(y >= x for x, y in zip(a["centers"], b["centers"])), (a, b)  # centres only added
    assert b["states"] > a["states"]
for r in rounds:
    assert r["states"] <= 400 and r["q_error_mean"] <= r["q_error_max"]
    assert r["estimate"] == r["residual"] / (1 - d["gamma"])
assert [len(c) for c in d["refined_centers"]] == rounds[-1]["centers"]
assert [u["centers"] for u in uniform] == sorted(u["centers"] for u in uniform)
assert len(list(csv.DictReader(open("st/r.csv")))) == len(rounds) + len(uniform)
# The first round and each uniform grid are solves from zero: the grid, its sweeps.
print(rounds[0]["centers"][0], rounds[0]["sweeps"])
for u in uniform[:: max(1, len(uniform) // 3)]:
    print(u["centers"], u["sweeps"])
PY
    while read -r n sweeps; do
      "$fuzzyq" -q solve --problem dc-motor --grid "$n,$n" --variant serial --bound 0.2 \
        --out "st/u$n" >/dev/null
      "$python" -c "import json,sys; v = json.load(open('st/u$n/results.json'))['variants']['serial']; \
sys.exit(0 if v['iterations'] == $sweeps else 'grid $n: solve took %d sweeps, the study %d' % (v['iterations'], $sweeps))" \
        || fail "study refine and solve disagree on grid $n"
    done < st/grids.txt
    expect_status 2 "target = 0" study refine --problem dc-motor --target 0 --out out/bad.json
    expect_status 2 "--start" study refine --problem dc-motor --target 1 --start 2 --out out/bad.json
    expect_status 2 "max_states = 10" study refine --problem dc-motor --target 1 --max-states 10 \
      --out out/bad.json
    [ ! -e out/bad.json ] || fail "a refused refinement wrote its output"
    ;;
  plot_outputs)
    solve_small
    "$fuzzyq" --quiet plot --solution solved --out figs --samples 9
    for f in partition policy trajectories convergence; do
      for ext in png svg; do
        [ -s "figs/$f.$ext" ] || fail "figs/$f.$ext is missing or empty"
      done
    done
    head -c 8 figs/policy.png | od -c | grep -q 'P   N   G' || fail "policy.png is not a PNG"
    grep -q '<svg' figs/policy.svg || fail "policy.svg is not an SVG"
    # The figures are one artifact: a drawing that fails halfway leaves the old figures whole and
    # no temporary behind.
    cp figs/policy.png old.png
    printf 'import sys, os\nif sys.argv[1:] == ["--check"]: sys.exit(0)\nopen(os.path.join(sys.argv[2], "policy.png"), "w").write("half")\nsys.exit(3)\n' > broken.py
    status=0
    "$fuzzyq" --quiet plot --solution solved --out figs --script broken.py 2>/dev/null || status=$?
    [ "$status" -ne 0 ] || fail "a failed drawing exits 0"
    cmp -s old.png figs/policy.png || fail "a failed drawing changed the old figures"
    [ -z "$(ls -A . | grep fuzzyq-tmp)" ] || fail "a temporary survived: $(ls -A .)"
    mkdir mine && echo keep > mine/notes.txt
    expect_status 3 "not a previous output" plot --solution solved --out mine
    expect_status 6 "more than --max-memory 1M" plot --solution solved --samples 1000 \
      --max-memory 1M --out out
    # Another slice of the 4-D problem, by names and by indices; a bad axis is named.
    "$fuzzyq" --quiet plot --solution solved --out slice --axes vx,vy --at 1,-1,0,0 --samples 11 \
      --formats png
    "$python" -c "import json; s = json.load(open('slice/plot-data.json'))['slice']; assert (s['x_axis'], s['y_axis'], s['at']) == (2, 3, [1, -1, 0, 0]), s"
    expect_status 2 "--axes: 'speed' is not a state component" plot --solution solved --axes 0,speed \
      --out out
    expect_status 2 "--formats 'png,gif': 'gif' is not one of png, svg, pdf" plot --solution solved \
      --formats png,gif --out out
    # An interpreter that is missing, or lacks numpy, is named with what it lacks; nothing drawn.
    expect_error "cannot run the Python interpreter 'no-such-python'" plot --solution solved \
      --python no-such-python --out out
    mkdir shadow && echo 'raise ImportError("hidden for the test")' > shadow/numpy.py
    printf '#!/bin/sh\nPYTHONPATH=%s/shadow exec %s "$@"\n' "$PWD" "$python" > nonumpy && chmod +x nonumpy
    expect_error "lacks numpy .*apt install python3-numpy" plot --solution solved \
      --python ./nonumpy --out out
    ;;
  bad_solution)
    solve_small
    sed -i 's/"format_version": 3/"format_version": 99/' solved/results.json
    expect_error "format_version 99 is not supported" evaluate --solution solved --out out/e.json ;;
  bad_solution_mismatch)
    solve_small
    /usr/bin/python3 - <<'PY'
import json
d = json.load(open("solved/results.json")); d["centers"][0][1] = -2.5
json.dump(d, open("solved/results.json", "w"))
PY
    # An edited value is never believed: the checksum over results.json refuses it, exit 3.
    expect_status 3 "does not match its checksum content_fnv1a: the file was edited" \
      simulate --solution solved --x0 1,1,0,0 --out out/t.csv
    # Nor a theta file swapped with another variant's.
    solve_small
    cp solved/theta-parallel.npy solved/theta-serial.npy
    expect_status 3 "theta-serial.npy' does not match its checksum theta_fnv1a" \
      simulate --solution solved --x0 1,1,0,0 --out out/t.csv ;;
  table_reuse)
    "$fuzzyq" --quiet solve --save-table --out first >/dev/null
    "$fuzzyq" --quiet solve --table first/table --gamma 0.95 --out second | tee table.txt
    grep -Eq '^iterations +136 +132$' table.txt || fail "re-solve at gamma 0.95 changed"
    expect_error "its model name is \"navigation-uniform\", but problem 'navigation-varying' has" \
      solve --problem navigation-varying --table first/table --out out ;;
  problem_file_commands)
    # A problem file through every command, and its solution solved again from results.json alone.
    "$fuzzyq" --quiet solve --problem-file "$problems/car-on-hill.toml" --out car | tee table.txt
    grep -Eq '^iterations +46 +32$' table.txt || fail "car-on-hill counts changed"
    "$fuzzyq" --quiet evaluate --solution car --starts-grid 3,3 --out car/eval.json
    "$fuzzyq" --quiet simulate --solution car --x0=-0.5,0 --out car/run.csv
    "$fuzzyq" --quiet plot --solution car --formats png --out car/figs
    "$fuzzyq" --quiet compile --problem-file "$problems/car-on-hill.toml" --out car-table
    "$fuzzyq" --quiet solve --problem-file car/results.json --table car-table --out again >/dev/null
    cmp car/theta-serial.npy again/theta-serial.npy || fail "re-solving from results.json changed theta"
    "$python" - <<'PY'
import csv, json
doc = json.load(open("car/results.json"))
assert doc["model"]["name"] == "car-on-hill" and "[model]" in doc["problem_file"]
ev = json.load(open("car/eval.json"))["policies"]["crisp"]["summary"]
assert ev["has_goal"] and 0 < ev["fraction_reaching_goal"] <= 1, ev
rows = list(csv.DictReader(open("car/run.csv")))
assert list(rows[0].keys()) == ["run", "step", "time", "position", "speed", "force", "reward"]
assert float(rows[-1]["position"]) > 1.0, rows[-1]   # the car left on the right
assert float(rows[-2]["reward"]) == 1.0
PY
    [ -s car/figs/policy.png ] || fail "no policy figure"
    ;;
  one_state_model)
    # A map model of one state, written in a file: solved, evaluated against its goal, drawn.
    cp "$problems/../tests/data/walk.toml" walk.toml
    "$fuzzyq" --quiet solve --problem-file walk.toml --gamma 0.9 --out walk >/dev/null
    "$fuzzyq" --quiet evaluate --solution walk --starts-grid 5 --out walk/eval.json >/dev/null
    "$fuzzyq" --quiet plot --solution walk --formats png --out walk/figs
    "$python" - <<'PY'
import json, numpy as np
theta = np.load("walk/theta-serial.npy")
# From x = 2, stepping right leaves at once for +1; from -2, stepping left for -1.
assert theta[4, 1] == 1.0 and theta[0, 0] == -1.0, theta
s = json.load(open("walk/eval.json"))["policies"]["crisp"]["summary"]
assert s["fraction_reaching_goal"] == 1.0 and s["fraction_terminated"] == 1.0, s
PY
    [ -s walk/figs/policy.png ] || fail "no policy figure for a one-state model" ;;
  faster_variants)
    # The self variants, a stop on the certified error, and warm starts.
    "$fuzzyq" --quiet solve --variant all --bound 0.49 --out all | tee table.txt
    grep -Eq '^iterations +343 +339 +106 +62 +339 +65$' table.txt || fail "counts of the six variants changed"
    "$fuzzyq" --quiet solve --variant parallel-self --grid 13,13,5,5 --warm-grid 7,7,3,3 --out warm \
      | tee warm.txt
    grep -q '^warm start seconds' warm.txt || fail "no warm start reported"
    "$fuzzyq" --quiet solve --variant serial --grid 13,13,5,5 --warm-start warm --out warm2 >/dev/null
    # --warm-variant: the coarse solve by another variant (parallel: under the span certificate),
    # the same start as solving it first and giving it to --warm-start.
    "$fuzzyq" --quiet solve --variant block-gs-self --serial-order value --grid 13,13,5,5 \
      --warm-grid 7,7,3,3 --warm-variant parallel --bound 0.49 --out warm3 >/dev/null
    "$fuzzyq" --quiet solve --variant parallel --certificate span --grid 7,7,3,3 --bound 0.49 \
      --out coarse >/dev/null
    "$fuzzyq" --quiet solve --variant block-gs-self --serial-order value --grid 13,13,5,5 \
      --warm-start coarse --bound 0.49 --out warm4 >/dev/null
    cmp warm3/theta-block-gs-self.npy warm4/theta-block-gs-self.npy ||
      fail "--warm-variant parallel is not the span-certified coarse solve's start"
    # A span-certified parallel solve from a Gauss-Seidel coarse solve: the coarse one on the
    # contraction bound (the span certificate is the parallel variant's).
    "$fuzzyq" --quiet solve --variant parallel --certificate span --grid 13,13,5,5 --bound 0.49 \
      --warm-grid 7,7,3,3 --warm-variant serial-self --out warm5 >/dev/null ||
      fail "a span solve from a serial-self coarse solve failed"
    # A fine solve on delta: the span-certified coarse solve stops on the bound its delta amounts
    # to.
    "$fuzzyq" --quiet solve --variant parallel --grid 13,13,5,5 --warm-grid 7,7,3,3 \
      --warm-variant parallel --out warm6 >/dev/null || fail "--warm-variant parallel on delta"
    "$python" -c "
import json; w = json.load(open('warm6/results.json'))['warm_start']['parallel']
assert w['certificate'] == 'span' and w['iterations'] > 0, w" || fail "no span coarse solve"
    expect_status 2 "--warm-variant 'parallel' names the variant of --warm-grid's coarse solve" \
      solve --warm-variant parallel --out out
    expect_status 2 "--warm-variant 'both' names 2 variants" \
      solve --warm-grid 7,7,3,3 --warm-variant both --out out
    "$python" - <<'PY'
import json, numpy as np
doc = json.load(open("all/results.json"))
for name in ["parallel", "serial", "parallel-self", "serial-self", "block-gs", "block-gs-self"]:
    v = doc["variants"][name]
    assert v["options"]["bound"] == 0.49 and v["bound"] <= 0.49, (name, v["bound"])
    assert np.load("all/" + v["theta_file"]).shape == (729, 9)
# Every variant is within its bound of every other's fixed point.
a, b = np.load("all/theta-parallel.npy"), np.load("all/theta-serial-self.npy")
assert abs(a - b).max() <= doc["variants"]["parallel"]["bound"] + doc["variants"]["serial-self"]["bound"]
w = json.load(open("warm/results.json"))["warm_start"]["parallel-self"]
assert w["grid"] == "7,7,3,3" and w["iterations"] > 0, w
w2 = json.load(open("warm2/results.json"))["warm_start"]["serial"]
assert w2["solution"] == "warm" and w2["variant"] == "parallel-self", w2
assert w["variant"] == "parallel-self" and w["certificate"] == "contraction", w
w3 = json.load(open("warm3/results.json"))["warm_start"]["block-gs-self"]
c = json.load(open("coarse/results.json"))["variants"]["parallel"]
assert w3["variant"] == "parallel" and w3["certificate"] == "span", w3
assert w3["iterations"] == c["iterations"], (w3, c["iterations"])
w5 = json.load(open("warm5/results.json"))["warm_start"]["parallel"]
assert w5["variant"] == "serial-self" and w5["certificate"] == "contraction", w5
PY
    # The span certificate: 201 sweeps instead of 343, recorded with its range and shift, theta the
    # interval's midpoint; a resume of its finished checkpoint is the same solve, bit for bit.
    "$fuzzyq" --quiet solve --variant parallel --bound 0.49 --certificate span --checkpoint ck-span \
      --out span | tee span.txt
    grep -Eq '^iterations +201$' span.txt || fail "the span certificate's count changed"
    "$fuzzyq" --quiet solve --variant parallel --bound 0.49 --certificate span --resume ck-span \
      --out span-resumed >/dev/null
    cmp span/theta-parallel.npy span-resumed/theta-parallel.npy || fail "a resumed span solve differs"
    "$python" - <<'PY'
import json, numpy as np
v = json.load(open("span/results.json"))["variants"]["parallel"]
assert v["options"]["certificate"] == "span" and v["bound"] <= 0.49, v["bound"]
s = v["span"]
f = 0.98 / 0.02
assert s["change_low"] <= s["change_high"] and not s["terminal_rows"], s
assert abs(v["bound"] - f * (s["change_high"] - s["change_low"]) / 2) < 1e-12, (v["bound"], s)
assert abs(s["shift"] - f * (s["change_high"] + s["change_low"]) / 2) < 1e-12, s
# Within its bound of the fixed point the other variants reach.
a, b = np.load("span/theta-parallel.npy"), np.load("all/theta-serial-self.npy")
assert abs(a - b).max() <= v["bound"] + json.load(open("all/results.json"))["variants"]["serial-self"]["bound"]
PY
    expect_status 2 "--certificate span holds for the parallel variant only .* asks for serial" \
      solve --variant both --bound 0.49 --certificate span --out out
    expect_status 2 "--certificate: certificate = span certifies a bound: give bound > 0" \
      solve --variant parallel --certificate span --out out
    expect_status 3 "it was solved with certificate = \"span\", this solve asks \"contraction\"" \
      solve --variant parallel --bound 0.49 --resume ck-span --out out
    expect_error "--variant 'parallel,fast': 'fast' is not one of" solve --variant parallel,fast --out out
    expect_error "bound = -1 must be a finite number" solve --bound -1 --out out
    expect_error "--warm-start 'warm' is a solution of model 'navigation-uniform', not of this problem's 'car-on-hill'" \
      solve --problem car-on-hill --warm-start warm --out out ;;
  solve_plan)
    # A bound with no variant named: the plan's route, recorded with its reasons; the same route
    # written out as flags gives the same bits, and solving the recorded problem again replans it.
    "$fuzzyq" --quiet solve --bound 0.49 --threads 2 --out small >/dev/null
    "$fuzzyq" --quiet solve --bound 0.49 --threads 2 --grid 17,17,5,5 --out fine >/dev/null
    "$fuzzyq" --quiet solve --bound 0.49 --threads 2 --grid 17,17,5,5 --variant block-gs-self \
      --serial-order value --warm-grid 9,9,3,3 --warm-variant parallel --out flags >/dev/null
    cmp fine/theta-block-gs-self.npy flags/theta-block-gs-self.npy ||
      fail "the planned route is not the same bits as its flags"
    "$fuzzyq" --quiet solve --problem-file fine/results.json --threads 2 --out again >/dev/null
    cmp fine/theta-block-gs-self.npy again/theta-block-gs-self.npy ||
      fail "the recorded problem does not replan the same route"
    # A recorded plan replays: --plan DIR runs the route DIR's results.json records.
    "$fuzzyq" --quiet solve --bound 0.49 --threads 2 --grid 17,17,5,5 --plan fine/results.json \
      --out replay >/dev/null
    cmp fine/theta-block-gs-self.npy replay/theta-block-gs-self.npy ||
      fail "the replayed plan is not the same bits"
    expect_status 2 "--plan 'mesure' is neither a mode \(auto, estimate, measure\) nor a solution" \
      solve --bound 0.49 --plan mesure --out out
    expect_status 2 "--plan 'fine' replays a recorded route.*give no --variant" \
      solve --grid 17,17,5,5 --bound 0.49 --plan fine --variant parallel --out out
    expect_status 3 "--plan 'fine': solve_plan: warm_grid '9,9,3,3' has 4 counts for the problem's 2" \
      solve --problem dc-motor --bound 0.1 --plan fine --out out
    # Named parts are honoured: the span certificate gives the parallel variant; a delta or a
    # named variant runs as named.
    "$fuzzyq" --quiet solve --bound 0.49 --certificate span --out span >/dev/null
    "$fuzzyq" --quiet solve --variant both --delta 0.01 --out paper | tee paper.txt
    grep -Eq '^iterations +343 +339$' paper.txt || fail "the paper's counts changed"
    "$python" - <<'PY'
import json
def plan(d):
    return json.load(open(d + "/results.json"))["solve_plan"]
small, fine, flags, span, paper, replay = (plan(d) for d in ["small", "fine", "flags", "span",
                                                              "paper", "replay"])
assert replay["decided_by"] == "replay" and replay["choices"] == fine["choices"], replay
assert small["decided_by"] == "goal" and small["variants"] == ["block-gs-self"], small
assert small["serial_order"] == "c" and small["warm_grid"] is None, small
assert fine["warm_grid"] == "9,9,3,3" and fine["warm_variant"] == "parallel", fine
assert fine["serial_order"] == "value" and fine["certificate"] == "contraction", fine
assert [c["what"] for c in fine["choices"]] == ["variants", "certificate", "warm_grid",
                                                 "serial_order"], fine
assert all(c["why"] for c in fine["choices"]), fine
assert flags["decided_by"] == "request", flags
assert span["variants"] == ["parallel"] and span["certificate"] == "span", span
assert paper["decided_by"] == "request" and paper["variants"] == ["parallel", "serial"], paper
doc = json.load(open("fine/results.json"))
v = doc["variants"]["block-gs-self"]
assert v["converged"] and v["bound"] <= 0.49, v["bound"]
assert "block-gs-self" in doc["warm_start"], doc.get("warm_start")
# What was named is what the solution records, so that solving it again plans again.
assert "variant" not in doc["problem_file"], doc["problem_file"]
PY
    ;;
  bad_problem_file)
    # A mistake in a file: exit 3 (invalid input), the file, line, key and value named, nothing
    # written.
    sed 's/values = \[-4, 4\]/values = [-4, "four"]/' "$problems/car-on-hill.toml" > bad.toml
    expect_error "problem file 'bad.toml', line [0-9]+: action\[0\]\.values\[1\]: expected a number, got 'four'" \
      solve --problem-file bad.toml --out out
    status=0
    "$fuzzyq" solve --problem-file bad.toml --out out 2>/dev/null || status=$?
    [ "$status" -eq 3 ] || fail "a bad problem file exits $status, not 3"
    expect_error "cannot open problem file 'missing.toml'" solve --problem-file missing.toml --out out
    expect_error "excludes --problem|--problem-file excludes" \
      solve --problem car-on-hill --problem-file "$problems/car-on-hill.toml" --out out ;;
  exit_statuses)
    # Each kind of failure has its own status (README): 2 bad usage, 3 invalid input, 4 numerical
    # failure, 5 I/O; each names the value, and none leaves output behind.
    expect_status 2 "threads = 5000 is outside 0 to 1024" solve --threads 5000 --out out
    expect_status 2 "--grid is empty" solve --grid '' --out out
    expect_status 2 "is the root directory" solve --out /
    expect_status 2 "--gamma nan is outside" simulate --problem navigation-uniform --gamma nan \
      --theta missing.npy --x0=0,0,0,0
    solve_small
    "$python" -c "
import numpy as np
t = np.load('solved/theta-serial.npy'); t[3, 4] = np.nan; np.save('nan.npy', t)"
    expect_status 3 "entry \(3, 4\) is nan" evaluate --problem navigation-uniform --theta nan.npy
    expect_status 2 "--gamma nan is outside" evaluate --problem navigation-uniform \
      --theta solved/theta-serial.npy --gamma nan
    expect_status 2 "need a horizon of" evaluate --problem navigation-uniform \
      --theta solved/theta-serial.npy --gamma 0.9999999
    "$fuzzyq" --quiet compile --layout csr --out table
    "$python" -c "
import numpy as np
w = np.load('table/weight.npy'); np.save('table/weight.npy', 2 * w)"
    expect_status 3 "array .weight. does not match its checksum" solve --table table --out out
    cp "$problems/../tests/data/walk.toml" walk.toml
    sed 's/^reward = .*/reward = "1e308"/; s/^max_abs_reward = 1/max_abs_reward = 1e308/' walk.toml \
      > huge.toml
    expect_status 4 "theta is no longer finite" solve --problem-file huge.toml --variant parallel \
      --out out
    expect_status 5 "fuzzyq-out" solve --out /proc/fuzzyq-out
    # 6: refused for memory before anything large is allocated.
    expect_status 6 "needs about 45.6. GiB .*more than --max-memory 20G" \
      solve --grid 3000,3000,2,2 --max-memory 20G --out out
    expect_status 6 "more than --max-memory 100K" solve --max-memory 100K --out out
    expect_status 2 "--max-memory '12Q' is not a size" solve --max-memory 12Q --out out
    # A solution is replaced as a whole: a parallel solve over a both solution leaves no serial
    # theta behind, and a directory that is not a solution is not replaced.
    "$fuzzyq" --quiet solve --variant parallel --out solved >/dev/null
    [ -e solved/theta-parallel.npy ] && [ ! -e solved/theta-serial.npy ] ||
      fail "the old solution's files survived: $(ls solved)"
    [ -z "$(ls -A . | grep fuzzyq-tmp)" ] || fail "a temporary survived: $(ls -A .)"
    mkdir mine && echo keep > mine/notes.txt
    expect_status 3 "not a previous output" solve --out mine
    [ -e mine/notes.txt ] || fail "a user's directory was replaced" ;;
  checkpoint_resume)
    # A solve capped by --max-iter, then resumed with the default cap, ends bitwise where the
    # uninterrupted solve ends; so does one stopped by SIGINT. Checkpoints of other options or
    # problems are refused.
    "$fuzzyq" --quiet solve --grid 13,13,5,5 --variant parallel,serial --out full >/dev/null
    "$fuzzyq" --quiet solve --grid 13,13,5,5 --variant parallel,serial --max-iter 40 \
      --checkpoint ck --out capped >/dev/null
    "$fuzzyq" --quiet solve --grid 13,13,5,5 --variant parallel,serial --resume ck \
      --out resumed >/dev/null
    "$python" - <<'PY' || fail "the resumed solve differs from the uninterrupted one"
import json, numpy as np
full = json.load(open("full/results.json"))["variants"]
res = json.load(open("resumed/results.json"))["variants"]
for v in ("parallel", "serial"):
    assert (np.load(f"full/theta-{v}.npy") == np.load(f"resumed/theta-{v}.npy")).all(), v
    assert full[v]["deltas"] == res[v]["deltas"] and full[v]["iterations"] == res[v]["iterations"], v
PY
    expect_status 3 "solved with gamma = 0.98, this solve asks 0.9" \
      solve --grid 13,13,5,5 --variant parallel,serial --gamma 0.9 --resume ck --out out
    expect_status 3 "centers" solve --grid 13,13,7,7 --variant parallel,serial --resume ck --out out
    expect_status 3 "holds no state of variant parallel-self" \
      solve --grid 13,13,5,5 --variant parallel-self --resume ck --out out
    # A checkpoint's recorded values are checked, not believed: a delta edited down would make the
    # resume stop at once and call it converged; swapped theta files would resume the wrong one.
    cp -r ck ck-edited
    "$python" - <<'PY'
import json
d = json.load(open("ck-edited/checkpoint.json"))
d["variants"]["parallel"]["deltas"][-1] = 0.001
json.dump(d, open("ck-edited/checkpoint.json", "w"))
PY
    expect_status 3 "does not match its checksum content_fnv1a" \
      solve --grid 13,13,5,5 --variant parallel,serial --resume ck-edited --out out
    cp -r ck ck-swapped
    cp ck/theta-serial.npy ck-swapped/theta-parallel.npy
    cp ck/theta-parallel.npy ck-swapped/theta-serial.npy
    expect_status 3 "'theta-parallel.npy' does not match its checksum theta_fnv1a" \
      solve --grid 13,13,5,5 --variant parallel,serial --resume ck-swapped --out out
    # The value order is its start's, which the checkpoint keeps (order-V.npy): a capped solve
    # from a coarse grid's start (whose own solve the cap does not shorten) resumes to bitwise the
    # uninterrupted one; an edited order is refused.
    value=(--grid 13,13,5,5 --variant serial,block-gs-self --serial-order value --threads 2
      --bound 0.49)
    "$fuzzyq" --quiet solve "${value[@]}" --warm-grid 7,7,3,3 --out value-full >/dev/null
    "$fuzzyq" --quiet solve "${value[@]}" --warm-grid 7,7,3,3 --max-iter 5 --checkpoint ck-value \
      --out value-capped >/dev/null 2>&1
    [ -e ck-value/order-serial.npy ] && [ -e ck-value/order-block-gs-self.npy ] ||
      fail "no visit order in the value-ordered checkpoint: $(ls ck-value)"
    "$fuzzyq" --quiet solve "${value[@]}" --resume ck-value --out value-resumed >/dev/null
    "$python" - <<'PY' || fail "the resumed value-ordered solve differs from the uninterrupted one"
import json, numpy as np
full = json.load(open("value-full/results.json"))["variants"]
res = json.load(open("value-resumed/results.json"))["variants"]
for v in ("serial", "block-gs-self"):
    assert (np.load(f"value-full/theta-{v}.npy") == np.load(f"value-resumed/theta-{v}.npy")).all(), v
    assert full[v]["deltas"] == res[v]["deltas"] and full[v]["iterations"] == res[v]["iterations"], v
    assert res[v]["iterations"] > 5, v
PY
    cp -r ck-value ck-value-edited
    "$python" -c "
import numpy as np
o = np.load('ck-value-edited/order-serial.npy')
o[[0, 1]] = o[[1, 0]]
np.save('ck-value-edited/order-serial.npy', o)"
    expect_status 3 "'order-serial.npy' does not match its checksum order_fnv1a" \
      solve "${value[@]}" --resume ck-value-edited --out out
    # SIGINT: stops after the sweep, keeps a checkpoint, exits 130 and says how to resume.
    "$fuzzyq" --quiet solve --grid 21,21,11,11 --variant parallel --threads 1 --out full21 >/dev/null
    "$fuzzyq" solve --grid 21,21,11,11 --variant parallel --threads 1 --checkpoint ck21 \
      --checkpoint-every 0.05 --out part21 >/dev/null 2>interrupted.txt &
    pid=$!
    # Once the first checkpoint exists the sweeps run and SIGINT is handled (before that, a
    # background job of a script ignores it, as the shell set it up).
    wait_for ck21/checkpoint.json "$pid"
    kill -INT "$pid"
    status=0
    wait "$pid" || status=$?
    [ "$status" -eq 130 ] || fail "an interrupted solve exits $status, not 130 (did it end first?)"
    grep -q "Resume with:" interrupted.txt || fail "no resume hint: $(cat interrupted.txt)"
    [ ! -e part21 ] || fail "an interrupted solve wrote a solution"
    "$fuzzyq" --quiet solve --grid 21,21,11,11 --variant parallel --threads 1 --resume ck21 \
      --out resumed21 >/dev/null
    "$python" -c "
import numpy as np
assert (np.load('full21/theta-parallel.npy') == np.load('resumed21/theta-parallel.npy')).all()
" || fail "the solve resumed after SIGINT differs from the uninterrupted one" ;;
  kill_artifacts)
    # SIGKILL at random instants (a fixed seed), many times: the output directory is always the
    # complete old solution or the complete new one, never a mix; the next run clears the killed
    # runs' temporaries; and a chain of killed, checkpointed solves resumes to bitwise the
    # uninterrupted result. FUZZYQ_KILLS sets the number of kills (default 24).
    kills=${FUZZYQ_KILLS:-24}
    RANDOM=11
    old=(--grid 13,13,5,5 --variant parallel,serial)
    new=(--grid 17,17,7,7 --variant parallel --threads 1)  # other files, other numbers
    "$fuzzyq" --quiet solve "${old[@]}" --out ref-old >/dev/null
    # The span of one run: the shortest of three, since the first pays for a cold page cache
    # (under ASan the first run was long enough that every kill landed after the end).
    span_us=0
    for i in 1 2 3; do
      t0=$(date +%s%N)
      "$fuzzyq" --quiet solve "${new[@]}" --out ref-new >/dev/null
      took=$((($(date +%s%N) - t0) / 1000))
      [ "$span_us" -eq 0 ] || [ "$took" -lt "$span_us" ] && span_us=$took
    done
    cat >same.py <<'PY'
import json, os, sys
def volatile(key):
    # The sweep plan follows the clock (which order was faster this time), theta never does.
    # The checksum covers those timings too.
    return key in ("plan", "sweep_order", "content_fnv1a") or any(
        w in key for w in ("seconds", "memory", "time", "per_second", "rss"))
def clean(doc):
    if isinstance(doc, dict):
        return {k: clean(v) for k, v in doc.items() if not volatile(k)}
    if isinstance(doc, list):
        return [clean(v) for v in doc]
    return doc
def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)
def same(out, ref):
    if files(out) != files(ref):
        return False
    for name in files(ref):
        a, b = (open(os.path.join(r, name), "rb").read() for r in (out, ref))
        if name.endswith(".json"):
            if clean(json.loads(a)) != clean(json.loads(b)):
                return False
        elif a != b:
            return False
    return True
out, refs = sys.argv[1], sys.argv[2:]
hits = [r for r in refs if same(out, r)]
print(hits[0] if hits else "neither: " + " ".join(files(out)))
sys.exit(0 if hits else 1)
PY
    olds=0 news=0
    for i in $(seq "$kills"); do
      rm -rf out && cp -a ref-old out
      "$fuzzyq" --quiet solve "${new[@]}" --out out >/dev/null 2>&1 &
      pid=$!
      # Kill i lands at a random instant within the i-th of equal strata spanning a tenth of a
      # run to twice its length: both sides are reached with any number of kills, the middle
      # strata cover the end of the run, where the solution is written, and the last ones fall
      # after it even when a loaded machine makes the killed runs slower than the shortest of
      # the three timed above (a sequential ctest once left every kill before the end).
      lo_us=$((span_us / 10)) width_us=$((span_us * 190 / 100 / kills))
      at_us=$((lo_us + (i - 1) * width_us + ((RANDOM << 15) | RANDOM) % (width_us + 1)))
      sleep "$(awk -v us="$at_us" 'BEGIN { printf "%.6f", us / 1e6 }')"
      kill -KILL "$pid" 2>/dev/null || true
      wait "$pid" 2>/dev/null || true
      which=$("$python" same.py out ref-old ref-new) || fail "kill $i at ${at_us} us: $which"
      if [ "$which" = ref-old ]; then olds=$((olds + 1)); else news=$((news + 1)); fi
    done
    echo "kills: $kills; old solution left $olds times, new $news times"
    [ "$olds" -gt 0 ] && [ "$news" -gt 0 ] || fail "the kills never landed on both sides"
    "$fuzzyq" --quiet solve "${new[@]}" --out out >/dev/null
    [ -z "$(ls -A . | grep fuzzyq-tmp)" ] || fail "a killed run's temporary survived: $(ls -A .)"
    # A chain of SIGKILLed solves, each resuming from the last checkpoint (none yet: from the
    # start), then one that finishes: bitwise the uninterrupted solve.
    chain=(--grid 17,17,7,7 --variant parallel,serial --threads 1)
    "$fuzzyq" --quiet solve "${chain[@]}" --out full >/dev/null
    for i in $(seq 6); do
      resume=()
      [ -e ck ] && resume=(--resume ck)
      "$fuzzyq" --quiet solve "${chain[@]}" "${resume[@]}" --checkpoint ck \
        --checkpoint-every 0.01 --out chained >/dev/null 2>&1 &
      pid=$!
      # Killed a random 0 to 0.2 s after this run's first checkpoint (sweeps under way, on any
      # build's speed), unless it ends first.
      before=$(stat -c %i ck/checkpoint.json 2>/dev/null || echo none)
      until [ "$(stat -c %i ck/checkpoint.json 2>/dev/null || echo none)" != "$before" ] ||
        ! kill -0 "$pid" 2>/dev/null; do sleep 0.01; done
      sleep "$(printf "0.%03d" $((RANDOM % 200)))"
      kill -KILL "$pid" 2>/dev/null || true
      wait "$pid" 2>/dev/null || true
    done
    rm -rf chained
    [ -e ck ] || fail "no checkpoint survived six kills"
    "$fuzzyq" --quiet solve "${chain[@]}" --resume ck --out chained >/dev/null
    "$python" - <<'PY' || fail "the chain of killed solves differs from the uninterrupted one"
import json, numpy as np
full = json.load(open("full/results.json"))["variants"]
res = json.load(open("chained/results.json"))["variants"]
for v in ("parallel", "serial"):
    assert (np.load(f"full/theta-{v}.npy") == np.load(f"chained/theta-{v}.npy")).all(), v
    assert full[v]["deltas"] == res[v]["deltas"], v
PY
    ;;
  serial_order)
    "$fuzzyq" --quiet solve --problem car-on-hill --variant serial --serial-order matlab --out m | tee table.txt
    grep -Eq '^iterations +28$' table.txt || fail "the MATLAB order's count changed"
    "$python" -c "import json; v = json.load(open('m/results.json'))['variants']['serial']; assert v['options']['serial_order'] == 'matlab', v['options']"
    expect_error "unknown serial order 'fortran'" solve --serial-order fortran --out out
    # A problem file's [solver] sets the variants and the order; the command line overrides them.
    sed 's/^gamma = 0.95$/gamma = 0.95\nserial_order = "matlab"\nvariant = "serial"/' \
      "$problems/car-on-hill.toml" > file.toml
    grep -q 'variant = "serial"' file.toml || fail "car-on-hill.toml has no 'gamma = 0.95' line"
    "$fuzzyq" --quiet solve --problem-file file.toml --out f | tee table.txt
    grep -Eq '^ +serial$' table.txt || fail "the file's variant was not the one solved"
    grep -Eq '^iterations +28$' table.txt || fail "the file's serial order was not used"
    "$fuzzyq" --quiet solve --problem-file file.toml --serial-order c --variant parallel,serial \
      --out g | tee table.txt
    grep -Eq '^ +parallel +serial$' table.txt || fail "--variant did not override the file"
    ! grep -Eq '^iterations +[0-9]+ +28$' table.txt || fail "--serial-order did not override" ;;
  bounded_inputs)
    # Values a user types are checked against what they can mean, before any work.
    solve_small
    expect_status 2 "--x0 '1e308,0,0,0': cx = 1e\+308 lies outside the model's bounds \[-5, 5\]" \
      simulate --solution solved --x0=1e308,0,0,0
    "$fuzzyq" --quiet solve --problem navigation-uniform --variant parallel --threads 1024 \
      --out many 2>stderr.txt >/dev/null
    grep -q "more than the .* cores here: using" stderr.txt || fail "--threads 1024 was not capped"
    "$python" -c "import json, os; t = json.load(open('many/results.json'))['variants']['parallel']['threads']; assert t <= os.cpu_count(), t"
    expect_status 3 "not a regular file" solve --problem-file /dev/zero --out out
    expect_status 2 "--warm-grid '81,9,3,3': 81 centers in dimension 0 are more than the problem's 9" \
      solve --warm-grid 81,9,3,3 --out out
    expect_status 2 "are one directory" solve --checkpoint out --out ./out/
    # 200,000 actions: every sweep would take minutes; refused before the compile, exit 6.
    "$python" -c "
import re
text = open('$problems/../tests/data/walk.toml').read()
values = ', '.join(str(i) for i in range(200000))
open('many-actions.toml', 'w').write(re.sub(r'values = \[[^]]*\]', 'values = [' + values + ']', text))"
    expect_status 6 "one sweep is .* corner x action terms .*200000 actions" \
      solve --problem-file many-actions.toml --out out
    ;;
  mat_output)
    # solution.mat as SciPy's loadmat reads it (as MATLAB and Octave would): theta in the toolbox's
    # order, first dimension fastest, against the .npy theta in C order.
    "$fuzzyq" --quiet solve --problem-file "$problems/robot-arm.toml" --variant serial,parallel-self \
      --mat --out solved >/dev/null
    "$python" - <<'PY'
import json, numpy as np, scipy.io
m = scipy.io.loadmat("solved/solution.mat")
doc = json.load(open("solved/results.json"))
n = [len(c) for c in doc["centers"]]
k = [len(v) for v in doc["action_values"]]
assert [g.ravel().tolist() for g in m["xgrids"][0]] == doc["centers"]
assert [g.ravel().tolist() for g in m["ugrids"][0]] == doc["action_values"]
assert str(m["problem"][0]) == "robot-arm" and float(m["gamma"][0, 0]) == doc["gamma"]
for variant, key in [("serial", "serial"), ("parallel-self", "parallel_self")]:
    theta = np.load(f"solved/theta-{variant}.npy")            # C order: last dimension fastest
    t = theta.reshape(n + k)                                   # (k1, .., kd, j1, .., jk)
    mat = m["theta_" + key]
    assert mat.shape == theta.shape, mat.shape
    for s in [0, 1, 7, 13 * 7, 8280]:
        idx = np.unravel_index(s, n, order="F")  # MATLAB's row s + 1: the first dimension fastest
        for j in range(np.prod(k)):
            jdx = np.unravel_index(j, k, order="F")
            assert mat[s, j] == t[idx + jdx], (variant, s, j)
    v = doc["variants"][variant]
    assert int(m["iterations_" + key][0, 0]) == v["iterations"]
    assert m["deltas_" + key].ravel().tolist() == v["deltas"]
print("solution.mat agrees with the .npy theta in the toolbox's order")
PY
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "PASS: $case_name"
