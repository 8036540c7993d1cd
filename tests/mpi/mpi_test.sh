#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `mpirun -np K fuzzyq solve` against one process, one case per ctest test:
#   mpi_test.sh CASE FUZZYQ MPIEXEC PYTHON WORKDIR
# As root and with more ranks than cores (this machine has 2), as the issue's tests run.
set -euo pipefail
case_name=$1 fuzzyq=$2 mpiexec=$3 python=$4 work=$5
data=$(cd "$(dirname "${BASH_SOURCE[0]}")/../data" && pwd)
problems=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../problems" && pwd)
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
# One thread per rank unless a case says otherwise: K ranks on 2 cores.
mpi() {
  local k=$1
  shift
  "$mpiexec" --allow-run-as-root --oversubscribe --bind-to none -np "$k" "$fuzzyq" --quiet "$@"
}
single() { "$fuzzyq" --quiet "$@"; }

# same A B VARIANT [VARIANT_B]: theta-VARIANT of A equals theta-VARIANT_B of B bitwise, and the
# deltas agree; prints the iterations.
same() {
  "$python" - "$@" <<'PY' || fail "$1/$3 differs from $2/${4:-$3}"
import json, sys, numpy as np
a, b, va = sys.argv[1], sys.argv[2], sys.argv[3]
vb = sys.argv[4] if len(sys.argv) > 4 else va
ta, tb = np.load(f"{a}/theta-{va}.npy"), np.load(f"{b}/theta-{vb}.npy")
ra = json.load(open(f"{a}/results.json"))["variants"][va]
rb = json.load(open(f"{b}/results.json"))["variants"][vb]
assert ta.shape == tb.shape and (ta == tb).all(), f"max difference {abs(ta - tb).max()}"
assert ra["deltas"] == rb["deltas"], "deltas differ"
print(f"{a}/{va} == {b}/{vb}: {ra['iterations']} sweeps, bitwise")
PY
}

iterations() {
  "$python" -c "import json, sys; print(json.load(open('$1/results.json'))['variants']['$2']['iterations'])"
}

case "$case_name" in
  paper_bitwise)
    # The paper's problem on K = 1, 2, 3, 4 ranks: Jacobi bitwise one process's in the stencil
    # layout (the default: the cell order) and in CSR; the serial variant on one rank bitwise the
    # serial one; on K ranks bitwise block Gauss-Seidel with K blocks, its counts pinned and never
    # more than Jacobi's (the paper's Proposition 3, from theta_0 = 0).
    single solve --variant parallel,parallel-self --out one >/dev/null
    single solve --layout csr --variant parallel,parallel-self,serial,serial-self --out one-csr \
      >/dev/null
    declare -A gs=([2]=339 [3]=339 [4]=339) gs_self=([2]=65 [3]=68 [4]=69)
    for k in 1 2 3 4; do
      mpi "$k" solve --variant parallel,parallel-self,serial,serial-self --threads 1 --out d$k \
        >/dev/null
      mpi "$k" solve --layout csr --variant parallel,serial,serial-self --threads 1 --out c$k \
        >/dev/null
      same d$k one parallel
      same d$k one parallel-self
      same c$k one-csr parallel
      [ "$(iterations d$k parallel)" -eq 343 ] || fail "K=$k: the paper's 343 changed"
      # The stencil layout's Jacobi ranks sweep in split9 (9 actions, 4-D); --sweep-order rows
      # keeps them row-major: the same bits either way.
      mpi "$k" solve --variant parallel --sweep-order rows --threads 1 --out r$k >/dev/null
      same r$k one parallel
      "$python" -c "
