#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The headline numbers of docs/PERFORMANCE.md (and the README), measured in one run on this
machine with the shipped command line, the CPU named:

    /usr/bin/python3 bench/headline.py --build build [--out headline.json]

- the paper's experiment end to end (compile + parallel and serial side by side), median of 7;
- one Jacobi sweep of the 41 x 41 x 21 x 21 grid on 2 threads in each sweep order, timed by the
  planner (--plan measure) on the solve's own sweeps, and the SciPy sweep on the same table
  (bench/scipy_baseline.py);
- the 41 grid solved to the certified bound 0.49 (parallel-self, and the parallel variant under
  the span certificate, each cold and from a 21 x 21 x 11 x 11 warm start, its coarse solve
  counted; block-gs-self in the warm start's value order, its coarse grid solved by itself and
  by the parallel variant under the span certificate, --warm-variant parallel);
- one Jacobi sweep of a smooth 4-D map of about 1 M rows per action count (2, 3, 9, 25) by the
  default plan, beside the SciPy sweep of the same table;
- the compile's rows per second at that size;
- the floors of the same run: the FMA rate and the row skeleton (bench/limits_bench.cpp).

FUZZYQ_CPU=avx2 (or baseline) measures that copy of the kernels on a machine with more.

About 4 minutes on 2 cores. Prints a Markdown table; --out keeps every figure as JSON.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile


# The action counts of the per-shape lines (4-D smooth maps).
SHAPE_ACTIONS = (2, 3, 9, 25)


def cpu():
    info = open("/proc/cpuinfo").read().split("\n\n")[0]
    fields = {k.strip(): v.strip() for k, v in (line.split(":", 1) for line in info.splitlines() if ":" in line)}
    flags = fields.get("flags", "").split()
    name = fields.get("model name", "?").strip()
    width = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "SSE"
    return {"model": name, "vector": width, "fma": "fma" in flags, "cores": os.cpu_count()}


