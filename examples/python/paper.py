#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The paper's experiment from Python (section 6.1): both variants on the 2-D point mass, the
counts 343 and 339, and the greedy policy from a start state, as `fuzzyq solve` computes them.

    PYTHONPATH=build/python python3 examples/python/paper.py
"""
import fuzzyq

problem = fuzzyq.problem("navigation-uniform")
parallel, serial = fuzzyq.solve_all(problem, "both")
for r in (parallel, serial):
    print(f"{r.variant:>8}: {r.iterations} sweeps, delta {r.final_delta:.4g}, "
          f"||theta - theta*|| <= {r.error_bound:.3f}, {1e3 * r.seconds:.1f} ms")
start = [1.0, -2.0, 0.0, 0.0]  # position and velocity
print("greedy action at", start, "->", serial.policy(start))
print("interpolated at", start, "->", serial.policy(start, interpolated=True))
