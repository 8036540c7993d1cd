# SPDX-License-Identifier: MIT
"""Models written in Python (fuzzyq.model_problem): the numpy car on the hill against the
built-in, the compiler's calls in blocks over the centres and actions in row order, the errors a
model's function gets (named by sample), saved solutions tied to the model, and Ctrl-C during a
long compile."""
import os
import signal
import subprocess
import sys
import tempfile
import traceback
import unittest

import numpy as np

import fuzzyq

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "examples", "python"))
import car_on_hill  # noqa: E402  (the example's model, as its users run it)

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "probe"))
import resign  # noqa: E402  (the adversary's tool: re-signs an edited file)


def small(step, **kw):
    """A 2-D problem of 5 x 5 centres and two actions over step."""
    kw.setdefault("max_abs_reward", 1.0)
    return fuzzyq.model_problem(step, centers=[np.linspace(0, 1, 5), np.linspace(-1, 1, 5)],
                                actions=[-1.0, 1.0], gamma=0.9, **kw)


def drift(X, U):
    return np.clip(X + 0.1 * U, [0, -1], [1, 1]), -np.abs(X[:, 0])


class CarOnHill(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.builtin = fuzzyq.problem("car-on-hill")

    def test_the_numpy_model_gives_the_builtins_theta(self):
        for variant in ("parallel", "serial"):
            ours = fuzzyq.solve(car_on_hill.problem, variant)
            theirs = fuzzyq.solve(self.builtin, variant)
            self.assertEqual(ours.iterations, theirs.iterations, variant)
            self.assertLessEqual(np.max(np.abs(ours.theta - theirs.theta)), 1e-12, variant)
        starts = np.stack(np.meshgrid(np.linspace(-0.9, 0.9, 5), np.linspace(-2.5, 2.5, 5)),
                          axis=-1).reshape(-1, 2)
        a, b = ours.evaluate(starts), theirs.evaluate(starts)
        self.assertEqual(a["horizon"], b["horizon"])
        self.assertLessEqual(np.max(np.abs(a["returns"] - b["returns"])), 1e-12)
        self.assertEqual(a["fraction_reaching_goal"], b["fraction_reaching_goal"])

    def test_its_steps_are_the_builtins(self):
        X = np.random.default_rng(1).uniform([-1, -3], [1, 3], size=(200, 2))
        U = np.where(np.arange(200)[:, None] % 2 == 0, -4.0, 4.0)
        ours = car_on_hill.problem.step(X, U)
        theirs = self.builtin.step(X, U)
        self.assertLessEqual(np.max(np.abs(ours[0] - theirs[0])), 1e-12)
        self.assertTrue(np.array_equal(ours[1], theirs[1]))
        self.assertTrue(np.array_equal(ours[2], theirs[2]))
        self.assertTrue(np.array_equal(car_on_hill.problem.in_goal(X), self.builtin.in_goal(X)))


class Calls(unittest.TestCase):
    def test_one_call_per_block_over_the_rows_in_order(self):
        calls = []

        def record(X, U):
            calls.append((X.copy(), U.copy()))
            return drift(X, U)

        p = small(record)
        fuzzyq.solve(p, max_iter=1)
        self.assertEqual(len(calls), 1)  # 50 rows, one block
        X, U = calls[0]
        centres = np.stack(np.meshgrid(*p.centers, indexing="ij"), axis=-1).reshape(-1, 2)
        # Row r is state r // actions with action r % actions: the rows of theta, in order.
        self.assertTrue(np.array_equal(X, np.repeat(centres, 2, axis=0)))
        self.assertTrue(np.array_equal(U[:, 0], np.tile([-1.0, 1.0], 25)))

        calls.clear()
        fuzzyq.solve(small(record, batch=16), max_iter=1, threads=2)
        sizes = [len(x) for x, _ in calls]
        self.assertEqual(sum(sizes), 50)
        self.assertLessEqual(max(sizes), 16)

    def test_the_problems_serial_order_holds(self):
        matlab = fuzzyq.solve(small(drift, serial_order="matlab"), "serial")
        self.assertTrue(np.array_equal(
            matlab.theta, fuzzyq.solve(small(drift), "serial", serial_order="matlab").theta))
        with self.assertRaisesRegex(ValueError, "serial"):
            small(drift, serial_order="sideways")

    def test_the_same_theta_whatever_the_batch(self):
        a = fuzzyq.solve(small(drift), "serial")
        b = fuzzyq.solve(small(drift, batch=3), "serial", threads=2)
        self.assertTrue(np.array_equal(a.theta, b.theta))


class Errors(unittest.TestCase):
    def test_a_function_that_raises(self):
        def boom(X, U):
            raise RuntimeError("boom")

        with self.assertRaisesRegex(fuzzyq.InputError,
                                    r"failed on the 50 samples of rows 0 to 49 .*"
                                    r"raised RuntimeError: boom"):
            fuzzyq.solve(small(boom))

    def test_the_users_exception_is_the_cause(self):
        def boom(X, U):
            raise RuntimeError("boom")

        with self.assertRaises(fuzzyq.InputError) as caught:
            fuzzyq.solve(small(boom))
        cause = caught.exception.__cause__
        self.assertIsInstance(cause, RuntimeError)
        self.assertEqual(str(cause), "boom")
        frames = traceback.extract_tb(cause.__traceback__)
        self.assertEqual(frames[-1].name, "boom")  # the user's own frame, not a pasted text
        self.assertNotIn("Traceback", str(caught.exception))

        def interrupted(X, U):
            raise KeyboardInterrupt

        with self.assertRaises(KeyboardInterrupt):
            fuzzyq.solve(small(interrupted))

        def exits(X, U):
            sys.exit(7)

        with self.assertRaises(SystemExit) as stopped:
            fuzzyq.compile(small(exits))
        self.assertEqual(stopped.exception.code, 7)

    def test_wrong_shapes_and_types(self):
        cases = [
            (lambda X, U: (X[:, :1], np.zeros(len(X))), r"X_next has shape \(50, 1\) .* "
             r"expected \(50, 2\)"),
            (lambda X, U: (X, np.zeros(3)), r"R has shape \(3,\) .* expected \(50,\)"),
            (lambda X, U: X, r"returned a ndarray where \(X_next, R\)"),
            (lambda X, U: (X, "none"), r"R is a str, not an array of numbers|R has shape"),
        ]
        for step, message in cases:
            with self.assertRaisesRegex(fuzzyq.InputError, message):
                fuzzyq.solve(small(step))

    def test_a_nan_is_named_by_its_sample(self):
        def nan(X, U):
            R = np.zeros(len(X))
            R[7] = np.nan
            return X, R

        with self.assertRaisesRegex(fuzzyq.InputError,
                                    r"reward nan for state 3 \(center \[0, 0.5\]\) and action 1"):
            fuzzyq.solve(small(nan))

    def test_a_nan_terminal_flag_is_refused_at_its_sample(self):
        def nan_flags(X, U):
            flags = np.zeros(len(X))
            flags[5] = np.nan
            return X, -np.abs(X[:, 0]), flags

        with self.assertRaisesRegex(fuzzyq.InputError, r"terminal = nan for the state \[0, "):
            fuzzyq.solve(small(nan_flags))

    def test_an_understated_reward_bound(self):
        with self.assertRaisesRegex(fuzzyq.InputError, "declare at least 1"):
            fuzzyq.solve(small(drift, max_abs_reward=0.5))
        with self.assertRaisesRegex(ValueError, "max_abs_reward"):
            small(drift, max_abs_reward=0)

    def test_the_partition_is_checked(self):
        with self.assertRaisesRegex(ValueError, r"centers\[1\].*increasing"):
            fuzzyq.model_problem(drift, centers=[[0, 1], [1, 0]], actions=[0.0],
                                 max_abs_reward=1, gamma=0.9)
        with self.assertRaisesRegex(ValueError, r"bounds\[0\]"):
            fuzzyq.model_problem(drift, centers=[[0, 1], [0, 1]], actions=[0.0],
                                 max_abs_reward=1, gamma=0.9, bounds=([0.5, 0], [1, 1]))
        with self.assertRaisesRegex(ValueError, "gamma"):
            fuzzyq.model_problem(drift, centers=[[0, 1]], actions=[0.0], max_abs_reward=1,
                                 gamma=1.5)


class Problems(unittest.TestCase):
    def test_a_periodic_dimension(self):
        def turn(X, U):
            return X + 0.3 * U, np.cos(X[:, 0])

        p = fuzzyq.model_problem(turn, centers=[np.linspace(-np.pi, np.pi, 12, endpoint=False)],
                                 periods=[2 * np.pi], actions=[-1.0, 1.0], max_abs_reward=1,
                                 gamma=0.9)
        self.assertEqual(p.periods, [2 * np.pi])
        lower, upper = p.state_bounds
        self.assertEqual((lower[0], upper[0]), (-np.pi, np.pi))
        r = fuzzyq.solve(p)
        # The seam is one centre: x and x + period have the same value.
        self.assertTrue(np.allclose(r.q([[0.1]]), r.q([[0.1 + 2 * np.pi]]), atol=1e-12))

    def test_runs_and_the_environment_use_the_function(self):
        p = small(drift)
        r = fuzzyq.solve(p)
        run = r.simulate([0.5, 0.0], 4)
        x = np.array([[0.5, 0.0]])
        for k in range(4):
            x, _ = drift(x, run["actions"][k][None, :])
            self.assertTrue(np.array_equal(run["states"][k + 1], x[0]))
        env = fuzzyq.Env(p, x0=[0.5, 0.0])
        obs, _ = env.reset()
        obs, reward, *_ = env.step(0)
        self.assertTrue(np.array_equal(obs, drift(np.array([[0.5, 0.0]]), np.array([[-1.0]]))[0][0]))

    def test_a_solution_belongs_to_its_model(self):
        p = small(drift, name="drift", parameters={"gain": 0.1})
        r = fuzzyq.solve(p, "serial")
        with tempfile.TemporaryDirectory() as d:
            fuzzyq.save(d, [r])
            with self.assertRaisesRegex(ValueError, "problem=p"):
                fuzzyq.load(d)
            back = fuzzyq.load(d, problem=p)
            self.assertTrue(np.array_equal(back.theta, r.theta))
            other = small(drift, name="drift", parameters={"gain": 0.2})
            with self.assertRaisesRegex(fuzzyq.InputError, "gain"):
                fuzzyq.load(d, problem=other)

            def changed(X, U):
                return drift(X, 2 * U)

            with self.assertRaises(fuzzyq.InputError):  # another function: another definition
                fuzzyq.load(d, problem=small(changed, name="drift", parameters={"gain": 0.1}))

            # The same source with another constant behind it (a closure): the text matches, the
            # behaviour's fingerprint (step at a few probe samples) does not.
            def behind(gain):
                def step(X, U):
                    return np.clip(X + gain * U, [0, -1], [1, 1]), -np.abs(X[:, 0]) - gain * 8

                return step

            same = small(behind(0.1), name="closure", max_abs_reward=4.0)
            g = fuzzyq.solve(same, "serial")
            fuzzyq.save(d, [g])
            self.assertTrue(np.array_equal(fuzzyq.load(d, problem=same).theta, g.theta))
            other = small(behind(0.3), name="closure", max_abs_reward=4.0)
            with self.assertRaisesRegex(fuzzyq.InputError, r"definition differs .* at line \d+: "
                                                           r".*# behaviour: FNV-1a 64"):
                fuzzyq.load(d, problem=other)
            # A theta edited and signed again passes its checksum; the sweep that checks it
            # against its bound refuses it (unless asked not to check).
            path = os.path.join(d, "theta-serial.npy")
            theta = np.load(path)
            theta[3, 1] += 5.0
            np.save(path, theta)
            resign.resign_theta(d, "serial")
            with self.assertRaisesRegex(fuzzyq.InputError, "serial theta is not within its "
                                                           "recorded bound"):
                fuzzyq.load(d, problem=same)
            self.assertEqual(fuzzyq.load(d, problem=same, verify=False).theta[3, 1], theta[3, 1])


class Interrupts(unittest.TestCase):
    def test_ctrl_c_stops_a_long_compile(self):
        script = (
            "import os, signal, time, numpy as np, fuzzyq\n"
            "calls = []\n"
            "def slow(X, U):\n"
            "    calls.append(len(X))\n"
            "    if len(calls) == 2: os.kill(os.getpid(), signal.SIGINT)\n"
            "    time.sleep(0.05)\n"
            "    return X, np.zeros(len(X))\n"
            "p = fuzzyq.model_problem(slow, centers=[np.linspace(0, 1, 1000)] * 2,\n"
            "                         actions=[0.0], max_abs_reward=1, gamma=0.9, batch=1000)\n"
            "try:\n"
            "    fuzzyq.solve(p, threads=1)\n"
            "except KeyboardInterrupt:\n"
            "    print('interrupted', len(calls))\n")
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                             timeout=120, check=True)
        self.assertIn("interrupted", out.stdout)
        self.assertLess(int(out.stdout.split()[-1]), 100)  # of 1000 blocks