import json
body = lambda d: json.load(open(f'{d}/results.json'))['variants']['parallel']['plan']['body']
assert body('d$k') == 'split9' and body('r$k') == 'rows', (body('d$k'), body('r$k'))" ||
        fail "K=$k: the distributed plan is not split9 by default and rows when asked"
      if [ "$k" -eq 1 ]; then
        same c1 one-csr serial
        same c1 one-csr serial-self
      else
        single solve --layout csr --variant block-gs,block-gs-self --threads "$k" --out b$k \
          >/dev/null
        same c$k b$k block-gs
        same c$k b$k block-gs-self
        [ "$(iterations c$k block-gs)" -eq "${gs[$k]}" ] || fail "K=$k: block-gs count changed"
        [ "$(iterations c$k block-gs-self)" -eq "${gs_self[$k]}" ] ||
          fail "K=$k: block-gs-self count changed: $(iterations c$k block-gs-self)"
        [ "$(iterations c$k block-gs)" -le "$(iterations c$k parallel)" ] ||
          fail "K=$k: block Gauss-Seidel slower than Jacobi"
        [ "$(iterations d$k block-gs-self)" -le "$(iterations d$k parallel-self)" ] ||
          fail "K=$k: block Gauss-Seidel (self) slower than Jacobi"
        "$python" -c "
