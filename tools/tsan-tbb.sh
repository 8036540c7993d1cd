#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds oneTBB under ThreadSanitizer into PREFIX (default: build-tsan-tbb), for the `tsan` preset.
#
# Why: TSan sees only the synchronisation of instrumented code. Debian's libtbb is not
# instrumented, so the hand-over of work between its threads is invisible and every write a task
# makes looks like a race. Rebuilt from Debian's own source package, at the very version installed,
# with oneTBB's own TBB_SANITIZE=thread, the scheduler's atomics are seen and what TSan reports is
# about our code (docs/RELIABILITY.md). The source comes from Debian's archive through apt, with a
# private deb-src list, so the machine's apt configuration is not touched. Idempotent: a prefix
# already built from the installed version is kept.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
prefix=$(realpath -m "${1:-build-tsan-tbb}")

version=$(dpkg-query -W -f='${Version}' libtbb-dev 2>/dev/null) || {
  echo "tsan-tbb: libtbb-dev is not installed; run tools/setup.sh first" >&2
  exit 1
}
stamp="$prefix/debian-source-version"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$version" ]; then
  echo "tsan-tbb: $prefix holds oneTBB $version under TSan"
  exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/sources" "$work/lists/partial"
cat >"$work/sources/onetbb-src.sources" <<EOF
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
EOF
apt_private=(-o Dir::Etc::SourceList=/dev/null -o "Dir::Etc::SourceParts=$work/sources"
  -o "Dir::State::Lists=$work/lists" -o APT::Sandbox::User=root)
echo "tsan-tbb: fetching Debian's onetbb $version source"
apt-get "${apt_private[@]}" -qq update
(cd "$work" && apt-get "${apt_private[@]}" -qq source "onetbb=$version" >/dev/null)
src=$(find "$work" -maxdepth 1 -type d -name 'onetbb-*' | head -n 1)
[ -n "$src" ] || { echo "tsan-tbb: the source package did not unpack" >&2; exit 1; }

# The scheduler only: tbbmalloc replaces malloc, which TSan must own.
cmake -S "$src" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=g++ -DCMAKE_C_COMPILER=gcc -DTBB_SANITIZE=thread \
  -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DCMAKE_INSTALL_LIBDIR=lib >/dev/null
cmake --build "$work/build" -j"$(nproc)"
rm -rf "$prefix"
cmake --install "$work/build" >/dev/null
echo "$version" >"$stamp"
echo "tsan-tbb: oneTBB $version under TSan in $prefix"
