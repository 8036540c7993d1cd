#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The hand-written SciPy version of a fuzzy Q-iteration sweep, on the tables fuzzyq compiles.

    theta_next = R + gamma * max_j (F @ theta)      (F: rows x states, scipy.sparse CSR)

For each grid of the navigation problem (and each --problem-file, on its own grid) it runs
`fuzzyq compile --layout csr`, loads the arrays, and times sweeps (median of --repeat). With --check it also runs the whole parallel solve of the paper's problem and exits
non-zero unless it takes 343 iterations: an independent implementation agreeing with libfuzzyq.

Needs Debian's python3-numpy and python3-scipy (/usr/bin/python3).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse as sp

GRIDS = {"9x9x3x3": None, "21x21x11x11": "21,21,11,11", "41x41x21x21": "41,41,21,21",
         "61x61x31x31": "61,61,31,31"}


def load_table(fuzzyq, grid, workdir, problem=("--problem", "navigation-uniform")):
    """The CSR table fuzzyq compiles for `problem` (its command-line arguments) on `grid`."""
    out = os.path.join(workdir, "table")
    cmd = [fuzzyq, "--quiet", "compile", *problem, "--layout", "csr", "--out", out]
    if grid:
        cmd += ["--grid", grid]
    subprocess.run(cmd, check=True)
    meta = json.load(open(os.path.join(out, "table.json")))
    arrays = {k: np.load(os.path.join(out, v)) for k, v in meta["files"].items()}
    rows, states = meta["rows"], meta["states"]
    F = sp.csr_matrix((arrays["weight"], arrays["col"], arrays["row_ptr"].astype(np.int64)),
                      shape=(rows, states))
    for name in arrays:
        os.remove(os.path.join(out, meta["files"][name]))
    return F, arrays["reward"], arrays["terminal"].astype(bool), states, rows // states


def sweep(F, R, live, theta, gamma):
    """One Jacobi sweep; returns the new theta (states x actions) and the sup-norm change."""
    best = (F @ theta).max(axis=1)
    new = np.where(live, R + gamma * best, R).reshape(theta.shape)
    return new, np.abs(new - theta).max()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fuzzyq", required=True, help="path of the fuzzyq executable")
    ap.add_argument("--grids", default="9x9x3x3,21x21x11x11,41x41x21x21",
                    help="comma-separated, of: " + ", ".join(GRIDS))
    ap.add_argument("--repeat", type=int, default=5, help="sweeps timed per grid")
    ap.add_argument("--check", action="store_true", help="solve the paper's problem, expect 343")
    ap.add_argument("--problem-file", action="append", default=[],
                    help="also time this problem file's table on its own grid (repeatable)")
    ap.add_argument("--out", help="JSON file for the timings")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as work:
        if args.check:
            F, R, terminal, states, actions = load_table(args.fuzzyq, None, work)
            theta = np.zeros((states, actions))
            for it in range(1, 1001):
                theta, change = sweep(F, R, ~terminal, theta, 0.98)
                if change <= 0.01:
                    break
            print(f"scipy parallel fuzzy Q-iteration on the paper's problem: {it} iterations")
            if it != 343:
                sys.exit(f"expected 343 iterations, got {it}")

        results = []
        tables = [(name, GRIDS[name], ("--problem", "navigation-uniform"))
                  for name in filter(None, args.grids.split(","))]
        tables += [(path, None, ("--problem-file", path)) for path in args.problem_file]
        for name, grid, problem in tables:
            F, R, terminal, states, actions = load_table(args.fuzzyq, grid, work, problem)
            theta = np.ones((states, actions))
            times = []
            for _ in range(args.repeat):
                start = time.perf_counter()
                sweep(F, R, ~terminal, theta, 0.98)
                times.append(time.perf_counter() - start)
            median = statistics.median(times)
            rows = F.shape[0]
            results.append({"grid": name, "rows": rows, "nonzeros": int(F.nnz),
                            "sweep_seconds_median": median, "ns_per_row": median / rows * 1e9,
                            "repetitions": args.repeat})
            print(f"{name}: {rows} rows, {F.nnz} nonzeros, {median:.4f} s per sweep, "
                  f"{median / rows * 1e9:.1f} ns/row (median of {args.repeat})")
            del F
    if args.out:
        with open(args.out + ".tmp", "w") as f:
            json.dump({"scipy": results, "numpy": np.__version__,
                       "scipy_version": sp.__name__ and __import__("scipy").__version__}, f, indent=2)
        os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
