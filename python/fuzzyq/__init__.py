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
import numpy as np

from . import _fuzzyq

from ._fuzzyq import (  # noqa: F401
    BoundsWarning,
    InputError,
    IoError,
    NumericalFailure,
    Problem,
    ResourceError,
    Result,
    Table,
    __version__,
    compile,
    linspace,
    load,
    load_table,
    ode45,
    problem,
    problem_file,
    problems,
    save,
    save_table,
    solve,
    solve_all,
    solve_options,
)


from ._signatures import with_signature  # noqa: E402

# The extension's functions with signatures (inspect.signature, completion): the solve options
# from their table, theta0 for solve alone (solve_all takes one start per variant: none).
_options = [o["keyword"] for o in solve_options() if not o["python"]]
solve = with_signature(solve, _options)
solve_all = with_signature(solve_all, [k for k in _options if k != "theta0"])
problem, problem_file, problems = (with_signature(f) for f in (problem, problem_file, problems))
load, save, linspace, ode45 = (with_signature(f) for f in (load, save, linspace, ode45))
compile, save_table, load_table = (with_signature(f) for f in (compile, save_table, load_table))
solve_options = with_signature(solve_options)
del _options


def degrees(problem, X):
    """The membership degrees mu_i(x) of states X ((n, dims), or one state) as a SciPy sparse
    matrix of n rows and problem.states columns: each row holds the degrees of the centres
    around x (at most 2^dims nonzero), and sums to one."""
    from scipy.sparse import csr_matrix  # SciPy only for this

    X = np.atleast_2d(np.asarray(X, dtype=float))
    indptr, indices, data = problem.memberships(X)
    return csr_matrix((data, indices, indptr), shape=(len(indptr) - 1, problem.states))


Problem.degrees = degrees


def _problem_from_text(text):
    """The unpickling of a built-in or file problem: its resolved problem file."""
    return _fuzzyq._problem_from_text(text)


def _reduce_problem(self):
    """Pickling (joblib, multiprocessing, copy.deepcopy): a problem over a model written in Python
    as the model_problem call that made it (its functions by reference), any other as its
    resolved problem file, which rebuilds it exactly."""
    if self._rebuild is not None:
        from .model import _rebuild_model_problem
        return _rebuild_model_problem, self._rebuild
    return _problem_from_text, (self.to_problem_file(),)


Problem.__reduce__ = _reduce_problem

from .env import Env  # noqa: E402  (after the extension: it uses Problem.step)
from .model import model_problem  # noqa: E402
from .plot import figure_data, plot  # noqa: E402

__all__ = [
    "BoundsWarning",
    "Env",
    "InputError",
    "IoError",
    "NumericalFailure",
    "Problem",
    "ResourceError",
    "Result",
    "Table",
    "compile",
    "degrees",
    "figure_data",
    "linspace",
    "load",
    "load_table",
    "model_problem",
    "ode45",
    "plot",
    "problem",
    "problem_file",
    "problems",
    "save",
    "save_table",
    "solve",
    "solve_all",
    "solve_options",
]
