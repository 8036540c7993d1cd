#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The distributed solver's measurements (docs/DISTRIBUTED.md), from `mpirun fuzzyq solve`'s own
# per-rank records in results.json:
#   1. per sweep, for K = 1, 2, 4 ranks on this machine: compute, halo bytes, exchange and wait
#      time, allreduce time, and per-rank memory (table + theta, and peak RSS), on the
#      41 x 41 x 21 x 21 navigation grid and on the 6-D point mass (problems/point-mass-3d.toml);
#   2. the halo of K = 2 to 64 ranks (bytes and messages per rank and sweep, ghost states), from
#      one sweep each, as input to the cluster model;
#   3. the cluster model: the communication fraction on 10 GbE and 100 Gb/s InfiniBand, and the
#      largest problem K nodes of 24 GiB hold.
# Usage: bench/distributed.sh [BUILD_DIR] [OUT_DIR]   (default build, bench/results/distributed)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(realpath "${1:-$root/build}")
out=$(realpath -m "${2:-$root/bench/results/distributed}")
fuzzyq="$build/tools/fuzzyq/fuzzyq"
sweeps=${FUZZYQ_BENCH_SWEEPS:-20}
mkdir -p "$out"
cd "$out"
mpi() {
  local k=$1
  shift
  mpirun --allow-run-as-root --oversubscribe --bind-to none -np "$k" "$fuzzyq" --quiet "$@"
}
nav=(--grid 41,41,21,21)
mass=(--problem-file "$root/problems/point-mass-3d.toml")
for k in 1 2 4; do
  threads=$((2 / k > 0 ? 2 / k : 1))
  mpi "$k" solve "${nav[@]}" --variant parallel --max-iter "$sweeps" --threads "$threads" \
    --out "nav-k$k" >/dev/null
  mpi "$k" solve "${mass[@]}" --variant parallel --max-iter 5 --threads "$threads" \
    --out "mass-k$k" >/dev/null
done
# The same solves on one process (no MPI), for the per-row cost of the single-process kernels.
"$fuzzyq" --quiet solve "${nav[@]}" --variant parallel --max-iter "$sweeps" --out nav-single \
  >/dev/null
"$fuzzyq" --quiet solve "${mass[@]}" --variant parallel --max-iter 5 --out mass-single >/dev/null
for k in 2 4 8 16 32 64; do
  mpi "$k" solve "${nav[@]}" --variant parallel --max-iter 1 --threads 1 --out "halo-nav-k$k" \
    >/dev/null
done
for k in 2 4 8 16 32; do
  mpi "$k" solve "${mass[@]}" --variant parallel --max-iter 1 --threads 1 \
    --out "halo-mass-k$k" >/dev/null
done
/usr/bin/python3 "$root/bench/distributed_report.py" "$out" | tee "$out/report.md"
