# SPDX-License-Identifier: MIT
"""The Python module against the library and the command line: the paper's counts, theta without
a copy and bitwise the command line's, options by name, policies at the centres, progress
callbacks, the GIL released during a solve, and Ctrl-C. Run by ctest (python.module) with
PYTHONPATH at the build tree's python/ and FUZZYQ_CLI naming the fuzzyq program."""
import copy
import inspect
import json
import os
import pickle
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import warnings

import numpy as np

import fuzzyq


CLI = os.environ["FUZZYQ_CLI"]


def hold(X, U):
    """A model that stays where it is (module level, so that its problem pickles)."""
    return X, -np.abs(X[:, 0])


def push(X, U):
    """A model that forgets to clip: its outer centres leave the bounds [-1, 1]."""
    return X + U, -np.abs(X[:, 0]) / 2


_HIV = dict(l1=10000, d1=0.01, k1=8e-7, l2=31.98, d2=0.01, f=0.34, k2=1e-4, delta=0.7, m1=1e-5,
            m2=1e-5, NT=100, c=13, rho1=1, rho2=1, lE=1, bE=0.3, Kb=100, dE=0.25, Kd=500,
            deltaE=0.1)


def hiv_rhs(X, U):
    """problems/hiv-therapy.toml's derivatives in numpy, the same operations in the same order."""
    g = _HIV
    T1, T2, T1s, T2s, V, E = X.T
    e1, e2 = U.T
    return np.stack([
        g["l1"] - g["d1"] * T1 - (1 - e1) * g["k1"] * V * T1,
        g["l2"] - g["d2"] * T2 - (1 - g["f"] * e1) * g["k2"] * V * T2,
        (1 - e1) * g["k1"] * V * T1 - g["delta"] * T1s - g["m1"] * E * T1s,
        (1 - g["f"] * e1) * g["k2"] * V * T2 - g["delta"] * T2s - g["m2"] * E * T2s,
        (1 - e2) * g["NT"] * g["delta"] * (T1s + T2s) - g["c"] * V
        - ((1 - e1) * g["rho1"] * g["k1"] * T1 + (1 - g["f"] * e1) * g["rho2"] * g["k2"] * T2) * V,
        g["lE"] + g["bE"] * (T1s + T2s) / (T1s + T2s + g["Kb"]) * E
        - g["dE"] * (T1s + T2s) / (T1s + T2s + g["Kd"]) * E - g["deltaE"] * E], axis=1)