import json; v = json.load(open('c$k/results.json'))['variants']['block-gs']
assert v['blocks'] == $k, v['blocks']" || fail "K=$k: the block count is not recorded"
      fi
    done ;;
  larger_bitwise)
    # 21 x 21 x 11 x 11 (48,741 states): Jacobi bitwise for K = 1 to 4, and with 2 threads per rank.
    grid=(--grid 21,21,11,11 --variant parallel)
    single solve "${grid[@]}" --out one >/dev/null
    for k in 1 2 3 4; do
      mpi "$k" solve "${grid[@]}" --threads 1 --out d$k >/dev/null
      same d$k one parallel
    done
    mpi 2 solve "${grid[@]}" --threads 2 --out h2 >/dev/null
    same h2 one parallel ;;
  stochastic_bitwise)
    # A stochastic model (problems/dc-motor-load.toml, 5 disturbance nodes a row): its ghosts are
    # every sub-row's, and the expected rows sum as on one process. Jacobi bitwise one process's
    # for K = 1 to 3; the serial variant on one rank bitwise the serial one, on K ranks bitwise
    # block Gauss-Seidel with K blocks and never slower than Jacobi; the self rule refused.
    file=(--problem-file "$problems/dc-motor-load.toml")
    single solve "${file[@]}" --variant parallel,serial --out one >/dev/null
    for k in 1 2 3; do
      mpi "$k" solve "${file[@]}" --variant parallel,serial --threads 1 --out d$k >/dev/null
      same d$k one parallel
      if [ "$k" -eq 1 ]; then
        same d1 one serial
      else
        single solve "${file[@]}" --variant block-gs --threads "$k" --out b$k >/dev/null
        same d$k b$k block-gs  # the serial variant over K ranks is block-gs with K blocks
        [ "$(iterations d$k block-gs)" -le "$(iterations d$k parallel)" ] ||
          fail "K=$k: block Gauss-Seidel slower than Jacobi on the stochastic model"
      fi
    done
    if mpi 2 solve "${file[@]}" --variant parallel-self --out self >err.txt 2>&1; then
      fail "the self rule was accepted for a stochastic model under mpirun"
    fi
    grep -q "not defined for a stochastic model" err.txt || fail "the refusal: $(cat err.txt)" ;;
  rank_failure)
    # A model that is NaN only for x > 1.5, the last rank's states: every rank stops, with one
    # message naming that rank, the input error's status, and no solution written.
    sed 's/^reward = .*/reward = "x > 1.5 ? sqrt(-1) : (next_x > 2 ? 1 : (next_x < -2 ? -1 : 0))"/;
         s/^linspace = 5/linspace = 41/' "$data/walk.toml" >bad.toml
    status=0
    mpi 4 solve --problem-file bad.toml --threads 1 --out out >/dev/null 2>err.txt || status=$?
    cat err.txt
    [ "$status" -eq 3 ] || fail "exit $status, not 3"
    [ "$(grep -c 'fuzzyq: error:' err.txt)" -eq 1 ] || fail "not exactly one error line"
    grep -q "fuzzyq: error: rank 3 of 4: model 'expression' returned .* reward -\?nan" err.txt ||
      fail "the error does not name rank 3 and the value"
    [ ! -e out ] || fail "a failed distributed solve wrote out/"
    # Options every rank refuses alike: one message, the usage status.
    status=0
    mpi 2 solve --save-table --threads 1 --out out >/dev/null 2>err.txt || status=$?
    [ "$status" -eq 2 ] || fail "exit $status, not 2, for --save-table"
    grep -q "is not available under mpirun" err.txt || fail "$(cat err.txt)"
    status=0
    mpi 2 solve --variant parallel --bound 0.49 --certificate span --threads 1 --out out \
      >/dev/null 2>err.txt || status=$?
    [ "$status" -eq 2 ] || fail "exit $status, not 2, for --certificate span"
    grep -q -- "--certificate span is not available under mpirun" err.txt || fail "$(cat err.txt)"
    status=0
    mpi 2 solve --problem dc-motor --variant parallel --sweep-order split9 --threads 1 --out out \
      >/dev/null 2>err.txt || status=$?
    [ "$status" -eq 2 ] || fail "exit $status, not 2, for split9 on 5 actions"
    [ "$(grep -c 'fuzzyq: error:' err.txt)" -eq 1 ] || fail "not exactly one error line"
    grep -q "sweep order split9 needs the stencil layout with 9 actions" err.txt ||
      fail "$(cat err.txt)"
    [ ! -e out ] || fail "a refused distributed solve wrote out/"
    status=0
    mpi 2 solve --warm-grid 99,99,3,3 --threads 1 --out out >/dev/null 2>err.txt || status=$?
    [ "$status" -eq 2 ] || fail "exit $status, not 2, for a finer --warm-grid"
    [ "$(grep -c 'fuzzyq: error:' err.txt)" -eq 1 ] || fail "not exactly one error line"
    # The solution is one artifact, written by every rank into rank 0's temporary directory: a
    # user's directory is refused by all, an old solution is replaced whole.
    mkdir mine && echo keep >mine/notes.txt
    status=0
    mpi 2 solve --threads 1 --out mine >/dev/null 2>err.txt || status=$?
    [ "$status" -eq 3 ] || fail "exit $status, not 3, over a user's directory"
    [ -e mine/notes.txt ] || fail "a user's directory was replaced"
    single solve --variant both --out old >/dev/null
    mpi 2 solve --variant parallel --threads 1 --out old >/dev/null
    [ -e old/theta-parallel.npy ] && [ ! -e old/theta-serial.npy ] ||
      fail "the old solution's files survived: $(ls old)"
    [ -z "$(ls -A . | grep fuzzyq-tmp)" ] || fail "a temporary survived: $(ls -A .)"
    # Next states outside the bounds, on every rank's states: one warning with every rank's
    # count and the first of all, the words one process prints; as an error, one error of them.
    sed 's/^next = .*/next = ["x + 1.5 * u"]/; s/^terminal = .*/terminal = "0"/;
         s/^linspace = 5/linspace = 41/' "$data/walk.toml" >drift.toml
    # Without --quiet, which keeps the warnings back.
    "$fuzzyq" solve --problem-file drift.toml --variant parallel --out one >/dev/null 2>one.txt
    want=$(grep -o "model 'expression': .* lie outside the state bounds.*" one.txt)
    [ -n "$want" ] || fail "one process gave no out-of-bounds warning: $(cat one.txt)"
    for k in 2 3; do
      "$mpiexec" --allow-run-as-root --oversubscribe --bind-to none -np "$k" "$fuzzyq" solve \
        --problem-file drift.toml --variant parallel --threads 1 --out many >/dev/null 2>many.txt
      [ "$(grep -c 'lie outside the state bounds' many.txt)" -eq 1 ] ||
        fail "$k ranks: not exactly one out-of-bounds warning: $(cat many.txt)"
      [ "$(grep -o "model 'expression': .* lie outside the state bounds.*" many.txt)" = "$want" ] ||
        fail "$k ranks warn otherwise than one process: $(cat many.txt)"
    done
    sed 's/^max_abs_reward = 1$/max_abs_reward = 1\nout_of_bounds = "error"/' drift.toml >strict.toml
    status=0
    mpi 2 solve --problem-file strict.toml --variant parallel --threads 1 --out out \
      >/dev/null 2>err.txt || status=$?
    [ "$status" -eq 3 ] || fail "exit $status, not 3, for out_of_bounds = error"
    [ "$(grep -c 'fuzzyq: error:' err.txt)" -eq 1 ] || fail "not exactly one error line"
    grep -qF "$want" err.txt || fail "the error's counts and first: $(cat err.txt)"
    status=0
    mpi 2 solve --problem-file drift.toml --strict-bounds --variant parallel --threads 1 --out out \
      >/dev/null 2>err.txt || status=$?
    [ "$status" -eq 3 ] || fail "exit $status, not 3, for --strict-bounds"
    grep -qF "$want" err.txt || fail "--strict-bounds under mpirun: $(cat err.txt)" ;;
  checkpoint_resume)
    # A distributed checkpoint is the single-process format: a capped solve's final checkpoint
    # resumes to bitwise the uninterrupted solve on the same ranks, on other ranks (Jacobi), and
    # on one process, and a one-process checkpoint resumes under mpirun; a SIGTERM to mpirun stops
    # every rank after the same sweep with a checkpoint, and a resume from it ends bitwise.
    grid=(--grid 17,17,7,7 --layout csr --threads 1)
    mpi 2 solve "${grid[@]}" --variant parallel,serial --out full >/dev/null
    mpi 2 solve "${grid[@]}" --variant parallel,serial --max-iter 60 --checkpoint ck \
      --out capped >/dev/null
    "$python" -c "
