#!/usr/bin/env bash
# install/run.sh: the installed tool works on its own. Installs the build tree's
# gapps to a temporary prefix (`cmake --install`, the step a user runs after
# building), then, from another directory, with HOME a fresh one (an empty
# model cache), runs the installed P/bin/gapps under strace: it co-simulates
# rules/diff_drive.gapps (both selectors, 2000 vectors, 0 mismatches) with a
# model linked against the installed harness (P/lib/libgapps_harness.so) and
# compiled against P/share/gapps/sim, and no process of it opens, executes or
# stats a path in the source or build tree; and the project configures without
# GoogleTest when its tests are off. That is what deleting a built copy
# showed before (no build-tree path used), without a second build of the tool,
# which was this test's cost (2-5 minutes on two cores); strace shows more: not
# even a lookup of the trees is made.
# Runtime: the two model builds, about 20 s.
# Usage: tests/install/run.sh SOURCE_DIR BUILD_DIR
# Exit: 0 passed, 1 a failure, 2 bad usage, 77 a tool missing (ctest: skipped).
set -euo pipefail
src=$(cd "${1:?usage: install/run.sh SOURCE_DIR BUILD_DIR}" && pwd)
build=$(cd "${2:?usage: install/run.sh SOURCE_DIR BUILD_DIR}" && pwd)
source "$src/tests/lib/tools.sh"
need verilator cmake strace
# strace needs ptrace, which some containers forbid: then this check cannot be made here.
if ! strace -f -qq -o /dev/null true 2>/dev/null; then
  echo "SKIP: strace cannot trace on this machine (ptrace not permitted)"
  exit 77
fi
fail() {
  echo "FAIL: $*"
  exit 1
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix work=$tmp/work home=$tmp/home
mkdir -p "$work" "$home"
case "$tmp/" in "$src/"* | "$build/"*) fail "the temporary directory $tmp is inside the source or build tree" ;; esac

# The tool's build does not need GoogleTest: the project configures (and
# generates every target gapps is built from) with the tests off and GTest
# made unfindable.
cmake -S "$src" -B "$tmp/configure" -DBUILD_TESTING=OFF -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON \
  >"$tmp/configure.log" 2>&1 || { tail -30 "$tmp/configure.log"; fail "configure without the tests"; }
rm -rf "$tmp/configure"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "install"; }
cp "$src/rules/diff_drive.gapps" "$work/"

for f in bin/gapps lib/libgapps_harness.so share/gapps/sim/model.h share/gapps/hdl/gapps_sel_linear.v \
         share/gapps/hdl/gapps_sel_log.v share/gapps/constraints/ice40-hx8k-breakout.pcf; do
  [ -e "$prefix/$f" ] || fail "the install has no $f"
done

cd "$work"
rc=0
env -u GAPPS_CACHE_DIR -u XDG_CACHE_HOME HOME="$home" \
  strace -f -qq -o "$tmp/trace" -e trace=%file,execve \
  "$prefix/bin/gapps" cosim diff_drive.gapps --vectors 2000 --no-progress >out.txt 2>&1 || rc=$?
[ "$rc" -eq 0 ] || { cat out.txt; fail "gapps cosim exited $rc"; }
# Every path a process of the run named, in a file call or an exec: none in the trees.
if grep -F -e "\"$src/" -e "\"$src\"" -e "\"$build/" "$tmp/trace" >"$tmp/hits"; then
  head -5 "$tmp/hits"
  fail "the installed gapps used the source or build tree ($(wc -l <"$tmp/hits") calls, the first above)"
fi
grep -qF -- "\"$prefix/share/gapps/sim/model.h\"" "$tmp/trace" || fail "the trace shows no lookup of the installed sim/"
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
