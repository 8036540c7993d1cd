#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""How often a Gauss-Seidel row reads what the rows just before it wrote.

The serial sweep updates theta in place, row by row. Row (i, j) reads theta at its corners; when
its own state i is a corner with nonzero weight and j > 0, it reads theta(i, 0..j-1), written by
the rows immediately before it, so it cannot start until they finish. That chain exposes the
latency of a row, which the parallel sweep's independent rows hide. This script counts such rows
per grid, from the CSR table that `fuzzyq compile --layout csr` writes, to set beside the serial /
1-thread Jacobi ratios of docs/PERFORMANCE.md.

    bench/serial_dependencies.py --fuzzyq build/tools/fuzzyq/fuzzyq [--grids 9x9x3x3,21x21x11x11]

Needs Debian's python3-numpy (/usr/bin/python3).
"""
import argparse
import json
import subprocess
import sys
import tempfile

import numpy as np


def fractions(fuzzyq, grid):
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [fuzzyq, "-q", "compile", "--layout", "csr", "--out", tmp]
        if grid != "9x9x3x3":  # the paper's own centers
            cmd += ["--grid", grid.replace("x", ",")]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        actions = len(json.load(open(f"{tmp}/table.json"))["actions"])
        row_ptr = np.load(f"{tmp}/row_ptr.npy").astype(np.int64)
        col = np.load(f"{tmp}/col.npy")
        weight = np.load(f"{tmp}/weight.npy")
    rows = len(row_ptr) - 1
    row_of_entry = np.repeat(np.arange(rows), np.diff(row_ptr))
    own = (col == row_of_entry // actions) & (weight > 0)
    reads_own = np.zeros(rows, dtype=bool)
    reads_own[row_of_entry[own]] = True
    after_first = np.arange(rows) % actions > 0
    return rows, reads_own.mean(), (reads_own & after_first).mean()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fuzzyq", required=True, help="the fuzzyq binary")
    parser.add_argument("--grids", default="9x9x3x3,21x21x11x11,41x41x21x21")
    args = parser.parse_args()
    print("| grid | rows | own state a corner | and j > 0 (waits on the rows before) |")
    print("|---|---|---|---|")
    for grid in args.grids.split(","):
        rows, own, waits = fractions(args.fuzzyq, grid)
        print(f"| {grid} | {rows} | {own:.1%} | {waits:.1%} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
