# SPDX-License-Identifier: MIT
"""libfuzzyq from Python: fuzzy Q-iteration for continuous-state control.

    import fuzzyq
    p = fuzzyq.problem("navigation-uniform")        # or fuzzyq.problem_file("my.toml")
    parallel, serial = fuzzyq.solve_all(p, "both")  # the paper's two variants
    parallel.iterations, serial.iterations          # 343, 339
    parallel.policy([[1.0, -2.0, 0.0, 0.0]])        # the greedy action at a state

The solvers are the library's own (the command line's), compiled with the GIL released; a solve
reports each sweep to `progress` and stops after its sweep on Ctrl-C with KeyboardInterrupt.
docs/PYTHON.md has the whole interface.
"""
from ._fuzzyq import (  # noqa: F401
    InputError,
    IoError,
    NumericalFailure,
    Problem,
    ResourceError,
    Result,
    __version__,
    problem,
    problem_file,
    problems,
    solve,
    solve_all,
)

__all__ = [
    "InputError",
    "IoError",
    "NumericalFailure",
    "Problem",
    "ResourceError",
    "Result",
    "problem",
    "problem_file",
    "problems",
    "solve",
    "solve_all",
]
