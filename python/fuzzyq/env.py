# SPDX-License-Identifier: MIT
"""An environment over any fuzzyq problem's model, with the reset / step interface of gymnasium
(without depending on it: gymnasium is not packaged for Debian 12), so that a learned or external
policy can be compared with the fuzzy Q-iteration policy on the same model in a few lines:

    env = fuzzyq.Env(problem, max_steps=200, seed=0)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step(action)

An action is an index into problem.actions (a discrete agent's) or an action vector (a continuous
one's, or a fuzzy Q-iteration policy's). The dynamics are the model's own (Problem.step), the
ones the solver compiled, so a rollout with result.policy equals result.simulate.
"""
import numpy as np


class Env:
    """A gymnasium-style environment (reset / step) over `problem`'s model: an action is an index
    into problem.actions or an action vector; a run ends when the model says terminal, and is
    truncated after max_steps."""

    def __init__(self, problem, max_steps=None, seed=None, x0=None):
        """max_steps: a run is truncated after that many steps (None: never); seed: of the random
        starts; x0: a fixed start (default: uniform over the model's state bounds)."""
        self.problem = problem
        self.max_steps = max_steps
        self.lower, self.upper = problem.state_bounds
        self.actions = problem.actions
        self.gamma = problem.options["gamma"]
        self._x0 = None if x0 is None else self._inside(np.asarray(x0, dtype=float))
        self._rng = np.random.default_rng(seed)
        self._state = None
        self._steps = 0

    @property
    def n_actions(self):
        """The number of discrete actions (a discrete agent's action space)."""
        return len(self.actions)

    @property
    def state(self):
        return None if self._state is None else self._state.copy()

    def _inside(self, x):
        if x.shape != self.lower.shape or np.any(x < self.lower) or np.any(x > self.upper):
            raise ValueError(f"start {x.tolist()} is not a state inside the model's bounds "
                             f"{self.lower.tolist()} to {self.upper.tolist()}")
        return x

    def reset(self, seed=None, options=None):
        """Starts a run: at options["x0"], else the fixed x0, else uniformly inside the bounds.
        Returns (observation, info)."""
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        if options and "x0" in options:
            x = self._inside(np.asarray(options["x0"], dtype=float))
        elif self._x0 is not None:
            x = self._x0
        else:
            x = self.lower + (self.upper - self.lower) * self._rng.random(self.lower.shape)
        self._state = x.copy()
        self._steps = 0
        return self._state.copy(), {}

    def step(self, action):
        """One step with an action index or an action vector. Returns (observation, reward,
        terminated, truncated, info); info["in_goal"] says whether the new state is in the
        model's goal set (None for a model without one)."""
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        u = np.asarray(action)
        if u.ndim == 0 and np.issubdtype(u.dtype, np.integer):
            if not 0 <= int(u) < len(self.actions):
                raise ValueError(f"action index {int(u)} is outside 0 to {len(self.actions) - 1}")
            u = self.actions[int(u)]
        u = np.asarray(u, dtype=float).reshape(self.actions.shape[1])
        x, reward, terminal = self.problem.step(self._state, u)
        self._state = x
        self._steps += 1
        goal = self.problem.in_goal(x)
        info = {"in_goal": None if goal is None else bool(goal[0]), "steps": self._steps}
        truncated = (not terminal and self.max_steps is not None
                     and self._steps >= self.max_steps)
        return x.copy(), float(reward), bool(terminal), bool(truncated), info
