#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Sweep counts of iterations faster than Jacobi, each certified by the span of a max sweep.

A prototype over the CSR tables `fuzzyq compile --layout csr` writes (docs/PERFORMANCE.md, the
certified-bound target): how many max sweeps (R + gamma max_j F theta) and fixed-policy sweeps or
matrix products each iteration needs before a max sweep's change d certifies
gamma (max d - min d) / (2 (1 - gamma)) <= --bound. Counts only: SciPy's speed is not the engine's.

    jacobi           the parallel variant under --certificate span (the engine's count)
    mpi K0 M         K0 Jacobi sweeps, then cycles of one max sweep and M sweeps of its greedy policy
    gmres K0 R       K0 Jacobi sweeps, then one GMRES(R) cycle on each greedy policy's linear system
    anderson M       Anderson acceleration over the last M iterates of the max sweep
    aggregate K0 G E K0 Jacobi sweeps, then every E-th max sweep one adaptive aggregation step
                     (Bertsekas and Castanon 1989): rows grouped into G bins of the sweep's change,
                     the greedy policy's error solved on the bins (two products counted: the
                     policy's matrix with the iterate, for the residual, and with the bins)

--trace prints each max sweep's change range; --warm-grid G starts from grid G's span-certified
Jacobi solution, interpolated (each dimension of --grid must have 2 n - 1 of G's n centres).

Example: bench/accelerated_iterations.py --fuzzyq build/tools/fuzzyq/fuzzyq --grid 41,41,21,21 mpi 30 10
Needs Debian's python3-numpy and python3-scipy (/usr/bin/python3).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def load_table(fuzzyq, problem, grid):
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "table")
        cmd = [fuzzyq, "--quiet", "compile", "--problem", problem, "--layout", "csr", "--out", out]
        if grid:
            cmd += ["--grid", grid]
        subprocess.run(cmd, check=True)
        meta = json.load(open(os.path.join(out, "table.json")))
        arr = {k: np.load(os.path.join(out, v)) for k, v in meta["files"].items()}
    F = sp.csr_matrix((arr["weight"], arr["col"].astype(np.int64), arr["row_ptr"].astype(np.int64)),
                      shape=(meta["rows"], meta["states"]))
    return F, arr["reward"], ~arr["terminal"].astype(bool), meta, arr


def span_solution(F, R, live, actions, gamma, bound):
    """Jacobi from 0 to the span certificate; the certified midpoint (as the engine's)."""
    theta = np.zeros(R.size)
    while True:
        new = np.where(live, R + gamma * (F @ theta.reshape(-1, actions)).max(axis=1), R)
        d = new - theta
        low, high = d.min(), d.max()
        if not live.all():
            low, high = min(low, 0.0), max(high, 0.0)
        if gamma * (high - low) / (2 * (1 - gamma)) <= bound:
            return new + gamma * (high + low) / (2 * (1 - gamma))
        theta = new


def refine(theta, coarse, fine, actions):
    """Multilinear interpolation onto a grid with a centre between each two coarse ones."""
    t = theta.reshape(coarse + [actions])
    for axis, (n, f) in enumerate(zip(coarse, fine)):
        if f != 2 * n - 1:
            sys.exit(f"--warm-grid: dimension {axis + 1} has {n} centres, --grid {f}: need {2 * n - 1}")
        at = lambda s: tuple(s if i == axis else slice(None) for i in range(t.ndim))
        out = np.empty(t.shape[:axis] + (f,) + t.shape[axis + 1:])
        out[at(slice(0, None, 2))] = t
        out[at(slice(1, None, 2))] = 0.5 * (t[at(slice(0, -1))] + t[at(slice(1, None))])
        t = out
    return t.reshape(-1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fuzzyq", required=True)
    ap.add_argument("--problem", default="navigation-uniform")
    ap.add_argument("--grid", help="centres per dimension, as fuzzyq's --grid")
    ap.add_argument("--gamma", type=float, default=0.98,
                    help="the problem's discount (a table does not record it; 0.98: the navigation problems)")
    ap.add_argument("--bound", type=float, default=0.49)
    ap.add_argument("--max-sweeps", type=int, default=1000)
    ap.add_argument("--trace", action="store_true", help="print each max sweep's smallest and largest change")
    ap.add_argument("--warm-grid", help="start from this coarser grid's solution, interpolated")
    ap.add_argument("method", choices=["jacobi", "mpi", "gmres", "anderson", "aggregate"])
    ap.add_argument("args", type=int, nargs="*")
    a = ap.parse_args()
    gamma = a.gamma
    if a.warm_grid and not a.grid:
        ap.error("--warm-grid needs --grid")
    F, R, live, meta, arr = load_table(a.fuzzyq, a.problem, a.grid)
    rows, states = meta["rows"], meta["states"]
    m = rows // states
    ptr = arr["row_ptr"].astype(np.int64)
    col = arr["col"].astype(np.int64)
    owner = np.repeat(np.arange(rows), np.diff(ptr))
    count = {"max": 0, "policy": 0}

    def max_sweep(theta):
        count["max"] += 1
        q = F @ theta.reshape(states, m)
        return np.where(live, R + gamma * q.max(axis=1), R), q.argmax(axis=1)

    def certified(theta, new):
        d = new - theta
        low, high = d.min(), d.max()
        if a.trace:
            print(f"sweep {count['max']}: change in [{low:.6g}, {high:.6g}]")
        if not live.all():
            low, high = min(low, 0.0), max(high, 0.0)
        return gamma * (high - low) / (2 * (1 - gamma)) <= a.bound

    def policy_matrix(act):  # row r -> sum_k w_k theta[col_k, act[r]], zero on terminal rows
        return sp.csr_matrix((arr["weight"] * live[owner], col * m + act[owner], ptr), shape=(rows, rows))

    def aggregation_step(x, act, groups):
        # The error e = theta_pi - x of the greedy policy's value solves (I - gamma P) e = r with
        # r = R + gamma P x - x; e is sought constant on bins of r (where r is alike, so is e's
        # slow part) by a Galerkin projection onto the bins' indicators W.
        P = policy_matrix(act)
        r = np.where(live, R + gamma * (P @ x), R) - x
        count["policy"] += 1
        lo, hi = r.min(), r.max()
        if hi <= lo:
            return x
        b = np.minimum(((r - lo) / (hi - lo) * groups).astype(np.int64), groups - 1)
        W = sp.csr_matrix((np.ones(rows), b, np.arange(rows + 1)), shape=(rows, groups))
        PW = P @ W
        count["policy"] += 1
        A = (W.T @ (W - gamma * PW)).toarray()
        y = np.linalg.lstsq(A, W.T @ r, rcond=None)[0]
        return x + W @ y

    theta = np.zeros(rows)
    if a.warm_grid:
        cF, cR, clive, _, _ = load_table(a.fuzzyq, a.problem, a.warm_grid)
        coarse = span_solution(cF, cR, clive, m, gamma, a.bound)
        theta = refine(coarse, [int(n) for n in a.warm_grid.split(",")], [int(n) for n in a.grid.split(",")], m)
    history = []
    while count["max"] < a.max_sweeps:
        new, act = max_sweep(theta)
        if certified(theta, new):
            print(json.dumps({"method": a.method, "args": a.args, "grid": a.grid, "warm_grid": a.warm_grid,
                              "max_sweeps": count["max"],
                              "policy_sweeps_or_products": count["policy"]}))
            return 0
        if a.method == "jacobi" or (a.method in ("mpi", "gmres", "aggregate") and count["max"] < a.args[0]):
            theta = new
        elif a.method == "mpi":
            P = policy_matrix(act)
            theta = new
            for _ in range(a.args[1]):
                theta = R + gamma * (P @ theta)
                count["policy"] += 1
        elif a.method == "gmres":
            P = policy_matrix(act)

            def product(v):
                count["policy"] += 1
                return v - gamma * (P @ v)
            op = spla.LinearOperator((rows, rows), matvec=product)
            theta, _ = spla.gmres(op, R, x0=new, tol=1e-12, restart=a.args[1], maxiter=1)
        elif a.method == "aggregate":
            theta = new
            if (count["max"] - a.args[0]) % a.args[2] == 0:
                theta = aggregation_step(new, act, a.args[1])
        else:  # Anderson over the last args[0] iterates
            history.append((theta.copy(), new.copy()))
            history = history[-(a.args[0] + 1):]
            if len(history) < 2:
                theta = new
                continue
            res = [g - x for x, g in history]
            dF = np.stack([res[i + 1] - res[i] for i in range(len(res) - 1)], 1)
            dG = np.stack([history[i + 1][1] - history[i][1] for i in range(len(history) - 1)], 1)
            coef, *_ = np.linalg.lstsq(dF - dF.mean(0), res[-1] - res[-1].mean(), rcond=None)
            theta = history[-1][1] - dG @ coef
    print(f"no certificate within {a.max_sweeps} max sweeps", file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
