#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Draws the paper's figures from the plot-data.json that `fuzzyq plot` writes; it computes nothing
of the method itself.

    /usr/bin/python3 tools/plot.py OUT/plot-data.json OUT [--formats png,svg]

Writes OUT/partition.*, OUT/policy.* and OUT/convergence.* (Debian's python3-matplotlib).
"""
import argparse
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def save(fig, out, name, formats):
    for ext in formats:
        path = os.path.join(out, f"{name}.{ext}")
        tmp = os.path.join(out, f".{name}.tmp.{ext}")
        fig.savefig(tmp, dpi=130)
        os.replace(tmp, path)
    plt.close(fig)


def partition_figure(d, out, formats):
    """Fig. 1: a 1-D triangular partition and the product of two of them."""
    p = d["partition"]
    fig = plt.figure(figsize=(11, 4.2))
    ax = fig.add_subplot(1, 2, 1)
    styles = ["-", "--", ":", "-."]
    for i, deg in enumerate(p["degrees"]):
        ax.plot(p["x"], deg, styles[i % len(styles)], color="black", lw=1.5, label=f"set {i + 1}")
    ax.set_xlabel(p["names"][0])
    ax.set_ylabel("membership degree")
    ax.set_title(f"triangular partition of {p['names'][0]}")
    ax.legend(fontsize=8)
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    X, Y = np.meshgrid(p["grid_x"], p["grid_y"])
    cmaps = ["Greys", "Blues", "Greens", "Oranges", "Purples", "Reds", "YlOrBr", "BuGn", "PuRd"]
    for k, z in enumerate(p["surfaces"]):
        ax3.plot_surface(X, Y, np.array(z), cmap=cmaps[k % len(cmaps)], alpha=0.55, linewidth=0,
                         rstride=2, cstride=2)
    ax3.set_xlabel(p["names"][0])
    ax3.set_ylabel(p["names"][1])
    ax3.set_zlabel("degree")
    ax3.set_title("product partition (eq. 13)")
    fig.tight_layout()
    save(fig, out, "partition", formats)


def policy_figure(d, out, formats):
    """Fig. 2 / Fig. 3: the zero-velocity policy slice and controlled trajectories."""
    s = d["slice"]
    x0, x1, y0, y1 = s["bounds"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5.6))
    # Shade the damping landscape only where it varies (6.2); a uniform one (6.1) stays white.
    varying = bool(s["damping"]) and np.ptp(np.array(s["damping"]["b"])) > 1e-9
    for a in (ax, bx):
        if varying:
            b = np.array(s["damping"]["b"])
            a.imshow(b, extent=(x0, x1, y0, y1), origin="lower", cmap="Greys", alpha=0.5,
                     vmin=0, vmax=max(1.0, b.max() * 1.3))
        a.set_xlim(x0 - 0.3, x1 + 0.3)
        a.set_ylim(y0 - 0.3, y1 + 0.3)
        a.set_aspect("equal")
        a.set_xlabel("cx [m]")
        a.set_ylabel("cy [m]")
    smp = np.array(s["samples"])
    scale = 0.22 * (x1 - x0) / np.sqrt(len(smp))
    ax.plot(smp[:, 0], smp[:, 1], ".", color="0.4", ms=3)
    for cx, cy, ux, uy in smp:
        ax.plot([cx, cx + scale * ux], [cy, cy + scale * uy], color="0.35", lw=0.8)
    cen = np.array(s["centers"])
    ax.plot(cen[:, 0], cen[:, 1], "o", color="black", ms=4.5)
    for cx, cy, ux, uy in cen:
        ax.plot([cx, cx + scale * ux], [cy, cy + scale * uy], color="black", lw=2.2)
    title = "interpolated policy at zero velocity"
    ax.set_title(title + (" (darker: more damping)" if varying else ""))
    shades = np.linspace(0.0, 0.65, max(2, len(d["trajectories"])))
    for k, traj in enumerate(d["trajectories"]):
        t = np.array(traj)
        c = str(shades[k])
        bx.plot(t[:, 0], t[:, 1], "-", color=c, lw=1)
        bx.plot(t[:, 0], t[:, 1], ".", color=c, ms=3)
        bx.plot(t[0, 0], t[0, 1], "s", color=c, ms=5)
    bx.set_title("controlled trajectories from rest")
    fig.suptitle(f"{d['problem']}: gamma {d['gamma']}, delta {d['delta']}")
    fig.tight_layout()
    save(fig, out, "policy", formats)


def convergence_figure(d, out, formats):
    """||theta_tau - theta_tau-1||_inf per iteration, the stopping threshold and the bounds."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    styles = {"parallel": ("black", "-"), "serial": ("0.5", "--")}
    for name, v in sorted(d["convergence"].items()):
        color, ls = styles.get(name, ("blue", "-"))
        deltas = v["deltas"]
        ax.semilogy(range(1, len(deltas) + 1), deltas, ls, color=color,
                    label=f"{name}: {len(deltas)} iterations")
        ax.axhline(v["bound"], color=color, ls=":", lw=1,
                   label=f"{name}: bound gamma delta/(1-gamma) = {v['bound']:.3g}")
    ax.axhline(d["delta"], color="red", lw=1, label=f"delta = {d['delta']}")
    ax.set_xlabel("iteration tau")
    ax.set_ylabel("||theta_tau - theta_tau-1||_inf")
    ax.set_title(f"convergence, {d['problem']}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, out, "convergence", formats)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("out")
    ap.add_argument("--formats", default="png,svg")
    a = ap.parse_args()
    d = json.load(open(a.data))
    formats = [f for f in a.formats.split(",") if f]
    os.makedirs(a.out, exist_ok=True)
    partition_figure(d, a.out, formats)
    policy_figure(d, a.out, formats)
    convergence_figure(d, a.out, formats)


if __name__ == "__main__":
    main()