class PaperExperiment(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.problem = fuzzyq.problem("navigation-uniform")
        cls.parallel, cls.serial = fuzzyq.solve_all(cls.problem, "both")

    def test_counts(self):
        self.assertEqual(self.parallel.iterations, 343)
        self.assertEqual(self.serial.iterations, 339)
        for r in (self.parallel, self.serial):
            self.assertTrue(r.converged)
            self.assertEqual(len(r.deltas), r.iterations)
            self.assertLessEqual(r.final_delta, 0.01)
            self.assertAlmostEqual(r.error_bound, 0.98 * r.final_delta / 0.02)

    def test_theta_is_the_command_lines_bitwise(self):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([os.environ["FUZZYQ_CLI"], "--quiet", "solve", "--variant", "both",
                            "--out", out], check=True, stdout=subprocess.DEVNULL)
            for r in (self.parallel, self.serial):
                saved = np.load(os.path.join(out, f"theta-{r.variant}.npy"))
                self.assertTrue(np.array_equal(saved, r.theta), r.variant)

    def test_every_variants_theta_is_the_command_lines_bitwise(self):
        p = fuzzyq.problem("navigation-uniform").with_grid([13, 13, 5, 5])
        ours = fuzzyq.solve_all(p, "all", threads=2)
        self.assertEqual(len(ours), 6)
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([os.environ["FUZZYQ_CLI"], "--quiet", "solve", "--problem",
                            "navigation-uniform", "--grid", "13,13,5,5", "--variant", "all",
                            "--threads", "2", "--out", out], check=True,
                           stdout=subprocess.DEVNULL)
            for r in ours:
                saved = np.load(os.path.join(out, f"theta-{r.variant}.npy"))
                self.assertTrue(np.array_equal(saved, r.theta), r.variant)

    def test_theta_is_the_librarys_own_storage(self):
        a = self.parallel.theta
        # The array's data pointer is the address of the result's std::vector<double> storage.
        self.assertEqual(a.__array_interface__["data"][0], self.parallel._theta_address)

    def test_theta_is_a_read_only_view(self):
        a, b = self.parallel.theta, self.parallel.theta
        self.assertEqual(a.shape, (self.problem.states, 9))
        self.assertFalse(a.flags.owndata)
        self.assertFalse(a.flags.writeable)
        self.assertTrue(np.shares_memory(a, b))  # both views of the result's one storage
        with self.assertRaises(ValueError):
            a[0, 0] = 1.0

    def test_policies_at_the_centres(self):
        # At a centre its own membership is 1 and every other 0, so the interpolated Q-function
        # is that centre's theta row, the crisp policy its argmax (ties to the lowest action),
        # and the interpolated policy equals the crisp one (the paper's section 6.1).
        c = self.problem.centers
        grid = np.stack(np.meshgrid(*c, indexing="ij"), axis=-1).reshape(-1, self.problem.dims)
        theta = self.parallel.theta
        self.assertTrue(np.array_equal(self.parallel.q(grid), theta))
        best = self.problem.actions[np.argmax(theta, axis=1)]
        self.assertTrue(np.array_equal(self.parallel.policy(grid), best))
        self.assertTrue(np.array_equal(self.parallel.policy(grid, interpolated=True), best))
        self.assertEqual(self.parallel.policy(grid[3]).shape, (2,))
        with self.assertRaisesRegex(ValueError, r"shape \(n, 4\)"):
            self.parallel.policy([[1.0, 2.0]])
        with self.assertRaisesRegex(ValueError, "is nan"):
            self.parallel.q([[np.nan, 0.0, 0.0, 0.0]])


class Options(unittest.TestCase):
    def test_certified_bound_and_plans(self):
        p = fuzzyq.problem("navigation-uniform").with_grid([13, 13, 5, 5])
        r = fuzzyq.solve(p, "parallel-self", bound=0.49, threads=2)
        self.assertTrue(r.converged)
        self.assertLessEqual(r.error_bound, 0.49)
        self.assertEqual(r.options["bound"], 0.49)
        # The plan changes the speed, never a bit of theta.
        rows = fuzzyq.solve(p, "parallel", sweep_order="rows")
        cells = fuzzyq.solve(p, "parallel", sweep_order="cells")
        self.assertEqual((rows.plan["body"], cells.plan["body"]), ("rows", "cells"))
        self.assertTrue(np.array_equal(rows.theta, cells.theta))
        # The span certificate: fewer sweeps to the same bound, and theta* within it.
        span = fuzzyq.solve(p, "parallel", bound=0.49, certificate="span")
        contraction = fuzzyq.solve(p, "parallel", bound=0.49)
        star = fuzzyq.solve(p, "parallel", delta=1e-9, max_iter=100000)
        self.assertEqual(span.options["certificate"], "span")
        self.assertLess(span.iterations, contraction.iterations)
        self.assertLessEqual(span.error_bound, 0.49)
        self.assertLessEqual(np.abs(span.theta - star.theta).max(), span.error_bound)
        with self.assertRaisesRegex(ValueError, "parallel variant only"):
            fuzzyq.solve(p, "serial", bound=0.49, certificate="span")
        with self.assertRaisesRegex(ValueError, "unknown certificate 'tight'"):
            fuzzyq.solve(p, "parallel", bound=0.49, certificate="tight")
        csr = fuzzyq.solve(p, "parallel", layout="csr", max_iter=5)
        self.assertEqual((csr.iterations, csr.stop_reason), (5, "max_iterations"))

    def test_wisdom_keeps_a_measured_plan(self):
        p = fuzzyq.problem("navigation-uniform").with_grid([13, 13, 5, 5])
        with tempfile.TemporaryDirectory() as d:
            wisdom = os.path.join(d, "wisdom.json")
            measured = fuzzyq.solve(p, "parallel", threads=2, plan="measure", max_iter=30,
                                    wisdom=wisdom)
            with open(wisdom) as f:
                self.assertEqual(json.load(f)["format"], "fuzzyq-plan-wisdom")
            again = fuzzyq.solve(p, "parallel", threads=2, max_iter=30, wisdom=wisdom)
        self.assertEqual(again.plan["decided_by"], "wisdom")
        self.assertEqual(again.plan["body"], measured.plan["body"])
        self.assertTrue(np.array_equal(again.theta, measured.theta))

    def test_warm_start(self):
        p = fuzzyq.problem("navigation-uniform")
        r = fuzzyq.solve(p, "serial")
        again = fuzzyq.solve(p, "serial", theta0=r.theta)
        self.assertEqual(again.iterations, 1)
        self.assertLessEqual(again.final_delta, 0.01)
        with self.assertRaisesRegex(ValueError, r"shape \(729, 9\)"):
            fuzzyq.solve(p, "serial", theta0=np.zeros((3, 3)))

    def test_value_order_from_a_start_is_the_command_lines_bitwise(self):
        # The value order comes from the start: a partial solve saved, then started from in Python
        # (theta0) and on the command line (--warm-start of the same grid, which interpolates to
        # the same values).
        p = fuzzyq.problem("navigation-uniform").with_grid([13, 13, 5, 5])
        start = fuzzyq.solve(p, "parallel", max_iter=40)
        ours = fuzzyq.solve(p, "block-gs-self", serial_order="value", theta0=start.theta,
                            threads=2, bound=0.49)
        index = fuzzyq.solve(p, "block-gs-self", theta0=start.theta, threads=2, bound=0.49)
        self.assertLess(ours.iterations, index.iterations)
        self.assertLessEqual(ours.error_bound, 0.49)
        with tempfile.TemporaryDirectory() as d:
            fuzzyq.save(os.path.join(d, "start"), [start])
            subprocess.run([os.environ["FUZZYQ_CLI"], "--quiet", "solve", "--problem",
                            "navigation-uniform", "--grid", "13,13,5,5", "--variant",
                            "block-gs-self", "--serial-order", "value", "--threads", "2",
                            "--bound", "0.49", "--warm-start", os.path.join(d, "start"),
                            "--out", os.path.join(d, "cli")], check=True,
                           stdout=subprocess.DEVNULL)
            saved = np.load(os.path.join(d, "cli", "theta-block-gs-self.npy"))
            self.assertTrue(np.array_equal(saved, ours.theta))

    def test_warm_start_from_a_saved_solution_is_the_command_lines_bitwise(self):
        # warm_start= a saved solution on another grid: interpolated onto the centres, the same
        # bits and record as fuzzyq solve --warm-start; another model's solution is refused.
        coarse = fuzzyq.problem("navigation-uniform").with_grid([9, 9, 3, 3])
        fine = fuzzyq.problem("navigation-uniform").with_grid([13, 13, 5, 5])
        with tempfile.TemporaryDirectory() as d:
            start = os.path.join(d, "start")
            fuzzyq.save(start, [fuzzyq.solve(coarse, "serial", bound=0.5)])
            ours = fuzzyq.solve(fine, "parallel", bound=0.49, warm_start=start)
            self.assertEqual(ours.warm_start["solution"], start)
            self.assertEqual(ours.warm_start["variant"], "serial")
            self.assertIsNone(ours.solve_plan["warm_grid"])
            cold = fuzzyq.solve(fine, "parallel", bound=0.49)
            self.assertLess(ours.iterations, cold.iterations)
            subprocess.run([os.environ["FUZZYQ_CLI"], "--quiet", "solve", "--problem",
                            "navigation-uniform", "--grid", "13,13,5,5", "--variant", "parallel",
                            "--bound", "0.49", "--warm-start", start,
                            "--out", os.path.join(d, "cli")], check=True,
                           stdout=subprocess.DEVNULL)
            saved = np.load(os.path.join(d, "cli", "theta-parallel.npy"))
            self.assertTrue(np.array_equal(saved, ours.theta))
            with open(os.path.join(d, "cli", "results.json")) as f:
                self.assertEqual(json.load(f)["warm_start"]["parallel"]["solution"], start)
            with self.assertRaisesRegex(fuzzyq.InputError,
                                        "warm_start = .* is a solution of model "
                                        "'navigation-uniform', not of this problem's 'car-on-hill'"):
                fuzzyq.solve(fuzzyq.problem("car-on-hill"), "parallel", warm_start=start)
            with self.assertRaisesRegex(ValueError, "at most one of warm_grid, theta0, warm_start"):
                fuzzyq.solve(fine, "parallel", warm_start=start, warm_grid=[7, 7, 3, 3])

    def test_warm_grid_is_the_command_lines_bitwise(self):
        # The one-call certified path: a coarse grid solved by the parallel variant under the span
        # certificate, then Gauss-Seidel in the value order of its interpolated theta; the same
        # bits as fuzzyq solve --warm-grid --warm-variant.
        p = fuzzyq.problem("navigation-uniform").with_grid([13, 13, 5, 5])
        ours = fuzzyq.solve(p, "block-gs-self", serial_order="value", threads=2, bound=0.49,
                            warm_grid=(7, 7, 3, 3), warm_variant="parallel")
        w = ours.warm_start
        self.assertEqual(w["grid"], [7, 7, 3, 3])
        self.assertEqual((w["variant"], w["certificate"]), ("parallel", "span"))
        self.assertEqual(w["rows"], 7 * 7 * 3 * 3 * 9)
        self.assertGreater(w["iterations"], 0)
        self.assertGreaterEqual(w["seconds"], w["solve_seconds"])
        self.assertLessEqual(ours.error_bound, 0.49)
        cold = fuzzyq.solve(p, "block-gs-self", threads=2, bound=0.49)
        self.assertIsNone(cold.warm_start)
        self.assertLess(ours.iterations, cold.iterations)
        # Each variant's own coarse solve (no warm_variant): the contraction bound for Gauss-Seidel.
        own = fuzzyq.solve(p, "serial", bound=0.49, warm_grid=[7, 7, 3, 3])
        self.assertEqual((own.warm_start["variant"], own.warm_start["certificate"]),
                         ("serial", "contraction"))
        with tempfile.TemporaryDirectory() as d:
            for flags, mine in (([], own), (["--warm-variant", "parallel"], ours)):
                variant = mine.variant
                subprocess.run([os.environ["FUZZYQ_CLI"], "--quiet", "solve", "--problem",
                                "navigation-uniform", "--grid", "13,13,5,5", "--variant", variant,
                                "--serial-order", mine.options["serial_order"], "--threads",
                                str(mine.threads), "--bound", "0.49", "--warm-grid", "7,7,3,3",
                                *flags, "--out", os.path.join(d, variant)], check=True,
                               stdout=subprocess.DEVNULL)
                saved = np.load(os.path.join(d, variant, f"theta-{variant}.npy"))
                self.assertTrue(np.array_equal(saved, mine.theta), variant)
                with open(os.path.join(d, variant, "results.json")) as f:
                    record = json.load(f)["warm_start"][variant]
                self.assertEqual(record["iterations"], mine.warm_start["iterations"])
                self.assertEqual(record["certificate"], mine.warm_start["certificate"])
                # fuzzyq.save records the same warm start as the command line's results.json.
                fuzzyq.save(os.path.join(d, "saved-" + variant), [mine])
                with open(os.path.join(d, "saved-" + variant, "results.json")) as f:
                    saved_record = json.load(f)["warm_start"][variant]
                for key in ("grid", "variant", "certificate", "rows", "iterations"):
                    self.assertEqual(saved_record[key], record[key], key)
        # solve_all with one warm_variant: one coarse solve, the same start for each variant.
        both = fuzzyq.solve_all(p, "parallel,serial", bound=0.49, warm_grid=(7, 7, 3, 3),
                                warm_variant="parallel")
        self.assertEqual([r.warm_start["iterations"] for r in both], [w["iterations"]] * 2)
        self.assertEqual(both[1].iterations,
                         fuzzyq.solve(p, "serial", bound=0.49, warm_grid=(7, 7, 3, 3),
                                      warm_variant="parallel").iterations)

    def test_a_bound_alone_is_the_command_lines_planned_route(self):
        # No variant named and a bound: the solve plan's route (here a coarse start, since
        # 9 x 9 x 3 x 3 has under an eighth of 17 x 17 x 5 x 5's rows), the same bits and the same
        # record as fuzzyq solve --bound, and as the route's own keywords.
        p = fuzzyq.problem("navigation-uniform").with_grid([17, 17, 5, 5])
        planned = fuzzyq.solve(p, bound=0.49, threads=2)
        plan = planned.solve_plan
        self.assertEqual(plan["decided_by"], "goal")
        self.assertEqual(planned.variant, "block-gs-self")
        self.assertEqual((plan["warm_grid"], plan["serial_order"]), ("9,9,3,3", "value"))
        self.assertLessEqual(planned.error_bound, 0.49)
        spelled = fuzzyq.solve(p, "block-gs-self", serial_order="value", bound=0.49, threads=2,
                               warm_grid=(9, 9, 3, 3), warm_variant="parallel")
        self.assertTrue(np.array_equal(spelled.theta, planned.theta))
        self.assertEqual(spelled.solve_plan["decided_by"], "request")
        # Without a bound, no variant is the parallel one, as named.
        self.assertEqual(fuzzyq.solve(p, max_iter=3).variant, "parallel")
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([os.environ["FUZZYQ_CLI"], "--quiet", "solve", "--problem",
                            "navigation-uniform", "--grid", "17,17,5,5", "--threads", "2",
                            "--bound", "0.49", "--out", os.path.join(d, "cli")], check=True,
                           stdout=subprocess.DEVNULL)
            saved = np.load(os.path.join(d, "cli", "theta-block-gs-self.npy"))
            self.assertTrue(np.array_equal(saved, planned.theta))
            with open(os.path.join(d, "cli", "results.json")) as f:
                cli_plan = json.load(f)["solve_plan"]
            self.assertEqual(cli_plan, plan)
            fuzzyq.save(os.path.join(d, "saved"), [planned])
            with open(os.path.join(d, "saved", "results.json")) as f:
                self.assertEqual(json.load(f)["solve_plan"], plan)
            # A recorded plan replays bitwise: from the dict, and from a solution directory.
            for recorded in (plan, os.path.join(d, "cli")):
                again = fuzzyq.solve(p, bound=0.49, threads=2, plan=recorded)
                self.assertEqual(again.solve_plan["decided_by"], "replay")
                self.assertTrue(np.array_equal(again.theta, planned.theta))
            with self.assertRaisesRegex(ValueError, "give no variant"):
                fuzzyq.solve(p, "parallel", bound=0.49, plan=plan)
            with self.assertRaisesRegex(ValueError, r"'mesure' is neither a mode \('auto', "
                                                    r"'estimate', 'measure'\)"):
                fuzzyq.solve(p, bound=0.49, plan="mesure")
            with self.assertRaisesRegex(TypeError, r"plan = 3: 'auto', 'estimate', 'measure', a "
                                                   r"solve_plan dict or a directory expected"):
                fuzzyq.solve(p, bound=0.49, plan=3)

    def test_keywords_and_flags_come_from_one_table(self):
        # The command line's solve flags and Python's keywords, listed from each front end, are
        # the table's (fuzzyq.solve_options()): every flag in --help is a row, every row's flag is
        # in --help, and every row Python takes is a keyword solve knows (and no other is).
        table = fuzzyq.solve_options()
        help_text = subprocess.run([os.environ["FUZZYQ_CLI"], "solve", "--help"], check=True,
                                   capture_output=True, text=True).stdout
        flags = set(re.findall(r"^\s+(?:-\w,)?(--[a-z][a-z0-9-]*)", help_text, re.M)) - {"--help"}
        self.assertEqual(flags, {o["flag"] for o in table if o["flag"]})
        for o in table:
            self.assertTrue(o["help"], o)
            self.assertTrue(not o["flag"] or o["flag"] == "--" + o["keyword"].replace("_", "-"), o)
            self.assertTrue(o["flag"] or o["cli"], o)  # a Python-only keyword says the CLI's way
        with self.assertRaises(ValueError) as caught:
            fuzzyq.solve(fuzzyq.problem("dc-motor"), no_such_option=1)
        known = re.search(r"\(known: (.*)\)", str(caught.exception)).group(1).split(", ")
        self.assertEqual(set(known), {o["keyword"] for o in table if not o["python"]})
        # The keywords the command line's flags gained in Python: a memory limit refused before
        # the compile, and the sweep-terms limit.
        big = fuzzyq.problem("navigation-uniform").with_grid([3000, 3000, 2, 2])
        with self.assertRaisesRegex(MemoryError, r"more than max_memory = 1G"):
            fuzzyq.solve(big, max_iter=1, max_memory="1G")
        with self.assertRaisesRegex(MemoryError, r"more than max_memory = 1000"):
            fuzzyq.solve(fuzzyq.problem("dc-motor"), max_memory=1000)
        with self.assertRaisesRegex(ValueError, r"max_memory = '8X' is not a size"):
            fuzzyq.solve(fuzzyq.problem("dc-motor"), max_memory="8X")
        with self.assertRaisesRegex(MemoryError, r"corner x action terms"):
            fuzzyq.solve(fuzzyq.problem("dc-motor"), max_sweep_terms=10)


        p = fuzzyq.problem("navigation-uniform")
        with self.assertRaisesRegex(ValueError,
                                    r"warm_grid = 81,9,3,3: 81 centers in dimension 0 are more "
                                    r"than the problem's 9"):
            fuzzyq.solve(p, warm_grid=(81, 9, 3, 3))
        with self.assertRaisesRegex(ValueError, r"warm_grid = 5,5: 2 counts for the problem's 4"):
            fuzzyq.solve(p, warm_grid=(5, 5))
        with self.assertRaisesRegex(ValueError, "grid count 1 for dimension 2 must be at least 2"):
            fuzzyq.solve(p, warm_grid=(5, 5, 1, 3))
        with self.assertRaisesRegex(ValueError, "warm_variant = 'serial' names the variant of "
                                                "warm_grid's coarse solve: give warm_grid"):
            fuzzyq.solve(p, warm_variant="serial")
        with self.assertRaisesRegex(ValueError, "at most one of warm_grid, theta0, warm_start and resume"):
            fuzzyq.solve(p, warm_grid=(5, 5, 3, 3), theta0=np.zeros((729, 9)))
        with self.assertRaisesRegex(ValueError, "unknown variant 'fast'"):
            fuzzyq.solve(p, warm_grid=(5, 5, 3, 3), warm_variant="fast")

    def test_every_function_has_a_signature(self):
        for name in fuzzyq.__all__:
            f = getattr(fuzzyq, name)
            if callable(f) and not isinstance(f, type):
                inspect.signature(f)  # raises for a builtin without one
        solve = inspect.signature(fuzzyq.solve).parameters
        table = [o["keyword"] for o in fuzzyq.solve_options() if not o["python"]]
        self.assertEqual([k for k, p in solve.items() if p.kind == p.KEYWORD_ONLY], table)
        self.assertNotIn("theta0", inspect.signature(fuzzyq.solve_all).parameters)
        self.assertEqual(inspect.signature(fuzzyq.load).parameters["verify"].default, True)
        self.assertTrue(fuzzyq.Env.__doc__)

    def test_bad_values_name_themselves(self):
        p = fuzzyq.problem("navigation-uniform")
        with self.assertRaisesRegex(ValueError, "gamma = 1.5"):
            fuzzyq.solve(p, gamma=1.5)
        with self.assertRaisesRegex(ValueError, "unknown variant 'fast'"):
            fuzzyq.solve(p, "fast")
        with self.assertRaisesRegex(ValueError, r"unknown option 'gama' \(known: gamma, delta"):
            fuzzyq.solve(p, gama=0.9)
        with self.assertRaisesRegex(ValueError, "unknown option 'theta0'"):
            fuzzyq.solve_all(p, theta0=np.zeros((729, 9)))
        # A value of another type is a TypeError naming the keyword and what it takes.
        for keyword, value, expected in [("max_iter", "10", "an int"), ("gamma", "0.9", "a number"),
                                         ("threads", 2.5, "an int"),
                                         ("warm_grid", "21", "a list of ints"),
                                         ("checkpoint", 123, "a path"),
                                         ("progress", 42, "a callable")]:
            with self.assertRaisesRegex(TypeError, rf"^{keyword} = .*: {expected}"):
                fuzzyq.solve(p, **{keyword: value})
        with self.assertRaisesRegex(ValueError, "unknown problem 'nope'"):
            fuzzyq.problem("nope")
        with self.assertRaisesRegex(OSError, "does not exist"):
            fuzzyq.problem_file("/nonexistent/problem.toml")

    def test_problems_pickle_as_their_problem_file(self):
        p = fuzzyq.problem("dc-motor", grid=[7, 7], damping=2e-6)
        for again in (pickle.loads(pickle.dumps(p)), copy.deepcopy(p)):
            self.assertEqual(again.to_problem_file(), p.to_problem_file())
            self.assertTrue(np.array_equal(fuzzyq.solve(again, "serial").theta,
                                           fuzzyq.solve(p, "serial").theta))
        # A numpy model pickles as the call that made it, its functions by reference: an
        # importable function round-trips, a lambda is refused by pickle itself.
        numpy_model = fuzzyq.model_problem(hold, centers=[np.linspace(0, 1, 3)],
                                           actions=[0.0, 1.0], max_abs_reward=1.0, gamma=0.9,
                                           serial_order="matlab")
        for again in (pickle.loads(pickle.dumps(numpy_model)), copy.deepcopy(numpy_model)):
            self.assertEqual(again.options["serial_order"], "matlab")
            self.assertTrue(np.array_equal(fuzzyq.solve(again, "serial").theta,
                                           fuzzyq.solve(numpy_model, "serial").theta))
        lam = fuzzyq.model_problem(lambda X, U: (X, -np.abs(X[:, 0])),
                                   centers=[np.linspace(0, 1, 3)], actions=[0.0, 1.0],
                                   max_abs_reward=1.0, gamma=0.9)
        with self.assertRaises((pickle.PicklingError, AttributeError)):
            pickle.dumps(lam)

    def test_results_pickle_and_deep_copy(self):
        p = fuzzyq.problem("car-on-hill")
        for r in (fuzzyq.solve(p, "serial"), fuzzyq.solve(p, bound=0.5)):
            for again in (pickle.loads(pickle.dumps(r)), copy.deepcopy(r)):
                self.assertTrue(np.array_equal(again.theta, r.theta))
                self.assertEqual(again.iterations, r.iterations)
                self.assertEqual(again.variant, r.variant)
                self.assertEqual(again.stop_reason, r.stop_reason)
                self.assertEqual(list(again.deltas), list(r.deltas))
                self.assertEqual(again.solve_plan, r.solve_plan)
                self.assertEqual(again.problem.to_problem_file(), r.problem.to_problem_file())
                states = [[-0.5, 0.1], [0.3, -1.0]]
                self.assertTrue(np.array_equal(again.policy(states), r.policy(states)))

    def test_compile_once_solve_many(self):
        p = fuzzyq.problem("car-on-hill")
        table = fuzzyq.compile(p, layout="csr")
        self.assertEqual((table.rows, table.states, table.actions, table.layout),
                         (p.states * len(p.actions), p.states, len(p.actions), "csr"))
        self.assertIs(table.problem, table.problem)
        for gamma in (0.9, 0.95):
            self.assertTrue(np.array_equal(fuzzyq.solve(table, "serial", gamma=gamma).theta,
                                           fuzzyq.solve(p, "serial", gamma=gamma,
                                                        layout="csr").theta))
        both = fuzzyq.solve_all(table)
        self.assertEqual([r.variant for r in both], ["parallel", "serial"])
        with self.assertRaisesRegex(ValueError, "compiled in 'csr'"):
            fuzzyq.solve(table, layout="stencil")
        with self.assertRaisesRegex(ValueError, "strict_bounds applies to a compile"):
            fuzzyq.solve(table, strict_bounds=True)
        with self.assertRaisesRegex(TypeError, "a fuzzyq.Problem or a fuzzyq.Table expected"):
            fuzzyq.solve("car-on-hill")
        with tempfile.TemporaryDirectory() as d:
            fuzzyq.save_table(table, os.path.join(d, "t"))
            self.assertTrue(os.path.exists(os.path.join(d, "t", "table.json")))
            loaded = fuzzyq.load_table(os.path.join(d, "t"), p, check_rows=0)
            self.assertEqual(loaded.compile_seconds, 0.0)
            self.assertTrue(np.array_equal(fuzzyq.solve(loaded, "parallel").theta,
                                           fuzzyq.solve(table, "parallel").theta))
            # The command line reads the same files.
            out = subprocess.run([CLI, "-q", "solve", "--problem", "car-on-hill", "--table",
                                  os.path.join(d, "t"), "--variant", "parallel", "--out",
                                  os.path.join(d, "s")], capture_output=True, text=True)
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertTrue(np.array_equal(fuzzyq.load(os.path.join(d, "s")).theta,
                                           fuzzyq.solve(table, "parallel").theta))
            with self.assertRaisesRegex(ValueError, "another|identity|problem"):
                fuzzyq.load_table(os.path.join(d, "t"), fuzzyq.problem("dc-motor"))
        with self.assertRaisesRegex(MemoryError, "max_memory = 1000"):
            fuzzyq.compile(p, max_memory=1000)
        with self.assertRaisesRegex(TypeError, "max_memory"):
            fuzzyq.compile(p, max_memory=[1])
        # compile's and load_table's thread count: the TypeError solve's keywords give, and the
        # signature still says int.
        for value, kind in [(2.5, "float"), (True, "bool"), ("2", "str")]:
            with self.assertRaisesRegex(TypeError, rf"^threads = .*: an int expected, not {kind}$"):
                fuzzyq.compile(p, threads=value)
        with self.assertRaisesRegex(TypeError, r"^threads = 1\.0: an int expected, not float$"):
            fuzzyq.load_table("never-read", p, threads=1.0)  # refused before any file is read
        self.assertIn("threads: int = 0", fuzzyq.compile.__doc__.splitlines()[0])
        self.assertIn("threads: int = 0", fuzzyq.load_table.__doc__.splitlines()[0])

    def test_out_of_bounds_next_states_are_reported(self):
        unwrapped = fuzzyq.model_problem(push, centers=[np.linspace(-1, 1, 5)],
                                         actions=[-0.5, 0.5], max_abs_reward=1.0, gamma=0.9)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            fuzzyq.compile(unwrapped)
            fuzzyq.solve(unwrapped)
        messages = [str(w.message) for w in caught if w.category is fuzzyq.BoundsWarning]
        self.assertEqual(len(messages), 2)
        self.assertIn("2 of 10 next states (20.0%)", messages[0])
        self.assertIn("state 0 (center [-1]) under action 0 ([-0.5])", messages[0])
        self.assertTrue(issubclass(fuzzyq.BoundsWarning, UserWarning))
        with self.assertRaisesRegex(fuzzyq.InputError, "2 of 10 next states"):
            fuzzyq.compile(unwrapped, strict_bounds=True)
        with self.assertRaisesRegex(fuzzyq.InputError, "2 of 10 next states"):
            fuzzyq.solve(unwrapped, strict_bounds=True)
        with self.assertRaisesRegex(TypeError, "strict_bounds = 'yes': a bool expected"):
            fuzzyq.solve(unwrapped, strict_bounds="yes")
        strict = fuzzyq.model_problem(push, centers=[np.linspace(-1, 1, 5)], actions=[-0.5, 0.5],
                                      max_abs_reward=1.0, gamma=0.9, out_of_bounds="error")
        with self.assertRaises(fuzzyq.InputError):
            fuzzyq.compile(strict)
        quiet = fuzzyq.model_problem(push, centers=[np.linspace(-1, 1, 5)], actions=[-0.5, 0.5],
                                     max_abs_reward=1.0, gamma=0.9, out_of_bounds="ignore")
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            fuzzyq.compile(quiet)
        with self.assertRaisesRegex(ValueError, "out_of_bounds = 'loud'"):
            fuzzyq.model_problem(push, centers=[np.linspace(-1, 1, 5)], actions=[-0.5, 0.5],
                                 max_abs_reward=1.0, gamma=0.9, out_of_bounds="loud")

    def test_more_threads_than_cores_warn_once_in_our_words(self):
        code = ("import fuzzyq; p = fuzzyq.problem('car-on-hill')\n"
                "fuzzyq.solve(p, threads=64); fuzzyq.solve(p, threads=1)\n"
                "r = fuzzyq.solve(p, 'block-gs', threads=64); print(r.blocks)")
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertNotIn("TBB Warning", out.stderr)
        self.assertIn("threads = 64 is more than the", out.stderr)
        self.assertEqual(out.stdout.strip(), "64")

    def test_ode45_from_numpy_is_octaves(self):
        rows = [line.split(",") for line in open(os.path.join(
            os.path.dirname(__file__), "..", "data", "ode45_hiv_octave.csv")).read().split()]
        rows = [r for r in rows if r[0] == "defaults"]
        X = np.array([[float(v) for v in r[1:7]] for r in rows])
        U = np.array([[float(v) for v in r[7:9]] for r in rows])
        want = np.array([[float(v) for v in r[9:]] for r in rows])
        self.assertTrue(np.array_equal(fuzzyq.ode45(hiv_rhs, X, 5.0, args=(U,)), want))
        one = fuzzyq.ode45(hiv_rhs, X[0], 5.0, args=(U[:1],))
        self.assertEqual(one.shape, (6,))
        self.assertTrue(np.array_equal(one, want[0]))
        with self.assertRaisesRegex(ValueError, "args\\[0\\] must be an array of 48 rows"):
            fuzzyq.ode45(hiv_rhs, X, 5.0, args=(U[:3],))
        with self.assertRaisesRegex(TypeError, "expected an array of shape"):
            fuzzyq.ode45(lambda Y: Y[:, :2], X, 5.0)
        with self.assertRaisesRegex(ValueError, "rel_tol"):
            fuzzyq.ode45(lambda Y: -Y, X, 5.0, rel_tol=1e-30)
        self.assertIn("rel_tol", str(inspect.signature(fuzzyq.ode45)))

    def test_problem_parameters_and_files(self):
        with self.assertRaisesRegex(ValueError, "has no parameter 'no_such_parameter'"):
            fuzzyq.problem("dc-motor", no_such_parameter=1.0)
        # The integrators' limits hold for a built-in model's parameters as for a problem file's.
        with self.assertRaisesRegex(ValueError, r"'substeps' .* outside its range \[1, 100000\]"):
            fuzzyq.problem("car-on-hill", substeps=1e6)
        with self.assertRaisesRegex(ValueError, "'rel_tol' .* outside its range"):
            fuzzyq.problem("navigation-uniform", rel_tol=1e-300)
        p = fuzzyq.problem("dc-motor", grid=[7, 7])
        damped = fuzzyq.problem("dc-motor", grid=[7, 7], damping=2e-6)
        self.assertFalse(np.array_equal(fuzzyq.solve(p).theta, fuzzyq.solve(damped).theta))
        self.assertEqual(p.states, 49)
        self.assertEqual(len(p.periods), 2)
        self.assertEqual(p.periods, [None, None])
        with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
            f.write(p.to_problem_file())
        try:
            again = fuzzyq.problem_file(f.name)
        finally:
            os.unlink(f.name)
        a, b = fuzzyq.solve(p, "serial"), fuzzyq.solve(again, "serial")
        self.assertTrue(np.array_equal(a.theta, b.theta))


class Files(unittest.TestCase):
    def test_the_command_line_and_python_read_each_other(self):
        cli = os.environ["FUZZYQ_CLI"]
        p = fuzzyq.problem("car-on-hill")
        r = fuzzyq.solve(p, "serial")
        with tempfile.TemporaryDirectory() as d:
            mine, theirs = os.path.join(d, "python"), os.path.join(d, "cli")
            fuzzyq.save(mine, [r])
            back = fuzzyq.load(mine)
            self.assertEqual((back.variant, back.iterations), ("serial", r.iterations))
            self.assertTrue(np.array_equal(back.theta, r.theta))
            self.assertTrue(np.array_equal(back.deltas, r.deltas))
            # The command line reads Python's solution, and Python the command line's.
            subprocess.run([cli, "--quiet", "evaluate", "--solution", mine, "--starts-grid", "2,2",
                            "--out", os.path.join(d, "evaluation.json")], check=True,
                           stdout=subprocess.DEVNULL)
            subprocess.run([cli, "--quiet", "solve", "--problem", "car-on-hill", "--variant",
                            "parallel,serial", "--out", theirs], check=True,
                           stdout=subprocess.DEVNULL)
            self.assertTrue(np.array_equal(fuzzyq.load(theirs).theta, r.theta))
            self.assertEqual(fuzzyq.load(theirs, "parallel").variant, "parallel")
            # A theta edited by hand is refused by its checksum.
            theta = np.load(os.path.join(mine, "theta-serial.npy"))
            theta[0, 0] += 1.0
            np.save(os.path.join(mine, "theta-serial.npy"), theta)
            with self.assertRaisesRegex(ValueError, "checksum"):
                fuzzyq.load(mine)

    def test_simulate_and_evaluate_as_the_command_line(self):
        cli = os.environ["FUZZYQ_CLI"]
        starts = [[-0.5, 0.0], [0.2, 0.5]]
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([cli, "--quiet", "solve", "--problem", "car-on-hill", "--variant",
                            "serial", "--out", d + "/s"], check=True, stdout=subprocess.DEVNULL)
            args = [cli, "--quiet", "evaluate", "--solution", d + "/s", "--policy", "crisp",
                    "--out", d + "/ev.json"]
            for x0 in starts:
                args += ["--x0", ",".join(map(str, x0))]
            subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
            with open(d + "/ev.json") as f:
                want = json.load(f)["policies"]["crisp"]
            r = fuzzyq.load(d + "/s")
        got = r.evaluate(starts)
        self.assertEqual(got["horizon"], want["horizon_steps"])
        self.assertEqual(list(got["returns"]), [s["return"] for s in want["starts"]])
        self.assertEqual(list(got["reached_goal"]), [s["reached_goal"] for s in want["starts"]])
        self.assertEqual(got["mean_return"], want["summary"]["mean_return"])
        # A simulated run's discounted return is its rewards discounted (eq. 1), and it ends at
        # the goal's terminal state.
        run = r.simulate(starts[0], 200)
        steps = len(run["rewards"])
        self.assertEqual(run["states"].shape, (steps + 1, 2))
        self.assertEqual(run["actions"].shape, (steps, 1))
        self.assertTrue(run["terminated"])
        self.assertEqual(steps, want["starts"][0]["steps"])
        self.assertAlmostEqual(run["discounted_return"],
                               sum(0.95 ** k * x for k, x in enumerate(run["rewards"])), 12)
        with self.assertRaisesRegex(ValueError, "outside the model's bounds"):
            r.simulate([1e308, 0.0], 10)
        with self.assertRaisesRegex(ValueError, "steps = 100000000: at most 10000000"):
            r.simulate(starts[0], 10**8)

    def test_degrees_sum_to_one(self):
        p = fuzzyq.problem("navigation-uniform")
        rng = np.random.default_rng(3)
        lo = np.array([c[0] for c in p.centers])
        hi = np.array([c[-1] for c in p.centers])
        X = lo + (hi - lo) * rng.random((500, p.dims))
        mu = p.degrees(X)
        self.assertEqual(mu.shape, (500, p.states))
        self.assertTrue(np.allclose(np.asarray(mu.sum(axis=1)).ravel(), 1.0, rtol=0, atol=1e-12))
        self.assertLessEqual(mu.getnnz(axis=1).max(), 2 ** p.dims)
        self.assertGreaterEqual(mu.data.min(), 0.0)
        # Q is theta through the degrees (eq. 3): the module's q equals mu @ theta.
        r = fuzzyq.solve(p, "parallel")
        self.assertTrue(np.allclose(mu @ r.theta, r.q(X), rtol=0, atol=1e-12))


class Environment(unittest.TestCase):
    def test_a_rollout_with_the_policy_is_simulate(self):
        p = fuzzyq.problem("car-on-hill")
        r = fuzzyq.solve(p, "serial")
        x0 = [-0.5, 0.0]
        want = r.simulate(x0, 100)
        env = fuzzyq.Env(p, max_steps=100)
        obs, _ = env.reset(options={"x0": x0})
        states, rewards, done = [obs], [], False
        while not done:
            obs, reward, terminated, truncated, info = env.step(r.policy(obs))
            states.append(obs)
            rewards.append(reward)
            done = terminated or truncated
        self.assertTrue(np.array_equal(np.array(states), want["states"]))
        self.assertEqual(rewards, list(want["rewards"]))
        self.assertTrue(terminated and info["in_goal"])

    def test_spaces_are_seeded_and_kept(self):
        env = fuzzyq.Env(fuzzyq.problem("car-on-hill"), seed=1)
        self.assertIs(env.action_space, env.action_space)
        env.action_space.seed(3)
        first = [int(env.action_space.sample()) for _ in range(20)]
        env.action_space.seed(3)
        self.assertEqual([int(env.action_space.sample()) for _ in range(20)], first)
        self.assertTrue(all(env.action_space.contains(a) for a in first))
        self.assertFalse(env.action_space.contains(len(env.actions)))
        env.observation_space.seed(4)
        x = env.observation_space.sample()
        self.assertTrue(env.observation_space.contains(x))
        self.assertFalse(env.observation_space.contains(env.observation_space.high + 1))
        self.assertEqual(env.observation_space.shape, (2,))
        env.close()

    def test_indices_random_starts_and_truncation(self):
        p = fuzzyq.problem("dc-motor")
        env = fuzzyq.Env(p, max_steps=5, seed=1)
        a, _ = env.reset()
        lower, upper = p.state_bounds
        self.assertTrue(np.all(a >= lower) and np.all(a <= upper))
        b, _ = fuzzyq.Env(p, seed=1).reset()
        self.assertTrue(np.array_equal(a, b))  # the seed decides the start
        for k in range(5):
            _, _, terminated, truncated, info = env.step(k % env.n_actions)
        self.assertTrue(truncated and not terminated)
        self.assertIsNone(info["in_goal"])  # the DC motor has no goal set
        with self.assertRaisesRegex(ValueError, "action index 99"):
            env.step(99)
        # gymnasium's spaces: an index in any shape of one integer is that action, a float vector
        # is the action itself.
        self.assertEqual(env.action_space.n, len(p.actions))
        self.assertTrue(env.action_space.contains(env.action_space.sample()))
        self.assertEqual(env.observation_space.shape, lower.shape)
        self.assertTrue(env.observation_space.contains(env.reset()[0]))
        env.reset(options={"x0": [0.1, 0.0]})
        by_index = env.step(np.array([1]))[0]
        env.reset(options={"x0": [0.1, 0.0]})
        by_vector = env.step(p.actions[1].astype(float))[0]
        self.assertTrue(np.array_equal(by_index, by_vector))
        with self.assertRaisesRegex(ValueError, "integers are an action's index"):
            env.step(np.array([1, 2]))
        env.close()
        with self.assertRaisesRegex(ValueError, "inside the model's bounds"):
            env.reset(options={"x0": [1e308, 0.0]})
        # The batch step is the model's own, one state and action at a time or many.
        x = np.array([[0.1, 0.0], [-0.2, 1.0]])
        u = p.actions[[0, 1]]
        nxt, rew, term = p.step(x, u)
        for i in range(2):
            one = p.step(x[i], u[i])
            self.assertTrue(np.array_equal(one[0], nxt[i]))
            self.assertEqual((one[1], one[2]), (rew[i], term[i]))


class Callbacks(unittest.TestCase):
    def test_progress_sees_every_sweep_and_may_stop(self):
        p = fuzzyq.problem("navigation-uniform")
        seen = []
        r = fuzzyq.solve(p, "parallel", progress=lambda d: seen.append(d) or d["iteration"] < 7)
        self.assertEqual([d["iteration"] for d in seen], list(range(1, 8)))
        self.assertEqual((r.iterations, r.stop_reason), (7, "stopped_by_observer"))
        self.assertEqual([d["delta"] for d in seen], list(r.deltas))

        def boom(_):
            raise RuntimeError("from the callback")

        with self.assertRaisesRegex(RuntimeError, "from the callback"):
            fuzzyq.solve_all(p, "both", progress=boom)

    def test_the_gil_is_released_while_solving(self):
        p = fuzzyq.problem("navigation-uniform").with_grid([21, 21, 11, 11])
        ticks = [0]
        done = threading.Event()

        def count():
            while not done.is_set():
                ticks[0] += 1
                time.sleep(0.001)

        t = threading.Thread(target=count)
        t.start()
        try:
            r = fuzzyq.solve(p, "parallel", threads=1)
        finally:
            done.set()
            t.join()
        # A thread that sleeps 1 ms at a time ran through the solve: it could not if the solve
        # held the GIL.
        self.assertGreater(ticks[0], 0.2 * r.seconds * 1000)

    def test_ctrl_c_stops_evaluate_policy_and_simulate_within_a_second(self):
        # Each is interrupted 0.3 s in; what is timed is from the signal to the KeyboardInterrupt.
        script = (
            "import fuzzyq, os, signal, threading, time, numpy as np\n"
            "r = fuzzyq.solve(fuzzyq.problem('car-on-hill'), 'parallel')\n"
            "motor = fuzzyq.solve(fuzzyq.problem('dc-motor'), 'parallel')\n"
            "big = np.random.default_rng(1).uniform(-0.9, 0.9, (4000000, 2))\n"
            "many = np.repeat(big, 8, axis=0)\n"
            "signalled = []\n"
            "def handler(number, frame):\n"
            "    signalled.append(time.monotonic())\n"
            "    raise KeyboardInterrupt\n"
            "signal.signal(signal.SIGINT, handler)\n"
            "work = {'evaluate': lambda: r.evaluate(big[:400000], epsilon=1e-12),\n"
            "        'policy': lambda: r.policy(many, interpolated=True),\n"
            "        'simulate': lambda: motor.simulate([0.5, 0.0], 10**7)}\n"
            "for name, run in work.items():\n"
            "    signalled.clear()\n"
            "    threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT)).start()\n"
            "    began = time.monotonic()\n"
            "    try:\n"
            "        run()\n"
            "        print(name, 'finished', time.monotonic() - began)\n"
            "    except KeyboardInterrupt:\n"
            "        print(name, 'interrupted', time.monotonic() - signalled[0])\n"
            "    time.sleep(0.4)\n")
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                             timeout=120, check=True)
        for line in out.stdout.splitlines():
            name, what, seconds = line.split()
            if what == "finished":  # a machine fast enough to finish first: nothing to stop
                self.assertLess(float(seconds), 0.4, line)
            else:
                self.assertLess(float(seconds), 1.0, line)
        self.assertEqual(len(out.stdout.splitlines()), 3, out.stdout + out.stderr)

    def test_ctrl_c_stops_after_the_sweep_and_leaves_a_resumable_checkpoint(self):
        p = fuzzyq.problem("navigation-uniform").with_grid([21, 21, 11, 11])
        with tempfile.TemporaryDirectory() as d:
            script = (
                "import fuzzyq, os, signal, sys\n"
                "p = fuzzyq.problem('navigation-uniform').with_grid([21, 21, 11, 11])\n"
                "sweeps = []\n"
                "def progress(d):\n"
                "    sweeps.append(d['iteration'])\n"
                "    if len(sweeps) == 3: os.kill(os.getpid(), signal.SIGINT)\n"
                "try:\n"
                "    fuzzyq.solve(p, 'parallel', delta=1e-300, max_iter=80, progress=progress,\n"
                "                 checkpoint=sys.argv[1])\n"
                "except KeyboardInterrupt:\n"
                "    print('interrupted', len(sweeps))\n")
            out = subprocess.run([sys.executable, "-c", script, d], capture_output=True,
                                 text=True, timeout=120, check=True)
            done = int(out.stdout.split()[-1])
            self.assertIn("interrupted", out.stdout)
            self.assertGreaterEqual(done, 3)
            self.assertLess(done, 80)  # stopped, not run to max_iter
            self.assertIn(f"checkpoint written to '{d}'", out.stderr)
            with open(os.path.join(d, "checkpoint.json")) as f:
                self.assertEqual(json.load(f)["variants"]["parallel"]["iterations"], done)
            resumed = fuzzyq.solve(p, "parallel", delta=1e-300, max_iter=80, resume=d)
        whole = fuzzyq.solve(p, "parallel", delta=1e-300, max_iter=80)
        self.assertEqual(resumed.iterations, 80)
        self.assertTrue(np.array_equal(resumed.theta, whole.theta))
        self.assertTrue(np.array_equal(resumed.deltas, whole.deltas))


