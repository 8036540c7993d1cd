#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""How good the sweep planner's estimate is: for every shipped problem file and a smooth map of
every shape (d state dimensions x M actions), the Jacobi sweep the estimate picks
(`--plan estimate`) against every sweep it could have run (each sweep order on the stencil table,
and the CSR table), measured on this machine, the CPU named:

    /usr/bin/python3 bench/plan_estimate.py --build build [--rounds 3] [--out estimate.json]

Each table is compiled once per layout and loaded with --table; each candidate runs the same
sweeps (--max-iter, no stop on delta) on 2 threads; a row gives the medians over interleaved
rounds of the solve seconds per sweep, the estimate's choice, the best measured and their ratio.
FUZZYQ_CPU=avx2 measures that copy of the kernels. About 10 minutes on 2 cores.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def cpu():
    info = open("/proc/cpuinfo").read().split("\n\n")[0]
    fields = {k.strip(): v.strip() for k, v in
              (line.split(":", 1) for line in info.splitlines() if ":" in line)}
    flags = fields.get("flags", "").split()
    width = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "SSE"
    return {"model": fields.get("model name", "?"), "vector": width, "cores": os.cpu_count(),
            "kernels": os.environ.get("FUZZYQ_CPU", "best")}


def shape_file(dims, actions, rows):
    """A smooth map of `dims` states and `actions` actions with about `rows` rows: each state
    drifts by a small action-dependent step, so next states lie in the cells around the state's
    own, as a sampled smooth model's do."""
    n = max(3, round((rows / actions) ** (1.0 / dims)))
    names = [f"x{k}" for k in range(dims)]
    nxt = ", ".join(f'"{x} + 0.04*sin(u + {k}) - 0.02*{x}"' for k, x in enumerate(names))
    values = ", ".join(f"{-1 + 2 * j / (actions - 1):.6f}" for j in range(actions))
    states = "".join(f'\n[[state]]\nname = "{x}"\nbounds = [-1, 1]\nafter_step = "clip"\n'
                     f"linspace = {n}\n" for x in names)
    return (f'description = "a smooth {dims}-D map with {actions} actions"\n\n[model]\n'
            f'kind = "map"\nname = "shape-{dims}d-{actions}a"\nsample_time = 0.1\n'
            f"next = [{nxt}]\n"
            f'reward = "-({" + ".join(f"{x}*{x}" for x in names)}) - 0.1*u*u"\n'
            f"max_abs_reward = {dims + 0.1}\n{states}\n"
            f'[[action]]\nname = "u"\nvalues = [{values}]\n')


def run(fuzzyq, work, args):
    out = os.path.join(work, "out")
    subprocess.run([fuzzyq, "-q", "solve", "--out", out, *args], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "results.json")) as f:
        return json.load(f)


def per_sweep(record):
    v = record["variants"]["parallel"]
    return v["seconds"]["solve"] / v["iterations"], v["plan"]["body"], record["compile"]["layout"]


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--sweeps", type=int, default=30)
    ap.add_argument("--rows", type=float, default=1e6, help="rows of each shape's map")
    ap.add_argument("--out")
    a = ap.parse_args()
    fuzzyq = os.path.join(a.build, "tools", "fuzzyq", "fuzzyq")
    common = ["--variant", "parallel", "--threads", "2", "--max-iter", str(a.sweeps),
              "--delta", "1e-300"]
    report = {"cpu": cpu(), "sweeps": a.sweeps, "rounds": a.rounds, "problems": []}
    with tempfile.TemporaryDirectory() as work:
        problems = sorted(os.path.join(ROOT, "problems", f)
                          for f in os.listdir(os.path.join(ROOT, "problems"))
                          if f.endswith(".toml"))
        for dims in (2, 4, 6):
            for actions in (2, 3, 9, 25):
                path = os.path.join(work, f"shape-{dims}d-{actions}a.toml")
                with open(path, "w") as f:
                    f.write(shape_file(dims, actions, a.rows))
                problems.append(path)
        for path in problems:
            name = os.path.basename(path)[:-5]
            tables = {}
            for layout in ("stencil", "csr"):
                tables[layout] = os.path.join(work, f"{name}-{layout}")
                run(fuzzyq, work, ["--problem-file", path, "--layout", layout, "--max-iter", "1",
                                   "--variant", "parallel", "--save-table"])
                os.replace(os.path.join(work, "out", "table"), tables[layout])
            record = run(fuzzyq, work, ["--problem-file", path, "--table", tables["stencil"],
                                        "--plan", "estimate", *common])
            candidates = {"stencil/" + o: ["--table", tables["stencil"], "--sweep-order", o]
                          for o in ("rows", "split9", "cells")}
            candidates["csr"] = ["--table", tables["csr"]]
            candidates["estimate"] = ["--table", tables["stencil"], "--plan", "estimate"]
            times = {k: [] for k in candidates}
            chosen = None
            for _ in range(a.rounds):
                for k, extra in candidates.items():
                    try:
                        s, body, layout = per_sweep(run(fuzzyq, work,
                                                        ["--problem-file", path, *extra, *common]))
                    except subprocess.CalledProcessError:
                        times.pop(k, None)  # not offered for this shape (split9 needs 9 actions)
                        continue
                    if k in times:
                        times[k].append(s)
                    if k == "estimate":
                        chosen = f"{layout}/{body}"
            med = {k: statistics.median(v) for k, v in times.items() if v}
            best = min((k for k in med if k != "estimate"), key=med.get)
            row = {"problem": name, "rows": record["compile"]["rows"], "estimate": chosen,
                   "estimate_ns_per_row": 1e9 * med["estimate"] / record["compile"]["rows"],
                   "best": best, "best_ns_per_row": 1e9 * med[best] / record["compile"]["rows"],
                   "ratio": med["estimate"] / med[best],
                   "ns_per_row": {k: 1e9 * v / record["compile"]["rows"] for k, v in med.items()}}
            report["problems"].append(row)
            print(f"{name:28} {row['rows']:>9} rows  estimate {chosen:16} "
                  f"{row['estimate_ns_per_row']:7.2f} ns/row  best {best:16} "
                  f"{row['best_ns_per_row']:7.2f}  ratio {row['ratio']:.2f}", flush=True)
    c = report["cpu"]
    print(f"\nCPU: {c['model']} ({c['vector']}, {c['cores']} cores, kernels {c['kernels']}); "
          f"{a.sweeps} sweeps, medians of {a.rounds} interleaved rounds, 2 threads")
    within = sum(r["ratio"] <= 1.10 for r in report["problems"])
    print(f"the estimate within 10% of the measured best on {within} of "
          f"{len(report['problems'])}")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(report, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
