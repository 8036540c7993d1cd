#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs everything libfuzzyq builds, tests and plots with, from Debian 12's archive. Idempotent:
# run it again at any time. The README's quick start and .ci/run both call it.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libtbb-dev libspdlog-dev libfmt-dev libboost-dev libcli11-dev nlohmann-json3-dev
  libeigen3-dev libtomlplusplus-dev libmuparser-dev
  # Solutions as MATLAB / Octave .mat files (fuzzyq solve --mat).
  libmatio-dev
  # A compiled table's array checksums (XXH3, docs/FORMATS.md), and the probe's re-signing.
  libxxhash-dev python3-xxhash
  catch2 libbenchmark-dev
  python3 python3-numpy python3-scipy python3-matplotlib
  # The Python module (python/, docs/PYTHON.md).
  python3-dev pybind11-dev python3-pybind11 python3-pytest
  # pip install . into a virtual environment (pyproject.toml; ctest python.pip_install).
  python3-pip python3-venv python3-build
  # The fuzzing job of .ci/run (tests/fuzz): clang 14 and its libFuzzer and sanitizer runtimes.
  clang-14 libclang-rt-14-dev
  # The distributed build (FUZZYQ_WITH_MPI, docs/DISTRIBUTED.md) and its tests.
  libopenmpi-dev openmpi-bin
)

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
