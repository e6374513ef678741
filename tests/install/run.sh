#!/usr/bin/env bash
# install/run.sh: the installed tool works on its own. Copies the repository's
# tracked files to a temporary directory, configures it without the tests (and
# with GoogleTest made unfindable, so the tool's build is shown not to need it),
# builds the gapps target alone, installs it to a temporary prefix, then deletes
# the copy and its build, so that no build-tree path can be used. From another
# directory, with HOME a fresh one (an empty model cache), the installed
# P/bin/gapps co-simulates rules/diff_drive.gapps: both selectors, 2000 vectors,
# 0 mismatches, with a model linked against the installed harness
# (P/lib/libgapps_harness.so) and compiled against P/share/gapps/sim.
# Runtime: a full Release build of gapps, several minutes on two cores.
# Usage: tests/install/run.sh SOURCE_DIR
# Exit: 0 passed, 1 a failure, 2 bad usage, 77 a tool missing (ctest: skipped).
set -euo pipefail
src=$(cd "${1:?usage: install/run.sh SOURCE_DIR}" && pwd)
source "$src/tests/lib/tools.sh"
need verilator git cmake tar
fail() {
  echo "FAIL: $*"
  exit 1
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
copy=$tmp/copy prefix=$tmp/prefix work=$tmp/work home=$tmp/home
mkdir -p "$copy" "$work" "$home"

# The tracked files as they are in the working tree (what a checkout would hold).
git -C "$src" rev-parse --git-dir >/dev/null 2>&1 || fail "$src is not a git checkout: no list of tracked files"
git -C "$src" ls-files -z | tar -C "$src" --null -T - -cf - | tar -C "$copy" -xf -
# CMAKE_BUILD_TYPE=None (no optimisation flags): the copy is built to show what
# an installation holds and finds, not how fast it runs, and unoptimised it
# compiles in about half the time of Release, the bulk of this test's cost.
cmake -S "$copy" -B "$copy/build" -DCMAKE_BUILD_TYPE=None -DBUILD_TESTING=OFF \
  -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON >"$tmp/configure.log" 2>&1 ||
  { tail -30 "$tmp/configure.log"; fail "configure"; }
cmake --build "$copy/build" -j2 --target gapps >"$tmp/build.log" 2>&1 || { tail -30 "$tmp/build.log"; fail "build"; }
cmake --install "$copy/build" --prefix "$prefix" >"$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log"; fail "install"; }
cp "$copy/rules/diff_drive.gapps" "$work/"
rm -rf "$copy"

for f in bin/gapps lib/libgapps_harness.so share/gapps/sim/model.h share/gapps/hdl/gapps_sel_linear.v \
         share/gapps/hdl/gapps_sel_log.v share/gapps/constraints/ice40-hx8k-breakout.pcf; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done

cd "$work"
rc=0
env -u GAPPS_CACHE_DIR -u XDG_CACHE_HOME HOME="$home" \
  "$prefix/bin/gapps" cosim diff_drive.gapps --vectors 2000 --no-progress >out.txt 2>&1 || rc=$?
[ "$rc" -eq 0 ] || { cat out.txt; fail "gapps cosim exited $rc"; }
n=$(grep -cE ": 2000 vectors, 0 mismatches$" out.txt || true)
[ "$n" -eq 2 ] || { cat out.txt; fail "expected 2 runs of 2000 vectors with 0 mismatches"; }
# The models are in the fresh HOME's cache and were built with the installed files.
shopt -s nullglob
logs=("$home"/.cache/gapps/cosim/model-*/build.log)
[ "${#logs[@]}" -eq 2 ] || fail "expected 2 models in $home/.cache/gapps/cosim, found ${#logs[@]}"
for l in "${logs[@]}"; do
  grep -qF -- "$prefix/lib/libgapps_harness.so" "$l" || fail "$l: the model is not linked with the installed harness"
  grep -qF -- "-I$prefix/share/gapps/sim" "$l" || fail "$l: the model is not compiled against the installed sim/"
done
echo "ok: installed to $prefix; $(grep -E 'mismatches$' out.txt | tr '\n' ';')"