class Checkpoints(unittest.TestCase):
    def setUp(self):
        self.problem = fuzzyq.problem("navigation-uniform").with_grid([13, 13, 5, 5])

    def test_a_stopped_solve_resumes_bitwise_for_every_variant(self):
        whole = dict((r.variant, r) for r in fuzzyq.solve_all(self.problem, "all", threads=2))
        with tempfile.TemporaryDirectory() as d:
            stopped = fuzzyq.solve_all(self.problem, "all", threads=2, checkpoint=d,
                                       progress=lambda r: r["iteration"] < 20)
            self.assertTrue(all(r.iterations == 20 for r in stopped))
            resumed = fuzzyq.solve_all(self.problem, "all", threads=2, resume=d)
        for r in resumed:
            self.assertEqual(r.iterations, whole[r.variant].iterations, r.variant)
            self.assertTrue(np.array_equal(r.theta, whole[r.variant].theta), r.variant)

    def test_a_checkpoint_of_other_settings_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            fuzzyq.solve(self.problem, "block-gs", threads=2, checkpoint=d, max_iter=5)
            with self.assertRaisesRegex(fuzzyq.InputError, "gamma"):
                fuzzyq.solve(self.problem, "block-gs", threads=2, resume=d, gamma=0.9)
            with self.assertRaisesRegex(fuzzyq.InputError, "no state of variant serial"):
                fuzzyq.solve(self.problem, "serial", resume=d)
            with self.assertRaisesRegex(fuzzyq.InputError, "2 blocks and must resume"):
                fuzzyq.solve(self.problem, "block-gs", threads=1, resume=d)
            with self.assertRaisesRegex(fuzzyq.InputError, "identity|grid|centers|states"):
                fuzzyq.solve(self.problem.with_grid([13, 13, 5, 3]), "block-gs", threads=2,
                             resume=d)
            with self.assertRaisesRegex(ValueError, "theta0 or resume"):
                fuzzyq.solve(self.problem, "block-gs", threads=2, resume=d,
                             theta0=np.zeros((self.problem.states, 9)))
        with self.assertRaisesRegex(ValueError, "checkpoint_every"):
            fuzzyq.solve(self.problem, checkpoint_every=0)