import json; v = json.load(open('ck/checkpoint.json'))['variants']
assert {k: (e['iterations'], e['threads']) for k, e in v.items()} == \
    {'parallel': (60, 1), 'block-gs': (60, 2)}, v" || fail "the checkpoint's variants: $(cat ck/checkpoint.json)"
    mpi 2 solve "${grid[@]}" --variant parallel,serial --resume ck --out resumed >/dev/null
    same resumed full parallel
    same resumed full block-gs
    mpi 3 solve "${grid[@]}" --variant parallel --resume ck --out resumed3 >/dev/null
    same resumed3 full parallel
    single solve "${grid[@]}" --variant parallel --resume ck --out resumed1 >/dev/null
    same resumed1 full parallel
    # Block Gauss-Seidel's blocks are the ranks: a resume on other ranks is refused, naming them.
    status=0
    mpi 3 solve "${grid[@]}" --variant serial --resume ck --out out >/dev/null 2>err.txt ||
      status=$?
    [ "$status" -eq 3 ] || fail "exit $status, not 3, for block-gs on other ranks"
    grep -q "must resume with as many (mpirun -np 2), not 3" err.txt || fail "$(cat err.txt)"
    single solve "${grid[@]}" --variant parallel --max-iter 40 --checkpoint ck1 --out c1 >/dev/null
    mpi 2 solve "${grid[@]}" --variant parallel --resume ck1 --out resumed2 >/dev/null
    same resumed2 full parallel
    # An edited theta file is refused on every rank: its checksum is over all ranks' rows.
    cp -a ck bad
    "$python" -c "
