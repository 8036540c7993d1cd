# SPDX-License-Identifier: MIT
"""Every ```python example of docs/PYTHON.md, run in order in one namespace from the repository's
root (as a reader pastes them into one session): an example that stopped working fails here."""
import contextlib
import io
import os
import re
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


class Examples(unittest.TestCase):
    def test_every_example_of_python_md_runs(self):
        text = open(os.path.join(ROOT, "docs", "PYTHON.md")).read()
        blocks = re.findall(r"```python\n(.*?)```", text, re.S)
        self.assertGreaterEqual(len(blocks), 6)
        here = os.getcwd()
        os.chdir(ROOT)
        try:
            namespace = {"__name__": "__docs__"}
            printed = io.StringIO()
            for k, block in enumerate(blocks):
                with self.subTest(example=k, first_line=block.splitlines()[0]):
                    with contextlib.redirect_stdout(printed):
                        exec(compile(block, f"docs/PYTHON.md example {k}", "exec"), namespace)
        finally:
            os.chdir(here)
        lines = printed.getvalue().split("\n")
        # What the examples print and say in their comments: the paper's counts, a certified
        # answer, the swing-up, one sweep equal to the library's, a table that solves the same,
        # the warning, a result restored.
        self.assertIn("343 339", lines)
        self.assertIn("True", lines)
        self.assertNotIn("False", " ".join(lines[:4]))
        self.assertTrue(any(line.startswith("BoundsWarning") for line in lines))


if __name__ == "__main__":
    unittest.main()
