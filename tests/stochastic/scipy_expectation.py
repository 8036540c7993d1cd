#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""An independent check of the stochastic backup: the model of tests/data/noisy-map.toml written
again in numpy, its memberships and its fixed point computed here, compared with the theta that
`fuzzyq solve` writes for each variant that takes a stochastic table:

    theta[i, j] = sum_s p_s (rho(x_i, u_j, w_s) + gamma max_j' sum_k phi_k(f(x_i, u_j, w_s)) theta[k, j'])

with a terminal next state giving its reward alone. Exits non-zero unless every variant's theta is
within 1e-9 of this one. Needs Debian's python3-numpy (/usr/bin/python3).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

GAMMA = 0.9
P_CENTERS = np.linspace(-1.0, 1.0, 11)
V_CENTERS = np.linspace(-1.0, 1.0, 9)
ACTIONS = np.array([-1.0, 0.0, 1.0])
PUSH = np.array([-0.2, 0.3])
PROB = np.array([0.6, 0.4])


def memberships(x, centers):
    """The two nonzero triangular degrees of x in [centers[0], centers[-1]]: (index, weight) pairs."""
    i = np.clip(np.searchsorted(centers, x, side="right") - 1, 0, len(centers) - 2)
    f = (x - centers[i]) / (centers[i + 1] - centers[i])
    return [(i, 1.0 - f), (i + 1, f)]


def fixed_point():
    n_p, n_v, m = len(P_CENTERS), len(V_CENTERS), len(ACTIONS)
    states = n_p * n_v
    # Per state (p slowest), action and node: the corners and weights, the reward, the terminal flag.
    P, V = np.meshgrid(P_CENTERS, V_CENTERS, indexing="ij")
    p, v = P.ravel(), V.ravel()
    rows = []
    for j, u in enumerate(ACTIONS):
        for s, w in enumerate(PUSH):
            np_ = np.clip(p + 0.1 * v, -1.0, 1.0)
            nv = np.clip(0.9 * v + 0.1 * u + w, -1.0, 1.0)
            terminal = np_ > 0.8
            reward = np.where(terminal, 1.0, -0.1 * p**2 - 0.01 * u**2)
            W = np.zeros((states, states))
            for ip, wp in memberships(np_, P_CENTERS):
                for iv, wv in memberships(nv, V_CENTERS):
                    np.add.at(W, (np.arange(states), ip * n_v + iv), wp * wv)
            rows.append((j, s, W, reward, terminal))
    theta = np.zeros((states, m))
    for _ in range(2000):
        new = np.zeros_like(theta)
        for j, s, W, reward, terminal in rows:
            best = (W @ theta).max(axis=1)
            new[:, j] += PROB[s] * np.where(terminal, reward, reward + GAMMA * best)
        change = np.abs(new - theta).max()
        theta = new
        if change < 1e-15:
            break
    return theta


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fuzzyq", required=True)
    ap.add_argument("--problem-file", required=True)
    args = ap.parse_args()
    want = fixed_point()
    worst = 0.0
    with tempfile.TemporaryDirectory() as work:
        for variant in ("parallel", "serial", "block-gs"):
            out = os.path.join(work, variant)
            subprocess.run([args.fuzzyq, "--quiet", "solve", "--problem-file", args.problem_file,
                            "--variant", variant, "--threads", "2", "--out", out], check=True,
                           stdout=subprocess.DEVNULL)
            got = np.load(os.path.join(out, f"theta-{variant}.npy")).reshape(want.shape)
            diff = float(np.abs(got - want).max())
            worst = max(worst, diff)
            record = json.load(open(os.path.join(out, "results.json")))
            print(f"{variant}: max |theta - scipy| = {diff:.3g} after "
                  f"{record['variants'][variant]['iterations']} sweeps")
    print(json.dumps({"max_abs_difference": worst, "within": worst <= 1e-9}))
    return 0 if worst <= 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
