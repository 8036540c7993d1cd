#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Draws accuracy studies, as fractions of the largest |Q| (max|rho| / (1 - gamma)), log-log.

Consistency studies (`fuzzyq study consistency --out F.json`): per problem, the Q error (max and
mean over the evaluation points) and the paper's a-priori bound, and the crisp greedy policy's
mean return gap, against the largest centre spacing as a fraction of its dimension's extent, with
the fitted rates (which the scaling does not change).

Refinement studies (`fuzzyq study refine --out F.json`): per problem, the max and the mean Q error
against the number of states, of each refinement round and of each uniform grid.

    python3 tools/plot_study.py A.json [B.json ...] --out consistency.png
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fit(h, e):
    keep = (h > 0) & (e > 0)
    if keep.sum() < 2:
        return None
    slope, intercept = np.polyfit(np.log(h[keep]), np.log(e[keep]), 1)
    return slope, intercept


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("studies", nargs="+")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    studies = [json.load(open(f)) for f in a.studies]
    kinds = {s.get("study") for s in studies}
    if len(kinds) != 1:
        raise SystemExit(f"plot_study.py: give studies of one kind, not {sorted(map(str, kinds))}")
    fig = draw_refine(studies) if kinds == {"refine"} else draw_consistency(studies)
    fig.tight_layout()
    tmp = os.path.join(os.path.dirname(os.path.abspath(a.out)), "." + os.path.basename(a.out))
    fig.savefig(tmp + os.path.splitext(a.out)[1], dpi=130)
    os.replace(tmp + os.path.splitext(a.out)[1], a.out)
    print(f"wrote {a.out}")


def draw_refine(studies):
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8))
    for k, s in enumerate(studies):
        color = f"C{k}"
        q = s["q_scale"]
        label = f"{s['problem']} ({s.get('score', 'max')} score)"
        for ax, key in zip(axes, ("q_error_max", "q_error_mean")):
            ax.loglog([r["states"] for r in s["rounds"]], [r[key] / q for r in s["rounds"]],
                      "o-", color=color, label=label + " refined")
            u = sorted(s["uniform"], key=lambda x: x["states"])
            ax.loglog([x["states"] for x in u], [x[key] / q for x in u], "--", color=color,
                      alpha=0.6, label=label + " uniform")
            ref = s["reference"].get("error" if key == "q_error_max" else "error_mean")
            if ref is not None:
                ax.axhline(ref / q, color=color, lw=0.6, alpha=0.4)
    for ax, what in zip(axes, ("max", "mean")):
        ax.set_xlabel("states (centres)")
        ax.set_ylabel(f"{what} |F(theta) - Q_ref| / (max|rho| / (1 - gamma))")
        ax.set_title(f"Q error, {what} (thin lines: each reference's own {what} error)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    return fig


def draw_consistency(studies):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    for k, s in enumerate(studies):
        color = f"C{k}"
        g = s["grids"]
        q = s["q_scale"]
        h = np.array([x["relative_spacing"] for x in g])
        emax = np.array([x["q_error_max"] for x in g]) / q
        emean = np.array([x["q_error_mean"] for x in g]) / q
        bound = np.array([x["a_priori_bound"] for x in g]) / q
        gap = np.array([x["return_gap"]["crisp"]["mean"] for x in g]) / q
        r = fit(h, emean)
        label = s["problem"] + (f" (mean, rate {r[0]:.2f})" if r else " (mean)")
        ax.loglog(h, emean, "o-", color=color, label=label)
        r = fit(h, emax)
        ax.loglog(h, emax, "s--", color=color, alpha=0.7,
                  label=s["problem"] + (f" (max, rate {r[0]:.2f})" if r else " (max)"))
        ax.loglog(h, bound, ":", color=color, alpha=0.5, label=s["problem"] + " (a-priori bound)")
        ax.axhline(s["reference"]["error"] / q, color=color, lw=0.6, alpha=0.4)
        if "error_mean" in s["reference"]:
            ax.axhline(s["reference"]["error_mean"] / q, color=color, lw=0.6, ls=":", alpha=0.5)
        pos = gap > 0
        r = fit(h, gap)
        bx.loglog(h[pos], gap[pos], "o-", color=color,
                  label=s["problem"] + (f" (rate {r[0]:.2f})" if r else ""))
    ax.set_xlabel("largest centre spacing h (fraction of the dimension's extent)")
    ax.set_ylabel("|F(theta*_h) - Q_ref| / (max|rho| / (1 - gamma))")
    ax.set_title("Q error (thin lines: each reference's own max error, dotted its mean)")
    bx.set_xlabel("largest centre spacing h (fraction of the dimension's extent)")
    bx.set_ylabel("mean return gap, crisp policy / (max|rho| / (1 - gamma))")
    bx.set_title("return gap against the reference policy")
    for x in (ax, bx):
        x.grid(True, which="both", alpha=0.3)
        x.legend(fontsize=7)
    return fig


if __name__ == "__main__":
    main()
