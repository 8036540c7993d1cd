#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Prints the Markdown tables of docs/ACCURACY.md from the studies' JSON files.

    python3 tools/study_tables.py consistency A.json [B.json ...]
    python3 tools/study_tables.py refine A.json [B.json ...]
"""
import argparse
import json


def consistency(files):
    for f in files:
        d = json.load(open(f))
        r = d["reference"]
        print(f"### {d['problem']}\n")
        print(f"gamma {d['gamma']:g}; the largest |Q|, max|rho| / (1 - gamma), is {d['q_scale']:.4g}. "
              f"Reference: {r['centers']} centres per dimension ({r['sweeps']} sweeps from the "
              f"{r['coarse_centers']} one, {r['seconds']:.1f} s), its error {r['error']:.3g} in the max "
              f"and {r['error_mean']:.3g} in the mean. Returns from {d['starts_per_dim']} x "
              f"{d['starts_per_dim']} starts, horizon {d['return_horizon']} steps.\n")
        print("| centres | sweeps | Q error max | Q error mean | a-priori bound "
              "| crisp gap mean / worst | interpolated gap mean / worst |")
        print("|---|---|---|---|---|---|---|")
        for g in d["grids"]:
            c, i = g["return_gap"]["crisp"], g["return_gap"]["interpolated"]
            print(f"| {g['centers']} | {g['sweeps']} | {g['q_error_max']:.4g} | {g['q_error_mean']:.4g} "
                  f"| {g['a_priori_bound']:.4g} | {c['mean']:.3g} / {c['worst']:.3g} "
                  f"| {i['mean']:.3g} / {i['worst']:.3g} |")
        rt = d["rates"]
        f3 = lambda x: "none" if x is None else f"{x:.2f}"
        print(f"\nFitted rates: Q error max {f3(rt['q_error_max'])}, mean {f3(rt['q_error_mean'])}; "
              f"crisp return gap {f3(rt['return_gap_crisp_mean'])}.\n")


def refine(files):
    print("| problem (target) | score | rounds | refined grid | states | estimate "
          "| Q error max / mean | refinement s | uniform as accurate, max: states (s) "
          "| mean: states (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for f in files:
        d = json.load(open(f))
        r, u = d["rounds"][-1], d["uniform_as_accurate"]
        reach = "" if d["reached_target"] else ", not reached"
        grid = " x ".join(str(c) for c in r["centers"])
        same = lambda x: "none within the cap" if x is None else f"{x['states']:,} ({x['seconds']:.3f})"
        print(f"| {d['problem']} ({d['target']:g}{reach}) | {d['score']} | {len(d['rounds'])} | {grid} "
              f"| {r['states']:,} | {r['estimate']:.4g} | {r['q_error_max']:.4g} / {r['q_error_mean']:.4g} "
              f"| {d['refine_seconds']:.3f} | {same(u['max'])} | {same(u['mean'])} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["consistency", "refine"])
    ap.add_argument("studies", nargs="+")
    a = ap.parse_args()
    (consistency if a.kind == "consistency" else refine)(a.studies)


if __name__ == "__main__":
    main()
