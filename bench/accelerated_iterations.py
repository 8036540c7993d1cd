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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fuzzyq", required=True)
    ap.add_argument("--problem", default="navigation-uniform")
    ap.add_argument("--grid", help="centres per dimension, as fuzzyq's --grid")
    ap.add_argument("--gamma", type=float, default=0.98,
                    help="the problem's discount (a table does not record it; 0.98: the navigation problems)")
    ap.add_argument("--bound", type=float, default=0.49)
    ap.add_argument("--max-sweeps", type=int, default=1000)
    ap.add_argument("method", choices=["jacobi", "mpi", "gmres", "anderson"])
    ap.add_argument("args", type=int, nargs="*")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "table")
        cmd = [a.fuzzyq, "--quiet", "compile", "--problem", a.problem, "--layout", "csr", "--out", out]
        if a.grid:
            cmd += ["--grid", a.grid]
        subprocess.run(cmd, check=True)
        meta = json.load(open(os.path.join(out, "table.json")))
        arr = {k: np.load(os.path.join(out, v)) for k, v in meta["files"].items()}
    gamma = a.gamma
    rows, states = meta["rows"], meta["states"]
    m = rows // states
    ptr = arr["row_ptr"].astype(np.int64)
    col = arr["col"].astype(np.int64)
    F = sp.csr_matrix((arr["weight"], col, ptr), shape=(rows, states))
    R, live = arr["reward"], ~arr["terminal"].astype(bool)
    owner = np.repeat(np.arange(rows), np.diff(ptr))
    count = {"max": 0, "policy": 0}

    def max_sweep(theta):
        count["max"] += 1
        q = F @ theta.reshape(states, m)
        return np.where(live, R + gamma * q.max(axis=1), R), q.argmax(axis=1)

    def certified(theta, new):
        d = new - theta
        low, high = d.min(), d.max()
        if not live.all():
            low, high = min(low, 0.0), max(high, 0.0)
        return gamma * (high - low) / (2 * (1 - gamma)) <= a.bound

    def policy_matrix(act):  # row r -> sum_k w_k theta[col_k, act[r]], zero on terminal rows
        return sp.csr_matrix((arr["weight"] * live[owner], col * m + act[owner], ptr), shape=(rows, rows))

    theta = np.zeros(rows)
    history = []
    while count["max"] < a.max_sweeps:
        new, act = max_sweep(theta)
        if certified(theta, new):
            print(json.dumps({"method": a.method, "args": a.args, "grid": a.grid, "max_sweeps": count["max"],
                              "policy_sweeps_or_products": count["policy"]}))
            return 0
        if a.method == "jacobi" or (a.method in ("mpi", "gmres") and count["max"] < a.args[0]):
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