import numpy as np; t = np.load('bad/theta-parallel.npy'); t[-1, -1] += 1e-9
np.save('bad/theta-parallel.npy', t)"
    status=0
    mpi 2 solve "${grid[@]}" --variant parallel --resume bad --out out >/dev/null 2>err.txt ||
      status=$?
    [ "$status" -eq 3 ] && grep -q "does not match its checksum" err.txt ||
      fail "exit $status for an edited theta: $(cat err.txt)"
    # SIGTERM to mpirun once the first checkpoint is there (a solve of seconds): every rank stops
    # after the same sweep and writes a checkpoint of it, and a resume from it ends bitwise.
    long=(--grid 21,21,11,11 --layout csr --threads 1 --variant parallel)
    mpi 2 solve "${long[@]}" --out long >/dev/null
    "$mpiexec" --allow-run-as-root --oversubscribe --bind-to none -np 2 "$fuzzyq" --quiet solve \
      "${long[@]}" --checkpoint ckt --checkpoint-every 0.01 --out t >/dev/null 2>err.txt &
    pid=$!
    until [ -e ckt/checkpoint.json ] || ! kill -0 "$pid" 2>/dev/null; do sleep 0.01; done
    kill -TERM "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    grep -q "stopped by SIGTERM (parallel after sweep [0-9]*); checkpoint written to 'ckt'" \
      err.txt || fail "no stop by SIGTERM: $(cat err.txt)"
    [ ! -e t ] || fail "an interrupted solve wrote its --out"
    mpi 2 solve "${long[@]}" --resume ckt --out t >/dev/null
    same t long parallel
    # SIGTERM to the ranks themselves (as a batch system signals a job's processes): each exits
    # 128 + 15, as one process does, and mpirun passes that on. (mpirun itself, when signalled,
    # exits 1 whatever its ranks did: Open MPI's own status, documented in RELIABILITY.md.)
    "$mpiexec" --allow-run-as-root --oversubscribe --bind-to none -np 2 "$fuzzyq" --quiet solve \
      "${long[@]}" --checkpoint ckr --checkpoint-every 0.01 --out t2 >/dev/null 2>err.txt &
    pid=$!
    until [ -e ckr/checkpoint.json ] || ! kill -0 "$pid" 2>/dev/null; do sleep 0.01; done
    pkill -TERM -P "$pid" -x fuzzyq || true
    status=0
    wait "$pid" || status=$?
    [ "$status" -eq 143 ] || fail "SIGTERM to the ranks: mpirun exits $status, not 143: $(tail -3 err.txt)"
    [ ! -e t2 ] || fail "an interrupted solve wrote its --out" ;;
  warm_starts)
    # Warm starts under mpirun, each rank interpolating its own states: --warm-grid (with and
    # without --warm-variant) and --warm-start bitwise the single-process warm solves; the serial
    # variant's MATLAB order on one rank bitwise the single-process one.
    grid=(--grid 13,13,5,5 --layout csr --threads 1)
    single solve "${grid[@]}" --variant parallel,serial-self --warm-grid 7,7,3,3 --out w1 >/dev/null
    mpi 2 solve "${grid[@]}" --variant parallel --warm-grid 7,7,3,3 --out w2 >/dev/null
    same w2 w1 parallel
    mpi 1 solve "${grid[@]}" --variant serial-self --warm-grid 7,7,3,3 --out w3 >/dev/null
    same w3 w1 serial-self
    "$python" -c "
