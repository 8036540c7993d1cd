#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `pip install .` as a Python user runs it, offline, into a fresh virtual environment (with the
# system's numpy): the package imports from there, pip and importlib.metadata know it, and it
# solves the paper's problem; then the Python test suite runs against that installed copy.
#   pip_install.sh SOURCE_DIR BUILD_DIR PYTHON WORK_DIR CLI
set -euo pipefail
source=$1 build=$2 python=$3 work=$4 cli=$5
rm -rf "$work" && mkdir -p "$work"
"$python" -m venv --system-site-packages "$work/venv"
FUZZYQ_BUILD_DIR=$build "$work/venv/bin/pip" install --quiet --no-build-isolation --no-index \
  "$source"
cd "$work"  # not the source tree: the installed copy is the one imported
"$work/venv/bin/python" - "$source" <<'PY'
import importlib.metadata
import inspect
import os
import re
import sys

import fuzzyq

assert fuzzyq.__file__.startswith(sys.prefix), fuzzyq.__file__
cmake = open(os.path.join(sys.argv[1], "CMakeLists.txt")).read()
version = re.search(r"project\(fuzzyq VERSION ([0-9.]+)", cmake).group(1)
assert importlib.metadata.version("fuzzyq") == version == fuzzyq.__version__, version
assert "gamma" in inspect.signature(fuzzyq.solve).parameters
# The package carries its drawing script, its stubs and py.typed.
here = os.path.dirname(fuzzyq.__file__)
for f in ("_draw.py", "__init__.pyi", "py.typed"):
    assert os.path.exists(os.path.join(here, f)), f
r = fuzzyq.solve(fuzzyq.problem("navigation-uniform"), "serial")
assert r.iterations == 339, r.iterations
print(f"pip-installed fuzzyq {version}: serial {r.iterations}")
PY
"$work/venv/bin/pip" show --quiet fuzzyq >/dev/null
# python3 -m build makes the same wheel (Debian's python3-build), offline.
if "$python" -c "import build" 2>/dev/null; then
  FUZZYQ_BUILD_DIR=$build "$python" -m build --no-isolation --wheel --outdir "$work/dist" \
    "$source" >/dev/null
  "$python" - "$work/dist" <<'PY'
import glob
import sys
import zipfile

wheels = glob.glob(sys.argv[1] + "/fuzzyq-*.whl")
assert len(wheels) == 1, wheels
names = zipfile.ZipFile(wheels[0]).namelist()
for f in ("fuzzyq/__init__.py", "fuzzyq/__init__.pyi", "fuzzyq/py.typed", "fuzzyq/_draw.py"):
    assert f in names, (f, names)
assert any(n.startswith("fuzzyq/_fuzzyq") and n.endswith(".so") for n in names), names
print("python -m build made", wheels[0].split("/")[-1])
PY
fi
# The whole Python suite against the installed copy (PYTHONPATH unset: the venv's site-packages).
env -u PYTHONPATH FUZZYQ_CLI="$cli" "$work/venv/bin/python" -m pytest -q -p no:cacheprovider \
  "$source/tests/python/test_fuzzyq.py" "$source/tests/python/test_model.py"
