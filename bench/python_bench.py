#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The Python module against the command line, in one run on this machine, the CPU named:

    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py --build build [--out F.json]

- the 41 x 41 x 21 x 21 navigation grid solved (parallel, to the paper's delta) from Python and
  by `fuzzyq solve`, interleaved rounds, the median seconds per sweep of each (the same library,
  so the two should be within a few per cent: the module adds nothing inside the sweeps);
- the compile's rows per second of the car on the hill on a 301 x 301 grid, three ways: written
  in numpy (examples/python/car_on_hill.py, called once per block of 16,384 rows), as a problem
  file of expressions (problems/car-on-hill-expr.toml, muParser) and the built-in C++ model.

About 3 minutes on 2 cores. Prints a Markdown table; --out keeps every figure as JSON.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

import fuzzyq

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "examples", "python"))
import car_on_hill  # noqa: E402

sys.path.insert(0, HERE)
from headline import cpu  # noqa: E402


def cli_sweep(program, work, threads):
    out = os.path.join(work, "s")
    subprocess.run([program, "-q", "solve", "--problem", "navigation-uniform", "--grid",
                    "41,41,21,21", "--variant", "parallel", "--threads", str(threads), "--out",
                    out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    v = json.load(open(os.path.join(out, "results.json")))["variants"]["parallel"]
    return v["seconds"]["solve"] / v["iterations"], v["iterations"]


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--out")
    a = ap.parse_args()
    program = os.path.join(a.build, "tools", "fuzzyq", "fuzzyq")
    threads = os.cpu_count()
    r = {"cpu": cpu(), "threads": threads}

    grid = fuzzyq.problem("navigation-uniform").with_grid([41, 41, 21, 21])
    py, cli = [], []
    with tempfile.TemporaryDirectory() as work:
        for _ in range(a.rounds):
            s = fuzzyq.solve(grid, "parallel", threads=threads)
            py.append(s.seconds / s.iterations)
            sweep, iterations = cli_sweep(program, work, threads)
            cli.append(sweep)
            assert iterations == s.iterations, (iterations, s.iterations)
    r["navigation_41"] = {
        "rows": grid.states * 9, "iterations": s.iterations,
        "python_ms_per_sweep": [1e3 * t for t in py], "cli_ms_per_sweep": [1e3 * t for t in cli],
        "python_over_cli": statistics.median(py) / statistics.median(cli)}

    models = {"numpy": car_on_hill.problem,
              "expressions": fuzzyq.problem_file(os.path.join(HERE, "..", "problems",
                                                              "car-on-hill-expr.toml")),
              "built-in": fuzzyq.problem("car-on-hill")}
    rates = {name: [] for name in models}
    for _ in range(a.rounds):
        for name, p in models.items():
            q = p.with_grid([301, 301])
            s = fuzzyq.solve(q, "parallel", max_iter=1, threads=threads)
            rates[name].append(q.states * 2 / s.compile_seconds)
    r["car_on_hill_301_compile_rows_per_s"] = rates
    medians = {name: statistics.median(v) for name, v in rates.items()}
    r["numpy_over_expressions"] = medians["numpy"] / medians["expressions"]

    c, n = r["cpu"], r["navigation_41"]
    print(f"CPU: {c['model']} ({c['vector']}), {threads} threads\n")
    print("| measure | Python | command line / other |\n|---|---|---|")
    print(f"| navigation 41 x 41 x 21 x 21, parallel, {n['iterations']} sweeps: ms per sweep "
          f"(median of {a.rounds}) | {statistics.median(n['python_ms_per_sweep']):.1f} | "
          f"{statistics.median(n['cli_ms_per_sweep']):.1f} (Python / CLI "
          f"{n['python_over_cli']:.3f}) |")
    print(f"| car on the hill 301 x 301, compile rows/s: numpy model | {medians['numpy']:.3g} | "
          f"expressions {medians['expressions']:.3g}, built-in {medians['built-in']:.3g} "
          f"(numpy / expressions {r['numpy_over_expressions']:.2f}) |")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(r, f, indent=1)


if __name__ == "__main__":
    main()