def noisy_map(X, U, W):
    """tests/data/noisy-map.toml in numpy: a damped double integrator pushed by W."""
    p, v = X[:, 0], X[:, 1]
    next_p = np.clip(p + 0.1 * v, -1, 1)
    next_v = np.clip(0.9 * v + 0.1 * U[:, 0] + W[:, 0], -1, 1)
    goal = next_p > 0.8
    return (np.stack([next_p, next_v], axis=1),
            np.where(goal, 1.0, -0.1 * p**2 - 0.01 * U[:, 0]**2), goal)


PUSH = {"name": "push", "distribution": "discrete", "values": [-0.2, 0.3],
        "probabilities": [0.6, 0.4]}


class NoisyModel(unittest.TestCase):
    """A numpy model with disturbances: step(X, U, W), the expectation in the solve, draws in the
    runs."""

    @classmethod
    def setUpClass(cls):
        cls.file = fuzzyq.problem_file(os.path.join(os.path.dirname(__file__), "..", "data",
                                                    "noisy-map.toml"))
        cls.numpy = fuzzyq.model_problem(
            noisy_map, [np.linspace(-1, 1, 11), np.linspace(-1, 1, 9)], [-1.0, 0.0, 1.0],
            max_abs_reward=1.0, gamma=0.9, delta=1e-12, name="noisy-map-numpy", noise=[PUSH])

    def test_the_numpy_model_gives_the_problem_files_theta(self):
        a = fuzzyq.solve(self.numpy, variant="serial")
        b = fuzzyq.solve(self.file, variant="serial")
        self.assertEqual(a.iterations, b.iterations)
        self.assertLess(np.abs(a.theta - b.theta).max(), 1e-9)

    def test_w_holds_the_nodes(self):
        seen = []

        def record(X, U, W):
            seen.append(W.copy())
            return noisy_map(X, U, W)

        p = fuzzyq.model_problem(record, [np.linspace(-1, 1, 3), np.linspace(-1, 1, 3)], [0.0],
                                 max_abs_reward=1.0, gamma=0.9, noise=[PUSH])
        fuzzyq.solve(p, variant="parallel")
        w = np.concatenate(seen)
        self.assertEqual(w.shape[1], 1)
        self.assertEqual(sorted(set(w[:, 0])), [-0.2, 0.3])

    def test_runs_draw_from_the_distribution_with_a_seed(self):
        r = fuzzyq.solve(self.numpy, variant="serial")
        starts = np.array([[0.0, 0.0], [0.5, 0.2]])
        a = r.evaluate(starts, runs=12, seed=4)
        b = r.evaluate(starts, runs=12, seed=4, threads=1)
        self.assertEqual(a["runs"], 12)
        np.testing.assert_array_equal(a["returns"], b["returns"])
        self.assertTrue((a["return_standard_errors"] > 0).all())
        self.assertNotEqual(r.evaluate(starts, runs=12, seed=5)["mean_return"], a["mean_return"])
        one = r.simulate([0.0, 0.0], 30, seed=9)
        self.assertEqual(one["discounted_return"],
                         r.simulate([0.0, 0.0], 30, seed=9)["discounted_return"])

    def test_bad_noise_is_refused_naming_the_key(self):
        for noise, what in (([{"name": "w", "distribution": "normal", "mean": 0, "std": -1,
                               "samples": 3}], "std = -1"),
                            ([dict(PUSH, probabilities=[0.5, 0.4])], "not 1 within"),
                            ([dict(PUSH, distribution="poisson")], "'poisson' is not one of"),
                            ([dict(PUSH, samples=3)], "unknown key 'samples'"),
                            ([PUSH, PUSH], "used twice")):
            with self.subTest(what=what), self.assertRaisesRegex(ValueError, what):
                fuzzyq.model_problem(noisy_map, [np.linspace(-1, 1, 3)] * 2, [0.0],
                                     max_abs_reward=1.0, gamma=0.9, noise=noise)


if __name__ == "__main__":
    unittest.main()
