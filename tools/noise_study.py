#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""How a stochastic problem's policy and return change with its noise level.

For each standard deviation of the problem file's first [[noise]] section (a normal one), the
problem is solved with the expectation over its nodes (`fuzzyq solve`), and two policies are run on
that noisy system from a grid of starts (`fuzzyq evaluate`, the same seed, so both meet the same
draws): the one solved for this noise level, and the one solved for no noise (std = 0). Writes
noise-levels.json (every number) and noise-levels.png (the returns with their standard errors, and
the greedy action over the states for the smallest and the largest level) into --out.

    /usr/bin/python3 tools/noise_study.py --fuzzyq build/tools/fuzzyq/fuzzyq \\
        --problem-file problems/dc-motor-load.toml --out docs/figures/dc-motor-load

Needs Debian's python3-numpy and python3-matplotlib (/usr/bin/python3).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np


def with_std(text, std):
    """The problem file's text with its first noise section's std replaced."""
    at = text.index("[[noise]]")
    head, tail = text[:at], text[at:]
    tail, n = re.subn(r"(?m)^std\s*=.*$", f"std = {std!r}", tail, count=1)
    if n != 1:
        raise SystemExit("the first [[noise]] section has no std: a normal disturbance is needed")
    return head + tail


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fuzzyq", required=True)
    ap.add_argument("--problem-file", required=True)
    ap.add_argument("--stds", default="0,0.005,0.01,0.02,0.03",
                    help="comma-separated standard deviations, the first 0")
    ap.add_argument("--starts-grid", default="9,9")
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    stds = [float(s) for s in args.stds.split(",")]
    if stds[0] != 0.0:
        raise SystemExit("--stds must start at 0: the no-noise policy is the baseline")
    text = open(args.problem_file).read()
    os.makedirs(args.out, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        nominal_theta = None
        for std in stds:
            problem = os.path.join(work, f"std-{std}.toml")
            with open(problem, "w") as f:
                f.write(with_std(text, std))
            solved = os.path.join(work, f"solved-{std}")
            run([args.fuzzyq, "-q", "solve", "--problem-file", problem, "--variant", "serial",
                 "--out", solved])
            record = json.load(open(os.path.join(solved, "results.json")))
            theta = os.path.join(solved, "theta-serial.npy")
            if nominal_theta is None:
                nominal_theta = theta
            returns = {}
            for who, source in (("own", ["--solution", solved]),
                                ("nominal", ["--theta", nominal_theta, "--problem-file", problem])):
                out = os.path.join(work, f"eval-{who}-{std}.json")
                run([args.fuzzyq, "-q", "evaluate", *source, "--policy", "interpolated",
                     "--starts-grid", args.starts_grid, "--runs", str(args.runs), "--seed",
                     str(args.seed), "--out", out])
                summary = json.load(open(out))["policies"]["interpolated"]["summary"]
                returns[who] = (summary["mean_return"], summary["mean_return_standard_error"])
            theta_values = np.load(theta)
            rows.append({
                "std": std,
                "nodes": record["compile"]["samples"],
                "iterations": record["variants"]["serial"]["iterations"],
                "solve_seconds": record["variants"]["serial"]["seconds"],
                "mean_return": returns["own"][0],
                "mean_return_standard_error": returns["own"][1],
                "nominal_policy_mean_return": returns["nominal"][0],
                "nominal_policy_standard_error": returns["nominal"][1],
                "greedy_action": np.argmax(theta_values, axis=1).tolist(),
            })
            print(f"std {std}: {rows[-1]['iterations']} sweeps; return {returns['own'][0]:.3f} "
                  f"+- {returns['own'][1]:.3f} (the no-noise policy {returns['nominal'][0]:.3f} "
                  f"+- {returns['nominal'][1]:.3f})")
        centers = record["centers"]
        actions = [a[0] for a in record["actions"]]  # the first action component of each
        names = record["state_names"]
    doc = {"problem_file": os.path.basename(args.problem_file), "starts_grid": args.starts_grid,
           "runs_per_start": args.runs, "seed": args.seed, "centers": centers,
           "actions": actions, "levels": rows}
    with open(os.path.join(args.out, "noise-levels.json"), "w") as f:
        json.dump(doc, f)  # one line: the greedy actions are a few thousand numbers

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    s = np.array([r["std"] for r in rows])
    for key, err, label in (("mean_return", "mean_return_standard_error", "solved for this noise"),
                            ("nominal_policy_mean_return", "nominal_policy_standard_error",
                             "solved for no noise")):
        axes[0].errorbar(s, [r[key] for r in rows], yerr=[2 * r[err] for r in rows], marker="o",
                         capsize=3, label=label)
    axes[0].set_xlabel("std of the disturbance")
    axes[0].set_ylabel(f"mean return ({args.runs} runs a start, +-2 s.e.)")
    axes[0].legend()
    axes[0].set_title("return under the noise")
    shape = [len(c) for c in centers]
    values = np.array(actions)
    for ax, r in zip(axes[1:], (rows[0], rows[-1])):
        a = values[np.array(r["greedy_action"])].reshape(shape)
        im = ax.pcolormesh(centers[0], centers[1], a.T, shading="nearest", cmap="coolwarm")
        ax.set_xlabel(names[0])
        ax.set_ylabel(names[1])
        ax.set_title(f"greedy action, std {r['std']}")
        fig.colorbar(im, ax=ax)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "noise-levels.png"), dpi=110)
    print(f"wrote {args.out}/noise-levels.json and noise-levels.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
