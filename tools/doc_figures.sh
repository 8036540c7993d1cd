#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Copies the PNG figures of a tools/paper.sh run into docs/figures/, where README.md and
# docs/REPRODUCTION.md show them. Run tools/paper.sh first.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
for problem in navigation-uniform navigation-varying; do
  mkdir -p "$root/docs/figures/$problem"
  for f in policy partition convergence; do
    cp "$root/results/$problem/figures/$f.png" "$root/docs/figures/$problem/$f.png"
  done
done
echo "docs/figures updated"
