# SPDX-License-Identifier: MIT
"""The PEP 517 backend of `pip install .` (pyproject.toml names it): the extension is built by the
project's own CMake (the library's flags, dispatch and dependencies, found as Debian installs them),
and the wheel is written here with the standard library alone, so that

    pip install --no-build-isolation --no-index .

works offline with nothing but Debian's python3-pip. The build tree is FUZZYQ_BUILD_DIR when set
(an existing tree is reused: only the extension's target is built), else build-python/ beside this
repository's CMakeLists.txt. The wheel holds the package as build/python/fuzzyq has it: the
extension and the pure-Python files, with their metadata, so importlib.metadata sees it.
"""
import base64
import hashlib
import os
import re
import subprocess
import sys
import sysconfig
import zipfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NAME = "fuzzyq"


def _version():
    text = open(os.path.join(ROOT, "CMakeLists.txt")).read()
    return re.search(r"project\(fuzzyq VERSION ([0-9.]+)", text).group(1)


def _metadata():
    return (f"Metadata-Version: 2.1\nName: {NAME}\nVersion: {_version()}\n"
            "Summary: Fuzzy Q-iteration for continuous-state control (libfuzzyq's Python "
            "package)\nLicense: MIT\nRequires-Python: >=3.9\nRequires-Dist: numpy\n")


def _tag():
    impl = f"cp{sys.version_info.major}{sys.version_info.minor}"
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return f"{impl}-{impl}-{platform}"


def _build_extension():
    build = os.environ.get("FUZZYQ_BUILD_DIR") or os.path.join(ROOT, "build-python")
    if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
        subprocess.run(["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release",
                        f"-DPython_EXECUTABLE={sys.executable}"], check=True)
    subprocess.run(["cmake", "--build", build, "--target", "fuzzyq_python_stubs", "--parallel"],
                   check=True)  # the extension, then its stubs
    package = os.path.join(build, "python", NAME)
    # The pure-Python files (the drawing script _draw.py among them), the type stubs and py.typed
    # the build wrote, and the extension.
    files = sorted(f for f in os.listdir(package)
                   if f.endswith((".py", ".pyi")) or f == "py.typed"
                   or (f.startswith("_fuzzyq") and f.endswith(".so")))
    if not any(f.endswith(".so") for f in files):
        raise RuntimeError(f"no extension was built in {package}")
    return package, files


def _record_line(name, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{name},sha256={digest},{len(data)}"


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    info = f"{NAME}-{_version()}.dist-info"
    os.makedirs(os.path.join(metadata_directory, info), exist_ok=True)
    with open(os.path.join(metadata_directory, info, "METADATA"), "w") as f:
        f.write(_metadata())
    return info


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    package, files = _build_extension()
    version, tag = _version(), _tag()
    info = f"{NAME}-{version}.dist-info"
    wheel = f"{NAME}-{version}-{tag}.whl"
    entries = []
    for f in files:
        with open(os.path.join(package, f), "rb") as data:
            entries.append((f"{NAME}/{f}", data.read()))
    entries.append((f"{info}/METADATA", _metadata().encode()))
    entries.append((f"{info}/WHEEL", (f"Wheel-Version: 1.0\nGenerator: fuzzyq_backend\n"
                                      f"Root-Is-Purelib: false\nTag: {tag}\n").encode()))
    record = [_record_line(name, data) for name, data in entries] + [f"{info}/RECORD,,"]
    entries.append((f"{info}/RECORD", ("\n".join(record) + "\n").encode()))
    with zipfile.ZipFile(os.path.join(wheel_directory, wheel), "w", zipfile.ZIP_DEFLATED) as z:
        for name, data in entries:
            z.writestr(name, data)
    return wheel
