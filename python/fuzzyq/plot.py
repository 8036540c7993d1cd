# SPDX-License-Identifier: MIT
"""A result's figures: the library's figure data as numpy arrays, and the drawing of `fuzzyq plot`."""
import json
import os
import sys

import numpy as np

from . import _fuzzyq


def _arrays(value):
    """JSON lists of numbers (nested to any depth, rectangular) as numpy arrays; the rest as is."""
    if isinstance(value, dict):
        return {k: _arrays(v) for k, v in value.items()}
    if isinstance(value, list):
        if value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            return np.asarray(value, dtype=float)
        items = [_arrays(v) for v in value]
        if items and all(isinstance(v, np.ndarray) for v in items) and \
                len({v.shape for v in items}) == 1:
            return np.stack(items)
        return items
    return value


def _data_text(result, samples, axes, at, starts, seconds):
    x_axis, y_axis = (None, None) if axes is None else axes
    return _fuzzyq._figure_data(result, int(samples), x_axis, y_axis, at, starts, float(seconds))


def figure_data(result, samples=101, axes=None, at=None, starts=None, seconds=0.0):
    """The data behind the figures of `result` (plot-data.json of `fuzzyq plot`, docs/FORMATS.md)
    as a dict of numpy arrays: the partition's membership degrees, the crisp and interpolated
    policies on a slice of samples x samples states through the state `at` along the state
    components `axes` (two indices), trajectories of the interpolated policy from `starts` for
    `seconds`, and the convergence of the solve. Unset options take the model's own drawing."""
    return _arrays(json.loads(_data_text(result, samples, axes, at, starts, seconds)))


def plot(result, out, formats="png,svg", samples=101, axes=None, at=None, starts=None,
         seconds=0.0):
    """Draws the figures of `result` into the directory `out` as `fuzzyq plot` does (the same
    script, under this interpreter's numpy and matplotlib): partition, policy, trajectories and
    convergence, in each of `formats`, with plot-data.json beside them. `out` is replaced as a
    whole only when the drawing succeeded. Returns the paths written."""
    text = _data_text(result, samples, axes, at, starts, seconds)
    # The package's own copy of the command line's script (tools/plot.py), wherever it is installed.
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "_draw.py")
    _fuzzyq._draw_figures(os.fspath(out), text, formats, sys.executable, script)
    return sorted(os.path.join(out, f) for f in os.listdir(out))
