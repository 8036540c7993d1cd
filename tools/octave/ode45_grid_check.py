#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""problems/hiv-therapy.toml against GNU Octave's own ode45 on its whole grid: every (centre,
action) next state integrated by Octave (octave must be on PATH) and by the problem file, compared
bit for bit; then both tables solved, theta compared (docs/PROBLEM_FILES.md, "ode45").

    PYTHONPATH=build/python /usr/bin/python3 tools/octave/ode45_grid_check.py

Octave's transitions enter through a model written in numpy that looks each sample up, so the two
solves differ only in who integrated."""
import itertools
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

import fuzzyq

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
problem = fuzzyq.problem_file(os.path.join(ROOT, "problems", "hiv-therapy.toml"))
X = np.array(list(itertools.product(*problem.centers)))
U = problem.actions
XX = np.repeat(X, len(U), axis=0)
UU = np.tile(U, (len(X), 1))

with tempfile.TemporaryDirectory() as tmp:
    np.savetxt(os.path.join(tmp, "in.txt"), np.hstack([XX, UU]), fmt="%.17g")
    script = os.path.join(ROOT, "tools", "octave", "ode45_reference.m")
    # The reference script's hiv() and ode45 call over the grid's samples instead of its own.
    text = open(script).read().split("rand (")[0] + f"""
S = load ("{tmp}/in.txt");
fid = fopen ("{tmp}/out.txt", "w");
for i = 1:rows (S)
  [t, y] = ode45 (@(t, x) hiv (x, S(i, 7:8)), [0 5], S(i, 1:6)');
  fprintf (fid, "%.17g ", y(end, :)); fprintf (fid, "\\n");
endfor
fclose (fid);
"""
    with open(os.path.join(tmp, "grid.m"), "w") as f:
        f.write(text)
    subprocess.run(["octave", "-q", "--no-gui", os.path.join(tmp, "grid.m")], check=True)
    octave = np.maximum(np.loadtxt(os.path.join(tmp, "out.txt")), 0.0)  # the file clips below 0

ours, rewards = problem.step(XX, UU)[:2]
equal = int((ours == octave).all(axis=1).sum())
print(f"next states equal bit for bit: {equal} of {len(XX)}")

lookup = {(x.tobytes(), u.tobytes()): (n, r) for x, u, n, r in zip(XX, UU, octave, rewards)}


def octave_step(Xs, Us):
    out = [lookup[(x.tobytes(), u.tobytes())] for x, u in zip(Xs, Us)]
    return np.array([o[0] for o in out]), np.array([o[1] for o in out])


# The file's reward from the next state is the same function of Octave's next states when they
# are equal; where one differed, the lookup keeps ours (so a difference shows in theta only).
model = fuzzyq.model_problem(octave_step, problem.centers, [U[:, 0][::2], U[:, 1][:2]],
                             max_abs_reward=1000, gamma=0.98, delta=0.01,
                             bounds=problem.state_bounds)
a = fuzzyq.solve(problem, "parallel")
b = fuzzyq.solve(model, "parallel")
rel = float(np.max(np.abs(a.theta - b.theta)) / np.max(np.abs(a.theta)))
print(json.dumps({"samples": len(XX), "next_states_equal": equal, "iterations": [a.iterations,
                  b.iterations], "theta_max_relative_difference": rel}))
sys.exit(0 if equal == len(XX) and rel <= 1e-12 else 1)