def solve(fuzzyq, work, *args, name="s"):
    out = os.path.join(work, name)
    subprocess.run([fuzzyq, "-q", "solve", "--out", out, *args], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return json.load(open(os.path.join(out, "results.json")))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--out")
    a = ap.parse_args()
    fuzzyq = os.path.join(a.build, "tools", "fuzzyq", "fuzzyq")
    limits = os.path.join(a.build, "bench", "fuzzyq_bench_limits")
    here = os.path.dirname(os.path.abspath(__file__))
    r = {"cpu": cpu()}
    with tempfile.TemporaryDirectory() as work:
        # The paper's experiment: compile + the longer of the two variants (they run side by side).
        runs = []
        for _ in range(7):
            d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--variant", "both")
            v = d["variants"]
            runs.append(d["compile"]["seconds"] +
                        max(v["parallel"]["seconds"]["solve"], v["serial"]["seconds"]["solve"]))
            counts = (v["parallel"]["iterations"], v["serial"]["iterations"])
        r["paper_ms"] = 1e3 * statistics.median(runs)
        r["paper_ms_range"] = [1e3 * min(runs), 1e3 * max(runs)]
        r["paper_iterations"] = counts

        # One sweep of the 41 grid in each order, timed by the planner.
        d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--grid", "41,41,21,21",
                  "--variant", "parallel", "--threads", "2", "--plan", "measure", "--max-iter",
                  "20")
        rows = d["compile"]["rows"]
        p = d["variants"]["parallel"]["plan"]
        best = {}
        for m in p["measured"]:
            best[m["body"]] = min([best.get(m["body"], 1e9)] + list(m["seconds"]))
        r["sweep_ns_per_row"] = {k: 1e9 * s / rows for k, s in best.items()}
        r["sweep_chosen"] = p["body"]
        r["cpu_target"] = p.get("cpu_target", "?")
        r["compile_rows_per_s"] = d["compile"]["rows_per_second"]
        scipy = os.path.join(work, "scipy.json")
        subprocess.run(["/usr/bin/python3", os.path.join(here, "scipy_baseline.py"), "--fuzzyq",
                        fuzzyq, "--grids", "41x41x21x21", "--repeat", "3", "--out", scipy],
                       check=True, stdout=subprocess.DEVNULL)
        r["scipy_ns_per_row"] = json.load(open(scipy))["scipy"][0]["ns_per_row"]

        # One line per action count: a smooth 4-D map of about 1 M rows (plan_estimate.py's
        # shape_file), the default plan's Jacobi sweep (30 sweeps, 2 threads) against SciPy's
        # sweep of the same table.
        sys.path.insert(0, here)
        from plan_estimate import shape_file
        paths = []
        for m in SHAPE_ACTIONS:
            paths.append(os.path.join(work, f"shape-4d-{m}a.toml"))
            with open(paths[-1], "w") as f:
                f.write(shape_file(4, m, 1e6))
        scipy = os.path.join(work, "scipy-shapes.json")
        subprocess.run(["/usr/bin/python3", os.path.join(here, "scipy_baseline.py"), "--fuzzyq",
                        fuzzyq, "--grids", "", "--repeat", "3", "--out", scipy,
                        *[arg for path in paths for arg in ("--problem-file", path)]],
                       check=True, stdout=subprocess.DEVNULL)
        scipy_shapes = json.load(open(scipy))["scipy"]
        r["shapes"] = []
        for m, path, theirs in zip(SHAPE_ACTIONS, paths, scipy_shapes):
            table = os.path.join(work, f"table-{m}")
            subprocess.run([fuzzyq, "-q", "compile", "--problem-file", path, "--out", table],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            d = solve(fuzzyq, work, "--problem-file", path, "--table", table, "--variant",
                      "parallel", "--threads", "2", "--max-iter", "30", "--delta", "1e-300")
            v = d["variants"]["parallel"]
            ours = 1e9 * v["seconds"]["solve"] / v["iterations"] / d["compile"]["rows"]
            r["shapes"].append({"actions": m, "rows": d["compile"]["rows"], "ns_per_row": ours,
                                "body": f"{d['compile']['layout']}/{v['plan']['body']}",
                                "scipy_ns_per_row": theirs["ns_per_row"]})

        # The certified solve to 0.49.
        d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--grid", "41,41,21,21",
                  "--variant", "parallel-self", "--threads", "2", "--bound", "0.49")
        v = d["variants"]["parallel-self"]
        r["certified_self"] = {"seconds": v["seconds"]["solve"], "iterations": v["iterations"]}
        d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--grid", "41,41,21,21",
                  "--variant", "parallel-self", "--threads", "2", "--bound", "0.49",
                  "--warm-grid", "21,21,11,11")
        v = d["variants"]["parallel-self"]
        warm = d["warm_start"]["parallel-self"]["seconds"]
        r["certified_self_warm"] = {"seconds": v["seconds"]["solve"] + warm,
                                    "iterations": v["iterations"]}
        # The same under the span certificate (the parallel variant: docs/PERFORMANCE.md).
        span = ["--variant", "parallel", "--threads", "2", "--bound", "0.49",
                "--certificate", "span"]
        d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--grid", "41,41,21,21", *span)
        v = d["variants"]["parallel"]
        r["certified_span"] = {"seconds": v["seconds"]["solve"], "iterations": v["iterations"]}
        d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--grid", "41,41,21,21", *span,
                  "--warm-grid", "21,21,11,11")
        v = d["variants"]["parallel"]
        warm = d["warm_start"]["parallel"]["seconds"]
        r["certified_span_warm"] = {"seconds": v["seconds"]["solve"] + warm,
                                    "iterations": v["iterations"]}
        # Block Gauss-Seidel (2 blocks) in the warm start's value order (fuzzyq/value_order.hpp).
        d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--grid", "41,41,21,21",
                  "--variant", "block-gs-self", "--threads", "2", "--bound", "0.49",
                  "--serial-order", "value", "--warm-grid", "21,21,11,11")
        v = d["variants"]["block-gs-self"]
        warm = d["warm_start"]["block-gs-self"]["seconds"]
        r["certified_value_warm"] = {"seconds": v["seconds"]["solve"] + warm,
                                     "iterations": v["iterations"]}
        # The same with the coarse grid solved by the parallel variant under the span certificate
        # (--warm-variant parallel): its compile and solve and the interpolation counted.
        d = solve(fuzzyq, work, "--problem", "navigation-uniform", "--grid", "41,41,21,21",
                  "--variant", "block-gs-self", "--threads", "2", "--bound", "0.49",
                  "--serial-order", "value", "--warm-grid", "21,21,11,11",
                  "--warm-variant", "parallel")
        v = d["variants"]["block-gs-self"]
        warm = d["warm_start"]["block-gs-self"]["seconds"]
        r["certified_value_span_start"] = {"seconds": v["seconds"]["solve"] + warm,
                                           "iterations": v["iterations"]}

    out = subprocess.run([limits, "--benchmark_format=json",
                          "--benchmark_filter=BM_peak_fma/2|BM_row_floor/threads:2/corners:16/"
                          "action8:1/form:0"], check=True, capture_output=True, text=True).stdout
    for b in json.loads(out)["benchmarks"]:
        if b["name"].startswith("BM_peak_fma"):
            r["fma_floor_ns_per_row"] = b["fma_floor_ns_per_row"]
        else:
            r["row_floor_ns_per_row"] = b["ns_per_row"]

    c = r["cpu"]
    s = r["sweep_ns_per_row"]
    fastest = min(s.values())
    print(f"CPU: {c['model']}, {c['cores']} cores, {c['vector']}"
          f"{' and FMA' if c['fma'] else ''} (/proc/cpuinfo); the kernels' {r['cpu_target']} copy; "
          f"`bench/headline.py`\n")
    print("| measure | value |\n|---|---|")
    print(f"| the paper's experiment end to end (compile + parallel and serial side by side; "
          f"{r['paper_iterations'][0]} / {r['paper_iterations'][1]} iterations) | "
          f"{r['paper_ms']:.1f} ms (median of 7; {r['paper_ms_range'][0]:.1f} to "
          f"{r['paper_ms_range'][1]:.1f}) |")
    for body in sorted(s):
        mark = " (the plan's choice)" if body == r["sweep_chosen"] else ""
        print(f"| 41 x 41 x 21 x 21 Jacobi sweep, 2 threads, `{body}`{mark} | {s[body]:.2f} ns/row |")
    print(f"| the SciPy sweep of the same table | {r['scipy_ns_per_row']:.0f} ns/row "
          f"({r['scipy_ns_per_row'] / fastest:.0f}x the fastest order) |")
    for sh in r["shapes"]:
        print(f"| a smooth 4-D map, {sh['actions']} actions ({sh['rows']:,} rows), Jacobi sweep, "
              f"2 threads, `{sh['body']}` (the default plan) | {sh['ns_per_row']:.2f} ns/row "
              f"(SciPy {sh['scipy_ns_per_row']:.0f}: "
              f"{sh['scipy_ns_per_row'] / sh['ns_per_row']:.1f}x) |")
    print(f"| the 41 grid to the certified bound 0.49, parallel-self, 2 threads | "
          f"{r['certified_self']['seconds']:.2f} s ({r['certified_self']['iterations']} sweeps) |")
    warm_row = ("| the same from a 21 x 21 x 11 x 11 warm start (its compile, solve and "
                "interpolation counted) | ")
    print(warm_row + f"{r['certified_self_warm']['seconds']:.2f} s "
          f"({r['certified_self_warm']['iterations']} sweeps) |")
    print(f"| the 41 grid to the certified bound 0.49, parallel, `--certificate span` | "
          f"{r['certified_span']['seconds']:.2f} s ({r['certified_span']['iterations']} sweeps) |")
    print(warm_row + f"{r['certified_span_warm']['seconds']:.2f} s "
          f"({r['certified_span_warm']['iterations']} sweeps) |")
    print("| the 41 grid to the certified bound 0.49, block-gs-self, `--serial-order value` from "
          "a 21 x 21 x 11 x 11 warm start (its compile, solve and interpolation counted) | "
          f"{r['certified_value_warm']['seconds']:.2f} s "
          f"({r['certified_value_warm']['iterations']} sweeps) |")
    print(f"| the same, the coarse grid solved by the parallel variant under the span certificate "
          f"(`--warm-variant parallel`) | "
          f"{r['certified_value_span_start']['seconds']:.2f} s "
          f"({r['certified_value_span_start']['iterations']} sweeps) |")
    print(f"| compile at 41 x 41 x 21 x 21 (the navigation model, dopri5) | "
          f"{r['compile_rows_per_s'] / 1e6:.2f} M rows/s |")
    print(f"| floor: the FMA rate, 144 multiply-adds per row, 2 threads | "
          f"{r['fma_floor_ns_per_row']:.2f} ns/row |")
    print(f"| floor: a row's corner work alone, in L1 (`BM_row_floor`), 2 threads | "
          f"{r['row_floor_ns_per_row']:.2f} ns/row |")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(r, f, indent=2)


if __name__ == "__main__":
    sys.exit(main())
