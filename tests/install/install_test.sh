#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# install_test.sh BUILD_DIR WORK_DIR CXX_FLAGS LINKER_FLAGS: installs the build into
# WORK_DIR/prefix, then builds against it, with the parent's compiler flags (so that a sanitizer
# build links):
#   - tests/install, a consumer found by find_package(fuzzyq), which must print 343 / 339;
#   - examples/custom-model, a user's own C++ model solved, saved, reloaded and evaluated;
#   - the same consumer compiled with pkg-config's flags alone (fuzzyq.pc), no CMake;
#   - the installed fuzzyq plot, from a copy of the prefix elsewhere: it must draw with that copy's
#     share/fuzzyq/plot.py, not with the source tree's;
#   - the installed Python module (when the build has it), imported from the prefix alone.
set -euo pipefail
build=$1 work=$2 cxx_flags=${3:-} linker_flags=${4:-}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
configure() {
  cmake -S "$1" -B "$2" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$linker_flags" >/dev/null
  cmake --build "$2" >/dev/null
}
configure "$here" "$work/consumer"
"$work/consumer/consumer"
configure "$root/examples/custom-model" "$work/example"
"$work/example/custom_model" "$work/example/solution" 2>/dev/null
[ -f "$work/example/solution/results.json" ] || { echo "the example saved no solution"; exit 1; }
pc_flags=$(PKG_CONFIG_PATH="$work/prefix/lib/pkgconfig" pkg-config --cflags --libs fuzzyq)
# shellcheck disable=SC2086
g++ -O1 $cxx_flags "$here/consumer.cpp" -o "$work/consumer-pkgconfig" $pc_flags $linker_flags
"$work/consumer-pkgconfig" | sed 's/^/pkg-config build: /'
# fuzzyq plot from the installed prefix, moved: the script it draws with is the moved copy's.
cp -a "$work/prefix" "$work/moved"
"$work/moved/bin/fuzzyq" -q solve --problem car-on-hill --out "$work/plotted" >/dev/null
"$work/moved/bin/fuzzyq" plot --solution "$work/plotted" --formats png 2>"$work/plot.log"
grep -q "drawing: .* $work/moved/share/fuzzyq/plot.py " "$work/plot.log" ||
  { echo "the installed fuzzyq plot did not draw with its own plot.py:"; cat "$work/plot.log"; exit 1; }
[ -f "$work/plotted/figures/policy.png" ] || { echo "the installed fuzzyq plot drew nothing"; exit 1; }
echo "installed plot: drew with $work/moved/share/fuzzyq/plot.py"
# Moved out of the build tree and without its share/fuzzyq, it finds no script: never the source
# tree's (unless this machine has one installed at the configured prefix).
outside=$(mktemp -d)
trap 'rm -rf "$outside"' EXIT
cp -a "$work/prefix" "$outside/prefix"
rm -rf "$outside/prefix/share/fuzzyq"
if "$outside/prefix/bin/fuzzyq" -q plot --solution "$work/plotted" --formats png \
  --out "$outside/figures" 2>"$outside/plot.log"; then
  if grep -q "$root/tools/plot.py" "$outside/plot.log"; then
    echo "an installed fuzzyq plot drew with the source tree's script"; exit 1
  fi
elif ! grep -q "cannot find the plot script" "$outside/plot.log"; then
  echo "an installed fuzzyq plot without its script failed otherwise:"; cat "$outside/plot.log"
  exit 1
fi
# The Python module from the installed prefix alone (Debian's python3, which has numpy).
python_dir=$(find "$work/prefix" -path '*/dist-packages/fuzzyq' -type d | head -1)
if [ -n "$python_dir" ]; then
  (cd "$work" && PYTHONPATH=$(dirname "$python_dir") /usr/bin/python3 -c "
import fuzzyq
assert fuzzyq.__file__.startswith('$work/prefix'), fuzzyq.__file__
a, b = fuzzyq.solve_all(fuzzyq.problem('navigation-uniform'), 'both')
print(f'installed python: parallel {a.iterations}, serial {b.iterations}')")
fi
