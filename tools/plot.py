#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Draws a solution's figures from the plot-data.json that `fuzzyq plot` writes; it computes nothing
of the method itself (every number comes from libfuzzyq).

    python3 plot.py OUT/plot-data.json OUT [--formats png,svg]
    python3 plot.py --check      # exit 0 when this interpreter can draw, else say what it lacks

Writes OUT/partition.*, OUT/policy.*, OUT/trajectories.* and OUT/convergence.* (numpy and
matplotlib: Debian's python3-numpy and python3-matplotlib, or pip's).
"""
import argparse
import json
import os
import sys


def import_or_explain():
    """numpy and matplotlib, or exit 3 naming what this interpreter lacks."""
    missing = []
    for name in ("numpy", "matplotlib"):
        try:
            __import__(name)
        except ImportError:
            missing.append(name)
    if missing:
        sys.stderr.write(
            f"plot.py: the interpreter {sys.executable} lacks {' and '.join(missing)} "
            f"(Debian: apt install {' '.join('python3-' + m for m in missing)}; "
            f"pip: pip install {' '.join(missing)})\n")
        sys.exit(3)


if __name__ == "__main__":
    import_or_explain()
    if sys.argv[1:] == ["--check"]:
        sys.exit(0)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def broken(t, spans, dims):
    """The trajectory t (steps x state) with NaN rows where one of `dims` jumps by more than half
    its span in one step (an angle wrapping), so that the plot breaks there instead of drawing a
    line across the figure."""
    if len(t) < 2:
        return t
    jump = np.zeros(len(t) - 1, dtype=bool)
    for k in dims:
        jump |= np.abs(np.diff(t[:, k])) > 0.5 * spans[k]
    if not jump.any():
        return t
    rows = []
    for i in range(len(t)):
        rows.append(t[i])
        if i < len(jump) and jump[i]:
            rows.append(np.full(t.shape[1], np.nan))
    return np.array(rows)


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


def shade_background(ax, s, fig=None):
    """The model's background field (the damping, the hill), where it varies; with a colour bar
    that names it when `fig` is given."""
    bg = s.get("background")
    if not bg:
        return False
    v = np.array(bg["values"])
    if np.ptp(v) <= 1e-9:
        return False
    x0, x1, y0, y1 = s["bounds"]
    im = ax.imshow(v, extent=(x0, x1, y0, y1), origin="lower", cmap="Greys", alpha=0.35,
                   aspect="auto")
    if fig is not None:
        fig.colorbar(im, ax=ax, label=f"shaded: {bg['label']}", fraction=0.046, pad=0.02)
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
        t = np.arange(len(x)) * d["sample_time"]
        xt = broken(np.column_stack([x[:, 0], t]), [d["state_spans"][0], np.inf], [0])
        bx.plot(xt[:, 1], xt[:, 0], "-o", ms=3, lw=1)
    bx.set_xlabel("time [s]")
    bx.set_ylabel(d["state_labels"][0])
    bx.set_title("controlled trajectories")
    fig.suptitle(title(d))
    fig.tight_layout()
    save(fig, out, "policy", formats)


def title(d, extra=""):
    variant = f", {d['variant_plotted']} theta" if d.get("variant_plotted") else ""
    delta = f", delta {d['delta']}" if d.get("delta") is not None else ""
    return f"{d['problem']}: gamma {d['gamma']}{delta}{variant}{extra}"


def policy_figure(d, out, formats):
    """Fig. 2 / Fig. 3: the interpolated policy on the model's slice, and controlled trajectories."""
    s = d["slice"]
    if s["x_axis"] == s["y_axis"]:
        line_policy_figure(d, out, formats)
        return
    ax_i, ay_i = s["x_axis"], s["y_axis"]
    labels = d["state_labels"]
    x0, x1, y0, y1 = s["bounds"]
    smp = s["samples"]
    xs = np.array([p["x"] for p in smp])
    ys = np.array([p["y"] for p in smp])
    us = np.array([p["u"] for p in smp])
    cen = s["centers"]
    cx = np.array([p["x"] for p in cen])
    cy = np.array([p["y"] for p in cen])
    arrows = s.get("arrows", False)
    maps = 1 if arrows else us.shape[1]
    fig, axes = plt.subplots(1, maps + 1, figsize=(6 * (maps + 1), 5.4), squeeze=False)
    axes = axes[0]
    bx = axes[-1]
    if arrows:
        ax = axes[0]
        shade_background(ax, s)
        # Arrows on at most about 21 x 21 of the samples: more would be a grey carpet.
        n = int(round(np.sqrt(len(smp))))
        step = max(1, n // 21)
        keep = [i for i in range(len(smp)) if (i // n) % step == 0 and (i % n) % step == 0]
        shown = max(1, n // step)
        scale = 0.4 * (x1 - x0) / shown
        yscale = 0.4 * (y1 - y0) / shown
        umax = np.abs(us).max(axis=0)
        umax[umax == 0] = 1
        for i in keep:
            x, y, u = xs[i], ys[i], us[i] / umax
            ax.plot([x, x + scale * u[0]], [y, y + yscale * u[1]], color="0.35", lw=0.8)
        ax.plot(cx, cy, "o", color="black", ms=3)
        cu = np.array([p["u"] for p in cen]) / umax
        for x, y, u in zip(cx, cy, cu):
            ax.plot([x, x + scale * u[0]], [y, y + yscale * u[1]], color="black", lw=1.6)
        ax.set_title("policy (grey: interpolated, black: crisp at the centers;\narrows: "
                     + ", ".join(d["action_labels"]) + ", scaled to the largest)", fontsize=10)
    else:
        n = int(round(np.sqrt(len(smp))))
        for j in range(maps):
            ax = axes[j]
            grid = us[:, j].reshape(n, n).T  # samples run y fastest
            mesh = ax.pcolormesh(np.unique(xs), np.unique(ys), grid, shading="nearest",
                                 cmap="coolwarm")
            fig.colorbar(mesh, ax=ax, label=d["action_labels"][j])
            ax.plot(cx, cy, ".", color="black", ms=3)
            what = f" {d['action_labels'][j]}" if maps > 1 else ""
            ax.set_title(f"interpolated policy{what} (dots: the centers)")
    shade_background(bx, s, fig)
    shades = np.linspace(0.0, 0.65, max(2, len(d["trajectories"])))
    for k, traj in enumerate(d["trajectories"]):
        t = np.array(traj["states"])
        c = str(shades[k])
        line = broken(t, d["state_spans"], [ax_i, ay_i])
        bx.plot(line[:, ax_i], line[:, ay_i], "-", color=c, lw=1)
        bx.plot(t[0, ax_i], t[0, ay_i], "s", color=c, ms=5)
        bx.plot(t[-1, ax_i], t[-1, ay_i], "o", color=c, ms=4, mfc="white")
    bx.set_title("controlled trajectories (square: start, circle: end)")
    px, py = 0.03 * (x1 - x0), 0.03 * (y1 - y0)
    for a in axes:
        a.set_xlim(x0 - px, x1 + px)
        a.set_ylim(y0 - py, y1 + py)
        a.set_xlabel(labels[ax_i])
        a.set_ylabel(labels[ay_i])
    at = [f"{labels[k]} = {v:g}" for k, v in enumerate(s["at"]) if k not in (ax_i, ay_i)]
    note = (" (" + ", ".join(at) + ")") if at else ""
    fig.suptitle(title(d, note))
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
        xt = broken(np.column_stack([x, t]), d["state_spans"] + [np.inf], range(x.shape[1]))
        for i in range(x.shape[1]):
            axes[i, 0].plot(xt[:, -1], xt[:, i], color=c, lw=1)
        if "band" in traj:  # a model with disturbances: the runs' 10th to 90th percentiles
            band = traj["band"]
            lo, hi = np.array(band["lower"]), np.array(band["upper"])
            tb = np.arange(len(lo)) * ts
            for i in range(x.shape[1]):
                axes[i, 0].fill_between(tb, lo[:, i], hi[:, i], color=c, alpha=0.2, lw=0)
        if traj["actions"]:
            u = np.array(traj["actions"])
            for j in range(u.shape[1]):
                axes[x.shape[1] + j, 0].step(t[:-1], u[:, j], where="post", color=c, lw=1)
    for a, label in zip(axes[:, 0], labels):
        a.set_ylabel(label)
        a.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    runs = next((t["band"]["runs"] for t in d["trajectories"] if "band" in t), None)
    fig.suptitle(f"{d['problem']}: closed-loop trajectories of the interpolated policy" +
                 (f"\none run each; shaded: the 10th to 90th percentile of {runs} runs" if runs
                  else ""))
    fig.tight_layout()
    save(fig, out, "trajectories", formats)


def convergence_figure(d, out, formats):
    """Left: ||theta_tau - theta_tau-1||_inf per iteration against the stopping threshold. Right:
    the certified error gamma delta_tau / (1 - gamma) on ||theta_tau - theta*||_inf that each
    iteration's delta gives, the a-posteriori bound of the paper's section 5."""
    conv = d["convergence"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.5))
    styles = {"parallel": ("black", "-"), "serial": ("0.5", "--")}
    extra = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    deltas_shown = set()
    for i, (name, v) in enumerate(sorted(conv.items())):
        color, ls = styles.get(name, (extra[i % len(extra)], "-"))
        deltas = np.array(v["deltas"])
        it = np.arange(1, len(deltas) + 1)
        ax.semilogy(it, deltas, ls, color=color, label=f"{name}: {len(deltas)} iterations")
        g = v["gamma"]
        bx.semilogy(it, g * deltas / (1 - g), ls, color=color,
                    label=f"{name}: final {v['bound']:.3g}")
        if v["delta"] not in deltas_shown:
            deltas_shown.add(v["delta"])
            ax.axhline(v["delta"], color="red", lw=1, label=f"stop: delta = {v['delta']}")
    ax.set_xlabel("iteration tau")
    ax.set_ylabel("||theta_tau - theta_tau-1||_inf")
    ax.set_title("change per sweep")
    bx.set_xlabel("iteration tau")
    bx.set_ylabel("gamma delta_tau / (1 - gamma)")
    bx.set_title("certified bound on ||theta_tau - theta*||_inf")
    for a in (ax, bx):
        a.grid(True, which="both", alpha=0.3)
        if conv:
            a.legend(fontsize=8)
    fig.suptitle(f"convergence, {d['problem']}")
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
    if d["convergence"]:
        convergence_figure(d, a.out, formats)


if __name__ == "__main__":
    main()
