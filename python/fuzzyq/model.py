# SPDX-License-Identifier: MIT
"""A problem whose model is written in Python over numpy arrays: fuzzyq.model_problem."""
import inspect

import numpy as np

from . import _fuzzyq


def _source(function):
    """The text that identifies a function in saved solutions: its source where Python has it."""
    try:
        return inspect.getsource(function)
    except (OSError, TypeError):
        return getattr(function, "__qualname__", repr(function))


def model_problem(step, centers, actions, *, max_abs_reward, gamma, delta=0.01, max_iter=1000,
                  bound=0.0, serial_order="c", periods=None, bounds=None, name="python-model",
                  sample_time=1.0,
                  goal=None, state_names=None, action_names=None, parameters=None,
                  definition=None, batch=16384, description="", out_of_bounds="warn", noise=None):
    """A problem over a model written in Python.

    step(X, U) -> (X_next, R) or (X_next, R, terminal): one step of the dynamics for n samples at
        once: X is (n, dims), U (n, action dims), X_next (n, dims), R and terminal (n,). The
        compiler calls it once per block of at most `batch` samples, never per sample; an
        exception, a wrong shape or a NaN is a fuzzyq.InputError naming the samples.
    centers: the centres of each state dimension (a list of increasing sequences); the triangular
        partition over their product is the approximator.
    actions: the values of each action dimension (a list of sequences; their product is the
        action set, the last dimension fastest), or one sequence for a scalar action.
    max_abs_reward: a bound on |R| over the state bounds (checked against every compiled reward;
        evaluation's horizon comes from it). gamma, delta, max_iter, bound, serial_order ("c",
        "matlab" or "value"): the solver settings the problem asks for, as in a problem file.
    periods: per dimension a period (an angle: the dimension is a circle, docs/PROBLEM_FILES.md)
        or None (clamped); default all clamped.
    bounds: (lower, upper) per dimension, the states the model is defined on; default from the
        first centre to the last (to the first plus the period on a periodic dimension).
    goal(X) -> bool array (n,): the goal set of evaluation, or None.
    name, parameters (a dict of numbers) and definition (default: the source of step and goal)
        identify the model in saved solutions: a solution is loaded only by the same ones.
    out_of_bounds: what a compile does with next states outside `bounds` (the partition saturates
        them at its outer centres): "warn" (a fuzzyq.BoundsWarning with their count and the first),
        "error" (fuzzyq.InputError) or "ignore".
    noise: the model's disturbances, a list of dicts with a problem file's [[noise]] keys:
        {"name": "w", "distribution": "normal", "mean": 0, "std": 0.1, "samples": 5}, "uniform"
        (low, high, samples) or "discrete" (values, probabilities). step is then step(X, U, W),
        W of shape (n, len(noise)); the solver takes the expectation over the quadrature nodes
        of their product rule, and simulation and evaluation draw W from the distributions.

    The problem pickles (joblib, multiprocessing, copy.deepcopy) as this call: step and goal by
    reference, so they must be importable functions (a lambda or a closure is not).
    """
    call = ((step, centers, actions), dict(
        max_abs_reward=max_abs_reward, gamma=gamma, delta=delta, max_iter=max_iter, bound=bound,
        serial_order=serial_order, periods=periods, bounds=bounds, name=name,
        sample_time=sample_time, goal=goal, state_names=state_names, action_names=action_names,
        parameters=parameters, definition=definition, batch=batch, description=description,
        out_of_bounds=out_of_bounds, noise=noise))
    centers = [np.asarray(c, dtype=float).tolist() for c in centers]
    actions = list(actions)
    if actions and np.ndim(actions[0]) == 0:  # one action dimension given as its values
        actions = [actions]
    actions = [np.asarray(a, dtype=float).tolist() for a in actions]
    d = len(centers)
    periods = [None] * d if periods is None else [None if p is None else float(p) for p in periods]
    if len(periods) != d:
        raise ValueError(f"periods has {len(periods)} entries for {d} state dimensions")
    if bounds is None:
        lower = [c[0] for c in centers]
        upper = [c[0] + p if p is not None else c[-1] for c, p in zip(centers, periods)]
    else:
        lower, upper = (np.asarray(b, dtype=float).tolist() for b in bounds)
    if definition is None:
        definition = _source(step) + ("" if goal is None else _source(goal))
    params = sorted((str(k), float(v)) for k, v in (parameters or {}).items())
    return _fuzzyq._model_problem(step, centers, periods, actions, float(max_abs_reward), lower,
                                  upper, name, float(sample_time), goal, list(state_names or []),
                                  list(action_names or []), params, definition, int(batch),
                                  float(gamma), float(delta), int(max_iter), float(bound),
                                  str(serial_order), description, str(out_of_bounds), call,
                                  [dict(n) for n in (noise or [])])


def _rebuild_model_problem(args, kwargs):
    """The unpickling of a problem over a model written in Python: the call that made it."""
    return model_problem(*args, **kwargs)
