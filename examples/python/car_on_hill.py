# SPDX-License-Identifier: MIT
"""The car on the hill written in numpy from its equations (Ernst, Geurts and Wehenkel 2005),
solved, evaluated and drawn; its theta is the built-in model's (`fuzzyq solve --problem
car-on-hill`) to 1e-12, and so are its returns.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/car_on_hill.py [--plot DIR]
"""
import argparse

import numpy as np

import fuzzyq

MASS, GRAVITY, TS, SUBSTEPS = 1.0, 9.81, 0.1, 10
MAX_POSITION, MAX_SPEED = 1.0, 3.0


def hill_slopes(p):
    """H'(p) and H''(p) of the hill H(p) = p^2 + p (p < 0), p / sqrt(1 + 5 p^2) (p >= 0)."""
    q = 1 + 5 * p * p
    h1 = np.where(p < 0, 2 * p + 1, q ** -1.5)
    h2 = np.where(p < 0, 2.0, -15 * p * q ** -2.5)
    return h1, h2


def derivatives(X, force):
    p, s = X[:, 0], X[:, 1]
    h1, h2 = hill_slopes(p)
    return np.stack([s, (force / MASS - GRAVITY * h1 - s * s * h1 * h2) / (1 + h1 * h1)], axis=1)


def step(X, U):
    """One sample time for n states at once: Runge-Kutta 4 in SUBSTEPS steps, then the reward and
    the end of the episode, decided on the next state."""
    force, h = U[:, 0], TS / SUBSTEPS
    for _ in range(SUBSTEPS):
        k1 = derivatives(X, force)
        k2 = derivatives(X + h / 2 * k1, force)
        k3 = derivatives(X + h / 2 * k2, force)
        k4 = derivatives(X + h * k3, force)
        X = X + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    inside = (np.abs(X[:, 0]) <= MAX_POSITION) & (np.abs(X[:, 1]) <= MAX_SPEED)
    reward = np.where(inside, 0.0, np.where(goal(X), 1.0, -1.0))
    return X, reward, ~inside


def goal(X):
    """Left on the right at an admissible speed."""
    return (X[:, 0] > MAX_POSITION) & (np.abs(X[:, 1]) <= MAX_SPEED)


problem = fuzzyq.model_problem(
    step,
    centers=[fuzzyq.linspace(-MAX_POSITION, MAX_POSITION, 21),
             fuzzyq.linspace(-MAX_SPEED, MAX_SPEED, 21)],
    actions=[-4.0, 4.0], max_abs_reward=1.0, gamma=0.95, delta=0.001, goal=goal,
    sample_time=TS, name="car-on-hill-numpy", state_names=["position", "speed"],
    action_names=["force"])

if __name__ == "__main__":
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--plot", help="draw the figures into this directory")
    args = args.parse_args()

    serial = fuzzyq.solve(problem, "serial")
    builtin = fuzzyq.solve(fuzzyq.problem("car-on-hill"), "serial")
    gap = np.max(np.abs(serial.theta - builtin.theta))
    print(f"numpy model: {serial.iterations} sweeps, built-in: {builtin.iterations}; "
          f"max |theta - theta_builtin| = {gap:.1e}")
    starts = np.stack(np.meshgrid(np.linspace(-0.9, 0.9, 7), np.linspace(-2.5, 2.5, 7)),
                      axis=-1).reshape(-1, 2)
    ours, theirs = serial.evaluate(starts), builtin.evaluate(starts)
    print(f"mean return {ours['mean_return']:.6f} (built-in {theirs['mean_return']:.6f}), "
          f"reaching the goal {ours['fraction_reaching_goal']:.2f}")
    assert gap <= 1e-12 and serial.iterations == builtin.iterations
    if args.plot:
        # Runs from the valley floor and its slopes, ten seconds each.
        fuzzyq.plot(serial, args.plot, formats="png",
                    starts=[[-0.5, 0.0], [0.0, 0.0], [-0.9, 0.0], [0.5, -1.0]], seconds=10)
        print(f"drawn to {args.plot}")
