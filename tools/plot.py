#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Draws a solution's figures from the plot-data.json that `fuzzyq plot` writes; it computes nothing
of the method itself (every number comes from libfuzzyq).

    /usr/bin/python3 tools/plot.py OUT/plot-data.json OUT [--formats png,svg]

Writes OUT/partition.*, OUT/policy.*, OUT/trajectories.* and OUT/convergence.* (Debian's
python3-matplotlib).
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
    """Fig. 1: 1-D triangular partitions and, when few enough, their product sets."""
    p = d["partition"]
    surfaces = p.get("surfaces") or []
    panels = len(p["dims"]) if not surfaces else 2
    fig = plt.figure(figsize=(5.5 * panels, 4.2))
    styles = ["-", "--", ":", "-."]
    for k, dim in enumerate(p["dims"][: (1 if surfaces else 2)]):
        ax = fig.add_subplot(1, panels, k + 1)
        for i, deg in enumerate(dim["degrees"]):
            ax.plot(dim["x"], deg, styles[i % len(styles)], color="black", lw=1.2)
        ax.plot(dim["centers"], [1.0] * len(dim["centers"]), "o", color="black", ms=3)
        ax.set_xlabel(dim["name"])
        ax.set_ylabel("membership degree")
        kind = "periodic " if dim["periodic"] else ""
        ax.set_title(f"{kind}triangular partition of {dim['name']} ({len(dim['centers'])} sets)")
    if surfaces:
        ax3 = fig.add_subplot(1, 2, 2, projection="3d")
        X, Y = np.meshgrid(p["grid_x"], p["grid_y"])
        cmaps = ["Greys", "Blues", "Greens", "Oranges", "Purples", "Reds", "YlOrBr", "BuGn", "PuRd"]
        for k, z in enumerate(surfaces):
            ax3.plot_surface(X, Y, np.array(z), cmap=cmaps[k % len(cmaps)], alpha=0.55, linewidth=0,
                             rstride=2, cstride=2)
        ax3.set_xlabel(p["dims"][0]["name"])
        ax3.set_ylabel(p["dims"][1]["name"])
        ax3.set_zlabel("degree")
        ax3.set_title("product partition (eq. 13)")
    fig.tight_layout()
    save(fig, out, "partition", formats)


def shade_background(ax, s):
    """The model's background field (the damping, the hill), where it varies."""
    bg = s.get("background")
    if not bg:
        return False
    v = np.array(bg["values"])
    if np.ptp(v) <= 1e-9:
        return False
    x0, x1, y0, y1 = s["bounds"]
    ax.imshow(v, extent=(x0, x1, y0, y1), origin="lower", cmap="Greys", alpha=0.35, aspect="auto")
    return True


def line_policy_figure(d, out, formats):
    """A model of one state: the policy along it, and the trajectories over time."""
    s = d["slice"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.5))
    xs = np.array([p["x"] for p in s["samples"]])
    us = np.array([p["u"] for p in s["samples"]])
    for j in range(us.shape[1]):
        ax.plot(xs, us[:, j], "-", color="black", lw=1.2, label=d["action_labels"][j])
    cen = s["centers"]
    ax.plot([p["x"] for p in cen], [p["u"][0] for p in cen], "o", color="black", ms=4)
    ax.set_xlabel(d["state_labels"][0])
    ax.set_ylabel(d["action_labels"][0])
    ax.set_title("interpolated policy (dots: crisp, at the centers)")
    for k, traj in enumerate(d["trajectories"]):
        x = np.array(traj["states"])
        bx.plot(np.arange(len(x)) * d["sample_time"], x[:, 0], "-o", ms=3, lw=1)
    bx.set_xlabel("time [s]")
    bx.set_ylabel(d["state_labels"][0])
    bx.set_title("controlled trajectories")
    fig.suptitle(f"{d['problem']}: gamma {d['gamma']}, delta {d['delta']}")
    fig.tight_layout()
    save(fig, out, "policy", formats)


