#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Merges the JSON files bench/run_all.sh writes into report.json, prints the markdown tables of
docs/PERFORMANCE.md (also to tables.md), and draws ns/row against grid size.

    /usr/bin/python3 bench/report.py bench/results [--plot docs/perf-ns-per-row.png]
"""
import argparse
import json
import os
import platform
import iteration_table  # noqa: E402  (beside this script)


def load(path):
    with open(path) as f:
        return json.load(f)


def medians(doc):
    """Benchmarks by name: the median aggregate where there are repetitions, else the run."""
    out = {}
    for b in doc["benchmarks"]:
        if b.get("aggregate_name", "median") != "median":
            continue
        out[b["run_name"]] = b
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--plot")
    args = ap.parse_args()
    r = args.results
    limits = medians(load(os.path.join(r, "limits.json")))
    sweep = medians(load(os.path.join(r, "sweep.json")))
    solve = medians(load(os.path.join(r, "solve.json")))
    iters = medians(load(os.path.join(r, "iterations.json")))
    paper = medians(load(os.path.join(r, "paper.json")))
    scipy = {s["grid"]: s for s in load(os.path.join(r, "scipy.json"))["scipy"]}
    context = load(os.path.join(r, "sweep.json"))["context"]

    fma2 = limits["BM_peak_fma/2/iterations:3/real_time"]["lane_fma/s"]
    fma1 = limits["BM_peak_fma/1/iterations:3/real_time"]["lane_fma/s"]
    bw2 = limits["BM_triad_bandwidth/2/iterations:1/real_time"]["bytes/s"]
    floor2 = 144 / fma2 * 1e9
    # The split9 row with only the corner work every body has to do, in L1 (BM_row_floor).
    row_floor = {t: limits.get(f"BM_row_floor/threads:{t}/corners:16/action8:1/form:0/iterations:1/real_time")
                 for t in (1, 2)}

    lines = []
    emit = lines.append
    emit(f"Machine: {context.get('num_cpus')} CPUs at {context.get('mhz_per_cpu')} MHz (as reported), "
         f"{platform.platform()}; run {context.get('date')}.")
    emit(f"Limits measured in the same run: peak FMA {fma1 / 1e9:.1f} G lane-FMA/s on 1 thread, "
         f"{fma2 / 1e9:.1f} G on 2 (the FMA floor of a 16-corner, 9-action row: {floor2:.2f} ns/row); "
         f"triad bandwidth {bw2 / 1e9:.1f} GB/s on 2 threads.")
    l1 = limits.get("BM_l1_load_bandwidth/2/iterations:3/real_time")
    if l1:
        emit(f"L1 loads: {l1['bytes/s per thread'] / 1e9:.0f} GB/s per thread on 2 threads "
             f"(a row's 1152 bytes of theta: {l1['l1_floor_ns_per_row']:.2f} ns/row on 2 threads).")
    if row_floor[1] and row_floor[2]:
        emit(f"Row floor (a split9 row with nothing but its 16 corners' work, in L1): "
             f"{row_floor[1]['ns_per_row']:.2f} ns/row on 1 thread, {row_floor[2]['ns_per_row']:.2f} on 2.")
    emit("")
    emit("| grid | rows | layout | bytes/row | ns/row 1 thr | ns/row 2 thr | 1->2 speedup | "
         "x FMA floor | table GB/s (2 thr) | SciPy ns/row | speedup vs SciPy |")
    emit("|---|---|---|---|---|---|---|---|---|---|---|")
    layouts = ["csr", "csr-float", "stencil/row-major", "stencil/split9"]
    plot = {}
    for g, grid in enumerate(["9x9x3x3", "21x21x11x11", "41x41x21x21", "61x61x31x31"]):
        for l, name in enumerate(layouts):
            one = sweep.get(f"BM_jacobi/grid:{g}/layout:{l}/threads:1/real_time")
            two = sweep.get(f"BM_jacobi/grid:{g}/layout:{l}/threads:2/real_time")
            if not one or not two:
                continue
            rows = round(two["rows/s"] * two["real_time"] * 1e-9)
            ns1, ns2 = one["ns_per_row"], two["ns_per_row"]
            sc = scipy.get(grid)
            emit(f"| {grid} | {rows} | {name} | {two['bytes_per_row']:.0f} | {ns1:.2f} | {ns2:.2f} | "
                 f"{ns1 / ns2:.2f} | {ns2 / floor2:.1f} | {two['table_bytes/s'] / 1e9:.1f} | "
                 f"{sc['ns_per_row']:.0f} | {sc['ns_per_row'] / ns2:.0f}x |" if sc else
                 f"| {grid} | {rows} | {name} | {two['bytes_per_row']:.0f} | {ns1:.2f} | {ns2:.2f} | "
                 f"{ns1 / ns2:.2f} | {ns2 / floor2:.1f} | {two['table_bytes/s'] / 1e9:.1f} | - | - |")
            plot.setdefault(name, []).append((rows, ns2))
        if grid in scipy:
            plot.setdefault("SciPy (1 thread)", []).append((scipy[grid]["rows"], scipy[grid]["ns_per_row"]))
    emit("")
    emit("Serial (Gauss-Seidel) sweep against the 1-thread Jacobi sweep, same layout:")
    emit("")
    emit("| grid | layout | serial ns/row | Jacobi 1-thread ns/row | ratio |")
    emit("|---|---|---|---|---|")
    for g, grid in enumerate(["9x9x3x3", "21x21x11x11", "41x41x21x21", "61x61x31x31"]):
        for l, name in enumerate(layouts):
            gs = sweep.get(f"BM_gauss_seidel/grid:{g}/layout:{l}/real_time")
            j1 = sweep.get(f"BM_jacobi/grid:{g}/layout:{l}/threads:1/real_time")
            if gs and j1:
                emit(f"| {grid} | {name} | {gs['ns_per_row']:.2f} | {j1['ns_per_row']:.2f} | "
                     f"{gs['ns_per_row'] / j1['ns_per_row']:.2f} |")
    emit("")
    emit("Full solves at 41x41x21x21 (stencil, gamma 0.98, delta 0.01), one run each:")
    emit("")
    emit("| variant | threads | iterations | seconds | ns/row per sweep |")
    emit("|---|---|---|---|---|")
    for key, b in solve.items():
        if key.startswith("BM_solve41"):
            variant = "serial" if "serial:1" in key else "parallel"
            threads = key.split("threads:")[1].split("/")[0]
            emit(f"| {variant} | {threads} | {b['iterations']:.0f} | {b['real_time']:.1f} | "
                 f"{b['ns_per_row']:.2f} |")
    for key, b in solve.items():
        if key.startswith("BM_compile"):
            emit(f"\nCompile ({key.split('/')[1]}, {key.split('/')[2]}): {b['rows/s'] / 1e6:.2f} M rows/s "
                 f"({b['label']}).")
    pe = paper.get("BM_paper_experiment/real_time")
    if pe:
        emit(f"\nThe paper's experiment end to end (compile + parallel + serial): {pe['real_time']:.1f} ms "
             f"(median).")
    emit("")
    emit(iteration_table.table(iters.values()))
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(r, "tables.md"), "w") as f:
        f.write(text + "\n")
    report = {"limits": limits, "sweep": sweep, "solve": solve, "iterations": iters, "paper": paper,
              "scipy": scipy, "context": context}
    with open(os.path.join(r, "report.json.tmp"), "w") as f:
        json.dump(report, f, indent=1)
    os.replace(os.path.join(r, "report.json.tmp"), os.path.join(r, "report.json"))

    if args.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for name, pts in plot.items():
            pts.sort()
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=name +
                    ("" if name.startswith("SciPy") else " (2 threads)"))
        ax.axhline(floor2, color="gray", linestyle="--", label="FMA floor (2 threads)")
        if row_floor[2]:
            ax.axhline(row_floor[2]["ns_per_row"], color="black", linestyle=":",
                       label="row floor: corner work only, in L1 (2 threads)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("rows (states x 9 actions)")
        ax.set_ylabel("ns per row per Jacobi sweep")
        ax.set_title("fuzzy Q-iteration sweep cost, navigation problem")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.plot + ".tmp.png", dpi=120)
        os.replace(args.plot + ".tmp.png", args.plot)


if __name__ == "__main__":
    main()
