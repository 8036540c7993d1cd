#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The planner's route for a bound-only solve against every explicit route, on this machine:

    /usr/bin/python3 bench/route_bench.py --build build [--rounds 3] [--big] [--out routes.json]

For each shipped problem (and with --big the 41 x 41 x 21 x 21 navigation grid, its table compiled
once and passed with --table), `fuzzyq solve --bound B` with no other option (the planner's route)
and each explicit combination of flags it could have chosen are run in interleaved rounds; the
bound B is the problem's own delta as a contraction bound, gamma delta / (1 - gamma). Each
route's figure is the median over the rounds of the seconds the answer needs: the table's compile
or load, the coarse solves, the sweeps (results.json's compile, warm_start and solve seconds).
Prints, per problem, the route the planner took, the fastest explicit one, their ratio, and the
ratio of the paper's parallel variant (contraction bound, from zero) to the planner's. The CPU is
named with the table. About a minute for the shipped problems, three more with --big.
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


def answer_seconds(results, with_compile=True):
    """The seconds the answer needed: compile (or load), coarse solves, sweeps (the longest
    variant's: they run side by side)."""
    compile_s = results.get("compile", {}).get("seconds", 0.0) if with_compile else 0.0
    longest = 0.0
    for name, v in results["variants"].items():
        warm = results.get("warm_start", {}).get(name, {}).get("seconds", 0.0)
        longest = max(longest, v["seconds"]["solve"] + warm)
    return compile_s + longest


def run(fuzzyq, work, problem, extra):
    out = os.path.join(work, "out")
    cmd = [fuzzyq, "-q", "solve", *problem, *extra, "--out", out]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    with open(os.path.join(out, "results.json")) as f:
        return json.load(f)


def halved(counts):
    return ",".join(str(max(2, (n + 1) // 2)) for n in counts)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--big", action="store_true", help="also the 41 x 41 x 21 x 21 grid")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out")
    a = ap.parse_args()
    fuzzyq = os.path.join(a.build, "tools", "fuzzyq", "fuzzyq")
    problems = [
        ("navigation-uniform", ["--problem", "navigation-uniform"], [9, 9, 3, 3], 0.98, 0.01),
        ("dc-motor", ["--problem", "dc-motor"], [11, 11], 0.95, 0.01),
        ("pendulum-swingup", ["--problem", "pendulum-swingup"], [21, 21], 0.98, 0.01),
        ("car-on-hill", ["--problem", "car-on-hill"], [21, 21], 0.95, 0.01),
        ("robot-arm", ["--problem-file", os.path.join(ROOT, "problems", "robot-arm.toml")],
         [13, 7, 13, 7], 0.98, 0.01),
    ]
    report = {"cpu": cpu(), "threads": a.threads, "problems": []}
    with tempfile.TemporaryDirectory() as work:
        if a.big:
            table = os.path.join(work, "t41")
            subprocess.run([fuzzyq, "-q", "compile", "--problem", "navigation-uniform", "--grid",
                            "41,41,21,21", "--out", table], check=True)
            problems.append(("navigation 41x41x21x21",
                             ["--problem", "navigation-uniform", "--grid", "41,41,21,21",
                              "--table", table], [41, 41, 21, 21], 0.98, 0.01))
        for name, problem, counts, gamma, delta in problems:
            bound = gamma * delta / (1.0 - gamma)
            common = ["--bound", repr(bound), "--threads", str(a.threads)]
            # The explicit warm routes start from the planner's coarse grid when it planned one
            # (so that they differ from the planned route by their variant and order alone),
            # else from (n + 1) / 2 centers per dimension.
            first = run(fuzzyq, work, problem, common)
            coarse = (first.get("solve_plan", {}).get("warm_grid") or halved(counts))
            routes = {
                "planned": [],
                "parallel (paper)": ["--variant", "parallel"],
                "parallel span": ["--variant", "parallel", "--certificate", "span"],
                "serial-self": ["--variant", "serial-self", "--serial-order", "c"],
                "block-gs-self": ["--variant", "block-gs-self", "--serial-order", "c"],
                "parallel span, warm": ["--variant", "parallel", "--certificate", "span",
                                        "--warm-grid", coarse, "--warm-variant", "parallel"],
                "block-gs-self value, warm": ["--variant", "block-gs-self", "--serial-order",
                                              "value", "--warm-grid", coarse,
                                              "--warm-variant", "parallel"],
            }
            seconds = {k: [] for k in routes}
            route_seconds = {k: [] for k in routes}
            planned = None
            for _ in range(a.rounds):
                for k, extra in routes.items():
                    r = run(fuzzyq, work, problem, common + extra)
                    seconds[k].append(answer_seconds(r))
                    route_seconds[k].append(answer_seconds(r, with_compile=False))
                    if k == "planned":
                        planned = r.get("solve_plan", {})
            med = {k: statistics.median(v) for k, v in seconds.items()}
            route = {k: statistics.median(v) for k, v in route_seconds.items()}
            explicit = {k: v for k, v in med.items() if k != "planned"}
            best = min(explicit, key=explicit.get)
            row = {"problem": name, "bound": bound, "seconds": med, "route_seconds": route,
                   "planned_route":
                   planned.get("route", "?") if planned else "?",
                   "fastest_explicit": best,
                   "planned_over_fastest": med["planned"] / explicit[best],
                   "paper_over_planned": route["parallel (paper)"] / route["planned"]}
            report["problems"].append(row)
            print(f"{name}: planned {row['planned_route']} {med['planned']:.3f} s, fastest "
                  f"explicit {best} {explicit[best]:.3f} s", file=sys.stderr)
    c = report["cpu"]
    print(f"CPU: {c['model']} ({c['vector']}, {c['cores']} cores, kernels: {c['kernels']}), "
          f"{a.threads} threads, medians of {a.rounds} interleaved rounds\n")
    print("| problem | planned route | planned s | fastest explicit | its s | planned / fastest "
          "| paper parallel / planned, sweeps and coarse solves |")
    print("|---|---|---|---|---|---|---|")
    for row in report["problems"]:
        med = row["seconds"]
        print(f"| {row['problem']} | {row['planned_route']} | {med['planned']:.3f} | "
              f"{row['fastest_explicit']} | {med[row['fastest_explicit']]:.3f} | "
              f"{row['planned_over_fastest']:.2f} | {row['paper_over_planned']:.2f} |")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
