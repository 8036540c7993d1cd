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


class Discrete:
    """gymnasium.spaces.Discrete's interface: the actions 0 .. n - 1."""

    def __init__(self, n, rng):
        self.n, self.shape, self.dtype, self._rng = int(n), (), np.dtype(np.int64), rng

    def sample(self):
        return np.int64(self._rng.integers(self.n))

    def seed(self, seed=None):
        """A generator of its own for sample(), from `seed`, as gymnasium's spaces seed."""
        self._rng = np.random.default_rng(seed)
        return [seed]

    def contains(self, x):
        a = np.asarray(x)
        return a.ndim == 0 and np.issubdtype(a.dtype, np.integer) and 0 <= int(a) < self.n

    def __repr__(self):
        return f"Discrete({self.n})"


class Box:
    """gymnasium.spaces.Box's interface: the states between low and high (float64)."""

    def __init__(self, low, high, rng):
        self.low, self.high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
        self.shape, self.dtype, self._rng = self.low.shape, np.dtype(np.float64), rng

    def sample(self):
        return self.low + (self.high - self.low) * self._rng.random(self.shape)

    def seed(self, seed=None):
        """A generator of its own for sample(), from `seed`, as gymnasium's spaces seed."""
        self._rng = np.random.default_rng(seed)
        return [seed]

    def contains(self, x):
        a = np.asarray(x, dtype=float)
        return a.shape == self.shape and bool(np.all(a >= self.low) and np.all(a <= self.high))

    def __repr__(self):
        return f"Box({self.low.tolist()}, {self.high.tolist()}, {self.shape}, float64)"


def _spaces(n, low, high, rng):
    """The action and observation spaces: gymnasium's own when it imports (so that its wrappers
    and checkers accept them), else the duck-typed ones above; seeded from the environment's
    generator either way."""
    try:
        from gymnasium import spaces
    except ImportError:
        return Discrete(n, rng), Box(low, high, rng)
    seed = int(rng.integers(2**31))
    return (spaces.Discrete(n, seed=seed),
            spaces.Box(np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64),
                       dtype=np.float64, seed=seed + 1))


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
        self._action_space, self._observation_space = _spaces(len(self.actions), self.lower,
                                                              self.upper, self._rng)
        self._state = None
        self._steps = 0

    @property
    def np_random(self):
        """The generator of the random starts (and of the spaces' samples), as gymnasium's."""
        return self._rng

    @property
    def action_space(self):
        """Discrete(len(problem.actions)): an action is an index into problem.actions."""
        return self._action_space

    @property
    def observation_space(self):
        """Box(lower, upper): the model's state bounds."""
        return self._observation_space

    def close(self):
        """Nothing to release (gymnasium's interface)."""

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
        if seed is not None:  # the starts' generator; the spaces keep theirs, as in gymnasium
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
        """One step with an action index (an integer) or an action vector (floats). Returns (observation, reward,
        terminated, truncated, info); info["in_goal"] says whether the new state is in the
        model's goal set (None for a model without one)."""
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        u = np.asarray(action)
        # An integer is an index (a discrete agent's, action_space's), in any shape of one
        # element: np.array([1]) is action 1, not a force of 1. An action vector is of floats.
        if np.issubdtype(u.dtype, np.integer) and u.size == 1:
            if not 0 <= int(u.reshape(())) < len(self.actions):
                raise ValueError(f"action index {int(u.reshape(()))} is outside 0 to "
                                 f"{len(self.actions) - 1}")
            u = self.actions[int(u.reshape(()))]
        elif np.issubdtype(u.dtype, np.integer):
            raise ValueError(f"action {u.tolist()}: integers are an action's index (one of them); "
                             f"an action vector is of floats")
        u = np.asarray(u, dtype=float).reshape(self.actions.shape[1])
        x, reward, terminal = self.problem.step(self._state, u)
        self._state = x
        self._steps += 1
        goal = self.problem.in_goal(x)
        info = {"in_goal": None if goal is None else bool(goal[0]), "steps": self._steps}
        truncated = (not terminal and self.max_steps is not None
                     and self._steps >= self.max_steps)
        return x.copy(), float(reward), bool(terminal), bool(truncated), info
