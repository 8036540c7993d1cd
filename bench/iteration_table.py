#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Prints the iteration-count table (markdown) from the Google Benchmark JSON of
fuzzyq_bench_iterations:

    build/bench/fuzzyq_bench_iterations --benchmark_out=it.json --benchmark_out_format=json
    /usr/bin/python3 bench/iteration_table.py it.json
"""
import json
import sys


def table(benchmarks):
    rows = {}
    for b in benchmarks:
        if b.get("run_type") == "aggregate":
            continue
        key = (b["label"], b["gamma"])
        rows.setdefault(key, {})[b["delta"]] = (b["parallel_iterations"], b["serial_iterations"],
                                                b["serial_matlab_iterations"])
    lines = ["Iterations to ||theta_tau - theta_tau-1||_inf <= delta from theta_0 = 0, on each "
             "problem's own grid: parallel / serial (row order, c) / serial (toolbox order, matlab).",
             "",
             "| problem | gamma | delta = 0.1 | 0.01 | 0.001 |",
             "|---|---|---|---|---|"]
    for (problem, gamma), row in sorted(rows.items()):
        cells = " | ".join("{:.0f} / {:.0f} / {:.0f}".format(*row[d]) for d in sorted(row, reverse=True))
        lines.append(f"| {problem} | {gamma:g} | {cells} |")
    return "\n".join(lines)


if __name__ == "__main__":
    with open(sys.argv[1]) as f:
        print(table(json.load(f)["benchmarks"]))