class Figures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.result = fuzzyq.solve(fuzzyq.problem("car-on-hill"), "serial")

    def test_the_figure_data_is_the_results_policy_and_runs(self):
        d = fuzzyq.figure_data(self.result, samples=11, starts=[[-0.5, 0.0]], seconds=3)
        samples = d["slice"]["samples"]
        self.assertEqual(len(samples), 11 * 11)
        X = np.array([[s["x"], s["y"]] for s in samples])
        U = np.array([s["u"] for s in samples])
        self.assertTrue(np.array_equal(U, self.result.policy(X, interpolated=True)))
        run = d["trajectories"][0]
        steps = len(run["actions"])
        self.assertLessEqual(steps, 30)
        sim = self.result.simulate([-0.5, 0.0], steps, interpolated=True)
        self.assertTrue(np.array_equal(run["states"], sim["states"][: len(run["states"])]))
        self.assertTrue(np.array_equal(d["convergence"]["serial"]["deltas"], self.result.deltas))

    def test_plot_draws_the_command_lines_figures(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "figures")
            written = fuzzyq.plot(self.result, out, formats="png", samples=21)
            names = sorted(os.path.basename(f) for f in written)
            self.assertEqual(names, ["convergence.png", "partition.png", "plot-data.json",
                                     "policy.png", "trajectories.png"])
            with open(os.path.join(out, "plot-data.json")) as f:
                saved = json.load(f)
            self.assertEqual(saved["slice"]["samples"],
                             json.loads(fuzzyq._fuzzyq._figure_data(self.result, 21, None, None,
                                                                    None, None, 0.0))["slice"][
                                 "samples"])
            with self.assertRaisesRegex(ValueError, "gif"):
                fuzzyq.plot(self.result, os.path.join(tmp, "other"), formats="gif")
            self.assertFalse(os.path.exists(os.path.join(tmp, "other")))
        with self.assertRaisesRegex(ValueError, "axis|component"):
            fuzzyq.figure_data(self.result, axes=(0, 5))


if __name__ == "__main__":
    unittest.main()
