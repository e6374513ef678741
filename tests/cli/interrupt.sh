#!/usr/bin/env bash
# Nothing lost on failure: `gapps emit` writes DIR/prog.v and DIR/prog.json to
# unnamed temporary files and renames them into place only when both are
# complete (compiler/output.cpp), so a run that fails or is interrupted leaves
# the earlier outputs intact and no partial or temporary file. This test emits a
# small program, then interrupts the emission of a large one with the same
# module name in every way it can:
#   - killed by the kernel in the middle of writing (a file size limit:
#     SIGXFSZ while the .v is half written);
#   - SIGINT, SIGTERM and SIGKILL at several moments of the run;
#   - a compile error, and a target that cannot be replaced (a directory);
# and checks after each that DIR holds exactly prog.v and prog.json, both the
# old ones or both the complete new ones, and nothing else.
# Usage: tests/cli/interrupt.sh PATH/TO/gapps
set -u
gapps=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail=0
pass=0
problem() {
  echo "FAIL $1"
  fail=$((fail + 1))
}
mkdir small large bad out ref
printf '(module prog)\n(declare-inputs (x (int 8)))\n(declare-action-vector (a (int 16)))\n(top-goal (do a (+ x 1)))\n' \
  > small/prog.gapps
n=3000
{
  echo '(module prog)'
  echo '(declare-inputs (x (int 8)) (y (int 8)) (p bool))'
  echo '(declare-action-vector (a (int 16)) (b (int 16)))'
  for ((i = 0; i < n; i++)); do
    echo "(defgoalr (ach (leaf $i)) (if (< x $((i % 250 - 125))) (and (do a (+ y $i)) (do b (- x $i)))))"
  done
  printf '(top-goal (or'
  for ((i = 0; i < n; i++)); do printf ' (ach (leaf %d))' "$i"; done
  echo '))'
} > large/prog.gapps
printf '(module prog)\n(declare-inputs (x (int 8)))\n(declare-action-vector (a (int 16)))\n(top-goal (do a (+ x y)))\n' \
  > bad/prog.gapps

# The reference outputs: the small program's (old) and the large one's (new).
"$gapps" emit -o ref large/prog.gapps >/dev/null 2>&1 || { echo "FAIL: the large program does not emit"; exit 1; }
mv ref/prog.v ref/new.v
mv ref/prog.json ref/new.json
"$gapps" emit -o out small/prog.gapps >/dev/null 2>&1 || { echo "FAIL: the small program does not emit"; exit 1; }
cp out/prog.v ref/old.v
cp out/prog.json ref/old.json
cmp -s ref/old.v ref/new.v && { echo "FAIL: old and new outputs are the same: the test would prove nothing"; exit 1; }

# state: "old" or "new" (both files of that generation, nothing else in out/),
# or what is wrong.
state() {
  local files
  files=$(ls -A out | tr '\n' ' ')
  if [ "$files" != "prog.json prog.v " ]; then
    echo "the output directory holds '$files'"
  elif cmp -s out/prog.v ref/old.v && cmp -s out/prog.json ref/old.json; then
    echo old
  elif cmp -s out/prog.v ref/new.v && cmp -s out/prog.json ref/new.json; then
    echo new
  else
    echo "prog.v and prog.json are partial or of different runs"
  fi
}
reset_old() {
  cp ref/old.v out/prog.v
  cp ref/old.json out/prog.json
}

# 1. Killed in the middle of writing: a 500 KB file size limit kills the process
# with SIGXFSZ while the 1.5 MB prog.v is being written.
size=$(wc -c < ref/new.v)
[ "$size" -gt 1000000 ] || problem "the large prog.v is only $size bytes: the size limit would not cut it"
# (The group keeps bash's "File size limit exceeded" notice quiet.)
{ (ulimit -f 500; exec "$gapps" emit -o out large/prog.gapps) >/dev/null 2>&1; } 2>/dev/null
rc=$?
if [ $rc -ne $((128 + 25)) ]; then
  problem "the file size limit did not kill emit with SIGXFSZ (exit $rc)"
else
  s=$(state)
  [ "$s" = old ] && pass=$((pass + 1)) || problem "killed while writing: outputs are '$s', expected the old ones"
fi

# 2. Signals at several moments. Early ones find the old outputs, late ones the
# new; any run must leave one of the two, whole, and nothing else.
seen_new=0
for sig in INT TERM KILL; do
  for delay in 0.2 0.8 1.5 2.5 4; do
    reset_old
    { timeout --signal=$sig "$delay" "$gapps" emit -o out large/prog.gapps >/dev/null 2>&1; } 2>/dev/null
    rc=$?
    s=$(state)
    case "$s" in
      old) pass=$((pass + 1)) ;;
      new) pass=$((pass + 1)); seen_new=1 ;;
      *) problem "SIG$sig after $delay s (exit $rc): $s" ;;
    esac
  done
done
# A run given time to finish ends with the new outputs (so the loop above saw
# both outcomes or at least could have).
reset_old
"$gapps" emit -o out large/prog.gapps >/dev/null 2>&1
[ "$(state)" = new ] && pass=$((pass + 1)) || problem "an uninterrupted run did not leave the new outputs"

# 3. Failed runs: a compile error, and a target that is a directory.
reset_old
"$gapps" emit -o out bad/prog.gapps >/dev/null 2>&1
rc=$?
[ $rc -eq 1 ] || problem "a compile error: exit $rc, expected 1"
[ "$(state)" = old ] && pass=$((pass + 1)) || problem "a compile error changed the outputs"
rm out/prog.json
mkdir out/prog.json
err=$("$gapps" emit -o out large/prog.gapps 2>&1 >/dev/null)
rc=$?
[ $rc -eq 1 ] || problem "a directory in the way: exit $rc, expected 1"
[[ "$err" == *"cannot write 'out/prog.json': it is a directory"* ]] || problem "a directory in the way: the message is '$err'"
cmp -s out/prog.v ref/old.v && pass=$((pass + 1)) || problem "a directory in the way: prog.v was replaced anyway"
[ "$(ls -A out | tr '\n' ' ')" = "prog.json prog.v " ] || problem "a directory in the way: left $(ls -A out | tr '\n' ' ')"
rmdir out/prog.json

echo "interrupt: $pass passed, $fail failed (a late signal found the new outputs: $seen_new)"
[ $fail -eq 0 ]