def policy_figure(d, out, formats):
    """Fig. 2 / Fig. 3: the interpolated policy on the model's slice, and controlled trajectories."""
    s = d["slice"]
    if s["x_axis"] == s["y_axis"]:
        line_policy_figure(d, out, formats)
        return
    ax_i, ay_i = s["x_axis"], s["y_axis"]
    labels = d["state_labels"]
    x0, x1, y0, y1 = s["bounds"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 5.4))
    smp = s["samples"]
    xs = np.array([p["x"] for p in smp])
    ys = np.array([p["y"] for p in smp])
    us = np.array([p["u"] for p in smp])
    cen = s["centers"]
    cx = np.array([p["x"] for p in cen])
    cy = np.array([p["y"] for p in cen])
    shaded = False
    if us.shape[1] == 2:
        shaded = shade_background(ax, s)
        scale = 0.22 * (x1 - x0) / np.sqrt(len(smp))
        yscale = 0.22 * (y1 - y0) / np.sqrt(len(smp))
        for x, y, u in zip(xs, ys, us):
            ax.plot([x, x + scale * u[0]], [y, y + yscale * u[1]], color="0.35", lw=0.8)
        ax.plot(cx, cy, "o", color="black", ms=4)
        cu = np.array([p["u"] for p in cen])
        for x, y, u in zip(cx, cy, cu):
            ax.plot([x, x + scale * u[0]], [y, y + yscale * u[1]], color="black", lw=2)
        ax.set_title("interpolated policy (arrows: " + ", ".join(d["action_labels"]) + ")")
    else:
        n = int(round(np.sqrt(len(smp))))
        grid = us[:, 0].reshape(n, n).T  # samples run y fastest
        mesh = ax.pcolormesh(np.unique(xs), np.unique(ys), grid, shading="nearest", cmap="coolwarm")
        fig.colorbar(mesh, ax=ax, label=d["action_labels"][0])
        ax.plot(cx, cy, ".", color="black", ms=3)
        ax.set_title("interpolated policy (dots: the centers)")
    shade_background(bx, s)
    shades = np.linspace(0.0, 0.65, max(2, len(d["trajectories"])))
    for k, traj in enumerate(d["trajectories"]):
        t = np.array(traj["states"])
        c = str(shades[k])
        bx.plot(t[:, ax_i], t[:, ay_i], "-", color=c, lw=1)
        bx.plot(t[0, ax_i], t[0, ay_i], "s", color=c, ms=5)
        bx.plot(t[-1, ax_i], t[-1, ay_i], "o", color=c, ms=4, mfc="white")
    bx.set_title("controlled trajectories (square: start, circle: end)")
    px, py = 0.03 * (x1 - x0), 0.03 * (y1 - y0)
    for a in (ax, bx):
        a.set_xlim(x0 - px, x1 + px)
        a.set_ylim(y0 - py, y1 + py)
        a.set_xlabel(labels[ax_i])
        a.set_ylabel(labels[ay_i])
    at = [f"{labels[k]} = {v:g}" for k, v in enumerate(s["at"]) if k not in (ax_i, ay_i)]
    note = (" (" + ", ".join(at) + ")") if at else ""
    bg = s.get("background")
    if shaded and bg:
        note += f"; shaded: {bg['label']}"
    fig.suptitle(f"{d['problem']}: gamma {d['gamma']}, delta {d['delta']}{note}")
    fig.tight_layout()
    save(fig, out, "policy", formats)


def trajectories_figure(d, out, formats):
    """Every state component and action over time, for each trajectory."""
    labels = d["state_labels"] + d["action_labels"]
    fig, axes = plt.subplots(len(labels), 1, figsize=(8, 1.9 * len(labels)), sharex=True,
                             squeeze=False)
    shades = np.linspace(0.0, 0.65, max(2, len(d["trajectories"])))
    ts = d["sample_time"]
    for k, traj in enumerate(d["trajectories"]):
        x = np.array(traj["states"])
        t = np.arange(len(x)) * ts
        c = str(shades[k])
        for i in range(x.shape[1]):
            axes[i, 0].plot(t, x[:, i], color=c, lw=1)
        if traj["actions"]:
            u = np.array(traj["actions"])
            for j in range(u.shape[1]):
                axes[x.shape[1] + j, 0].step(t[:-1], u[:, j], where="post", color=c, lw=1)
    for a, label in zip(axes[:, 0], labels):
        a.set_ylabel(label)
        a.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"{d['problem']}: closed-loop trajectories of the interpolated policy")
    fig.tight_layout()
    save(fig, out, "trajectories", formats)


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
    trajectories_figure(d, a.out, formats)
    convergence_figure(d, a.out, formats)


if __name__ == "__main__":
    main()