import json; w = json.load(open('w2/results.json'))['warm_start']['parallel']
assert w['grid'] == '7,7,3,3' and w['iterations'] > 0, w" || fail "no warm_start record"
    # --warm-variant: each rank's coarse solve by the parallel variant under the span certificate.
    single solve "${grid[@]}" --variant parallel-self --warm-grid 7,7,3,3 --warm-variant parallel \
      --bound 0.49 --out v1 >/dev/null
    mpi 2 solve "${grid[@]}" --variant parallel-self --warm-grid 7,7,3,3 --warm-variant parallel \
      --bound 0.49 --out v2 >/dev/null
    same v2 v1 parallel-self
    # A recorded plan replays bitwise under mpirun: v2's route (--plan v2), on 2 ranks again.
    mpi 2 solve "${grid[@]}" --bound 0.49 --plan v2 --out v2again >/dev/null
    same v2again v2 parallel-self
    single solve --grid 9,9,3,3 --variant parallel --out coarse >/dev/null
    single solve "${grid[@]}" --variant parallel --warm-start coarse --out s1 >/dev/null
    mpi 3 solve "${grid[@]}" --variant parallel --warm-start coarse --out s3 >/dev/null
    same s3 s1 parallel
    single solve "${grid[@]}" --variant serial --serial-order matlab --out m1 >/dev/null
    mpi 1 solve "${grid[@]}" --variant serial --serial-order matlab --out m1d >/dev/null
    same m1d m1 serial
    status=0
    mpi 2 solve "${grid[@]}" --variant serial --serial-order matlab --out out >/dev/null \
      2>err.txt || status=$?
    [ "$status" -eq 2 ] && grep -q "MATLAB order runs on one rank" err.txt ||
      fail "exit $status for the MATLAB order on 2 ranks: $(cat err.txt)" ;;
  rank_memory)
    # Per-rank memory falls with K: the local table and theta of each of 4 ranks against 1 rank's;
    # each rank's stencil rows cost what one process's do (within 1.2x per row), in the stencil
    # layout and across a periodic seam (the pendulum on its circle of angles).
    grid=(--grid 21,21,11,11 --variant parallel --threads 1)
    single solve "${grid[@]}" --out s1 >/dev/null
    mpi 1 solve "${grid[@]}" --out d1 >/dev/null
    mpi 4 solve "${grid[@]}" --out d4 >/dev/null
    periodic=(--problem-file "$problems/pendulum-swingup-periodic.toml" --variant parallel)
    single solve "${periodic[@]}" --out w1 >/dev/null
    mpi 3 solve "${periodic[@]}" --threads 1 --out w3 >/dev/null
    same w3 w1 parallel
    # On 4 ranks the first and last ranks' windows would span the seam: they expand their rows,
    # the middle ones keep the stencil, and the mixed halo gives the same bits.
    mpi 4 solve "${periodic[@]}" --threads 1 --out w4 >/dev/null
    same w4 w1 parallel
    "$python" - <<'PY'
import json
def ranks(d):
    return json.load(open(f"{d}/results.json"))["distributed"]["variants"]["parallel"]["ranks"]
for single, dist in (("s1", "d4"), ("w1", "w3")):
    per_row = json.load(open(f"{single}/results.json"))["compile"]["bytes_per_row"]
    for r in ranks(dist):
        assert r["table_form"] == "stencil", r
        assert r["table_bytes"] / r["rows"] <= 1.2 * per_row, (dist, r["table_bytes"] / r["rows"], per_row)
assert [r["table_form"] for r in ranks("w4")] == ["csr", "stencil", "stencil", "csr"], ranks("w4")
one, four = ranks("d1"), ranks("d4")
held = lambda r: r["table_bytes"] + r["theta_bytes"]
assert len(one) == 1 and len(four) == 4
assert sum(r["states"] for r in four) == one[0]["states"] == 21 * 21 * 11 * 11
worst = max(held(r) for r in four)
print(f"K=1: {held(one[0]) / 2**20:.1f} MiB held; K=4: at most {worst / 2**20:.1f} MiB per rank;"
      f" peak RSS {one[0]['peak_rss_bytes'] / 2**20:.0f} / "
      f"{max(r['peak_rss_bytes'] for r in four) / 2**20:.0f} MiB")
assert worst < 0.4 * held(one[0]), "per-rank memory does not fall with K"
assert all(r["halo_bytes_per_sweep"] > 0 for r in four) and one[0]["halo_bytes_per_sweep"] == 0
PY
    ;;
  *) fail "unknown case $case_name" ;;
esac
